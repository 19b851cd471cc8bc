cmake_minimum_required(VERSION 3.25)
project(hairbench VERSION 0.1.0 LANGUAGES CXX)

# hairbench: ray tracing cubic Bézier hair with the BVH variants of
# Martinek et al. 2018 and Intel Embree as the baseline. Layout:
#   core/      curve math, hair models, rays, intersection, BVH build/traversal
#   variants/  one file per BVH variant, composed from core parts
#   harness/   the `hairbench` command line
#   tests/     GoogleTest suites mirroring the tree above

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(HAIRBENCH_NATIVE "Compile for the host CPU (-march=native); the bench preset sets it" OFF)
# The SIMD kernels (core/bvh/layout/, core/intersect/line_pieces_simd.h)
# need AVX2; x86-64-v3 (Haswell, 2013, and later) has it. Set x86-64 for an
# older CPU: the kernels then fall back to the scalar reference.
set(HAIRBENCH_ISA "x86-64-v3" CACHE STRING "-march= level of portable builds (x86-64-v3 for the SIMD kernels)")
option(HAIRBENCH_TESTS "Build the GoogleTest suites" ON)
option(HAIRBENCH_MICROBENCH "Build the Google Benchmark microbenchmarks (the bench preset sets it)" OFF)
option(HAIRBENCH_FUZZ "Build the libFuzzer targets (clang; the asan preset sets it)" OFF)

find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# Debian's OpenImageIOConfig.cmake names /usr/include/opencv4 and the tools
# package's binaries; its pkg-config file needs neither.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

# One float semantics everywhere: no fused multiply-adds behind our back, so
# the quantizer, the traversal and brute force see bit-identical numbers and a
# bvh_hash does not depend on the ISA a build targets.
set(HB_COMMON_FLAGS -Wall -Wextra -ffp-contract=off)
if(HAIRBENCH_NATIVE)
  list(APPEND HB_COMMON_FLAGS -march=native)
else()
  list(APPEND HB_COMMON_FLAGS -march=${HAIRBENCH_ISA})
endif()
add_compile_options(${HB_COMMON_FLAGS})

file(GLOB_RECURSE HB_CORE_SOURCES CONFIGURE_DEPENDS core/*.cpp)
# The 16-lane leaf tests: AVX-512 in their own file whatever the build's ISA;
# traversal calls them only on a CPU that has it (core/bvh/leaf_boxes16.h).
set_property(SOURCE core/bvh/leaf_boxes16.cpp APPEND PROPERTY COMPILE_OPTIONS
  -mavx512f -mavx512vl -mavx512bw -mavx512dq)
add_library(hb_core STATIC ${HB_CORE_SOURCES})
target_include_directories(hb_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(hb_core PUBLIC TBB::tbb Threads::Threads)

file(GLOB_RECURSE HB_VARIANT_SOURCES CONFIGURE_DEPENDS variants/*.cpp)
add_library(hb_variants STATIC ${HB_VARIANT_SOURCES})
target_link_libraries(hb_variants PUBLIC hb_core embree nlohmann_json::nlohmann_json)

file(GLOB_RECURSE HB_HARNESS_SOURCES CONFIGURE_DEPENDS harness/*.cpp)
list(FILTER HB_HARNESS_SOURCES EXCLUDE REGEX ".*/(microbench/.*|main\\.cpp)$")
add_library(hb_harness STATIC ${HB_HARNESS_SOURCES})
target_link_libraries(hb_harness PUBLIC hb_variants CLI11::CLI11 PkgConfig::OIIO)
# Provenance (meta.json): the source tree to ask git about, and the flags.
string(TOUPPER "${CMAKE_BUILD_TYPE}" HB_BUILD_TYPE_UPPER)
list(JOIN HB_COMMON_FLAGS " " HB_COMMON_FLAGS_TEXT)
set_property(SOURCE harness/sweep/provenance.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  HB_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  HB_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  HB_CXX_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${HB_BUILD_TYPE_UPPER}} ${HB_COMMON_FLAGS_TEXT}")
add_executable(hairbench harness/main.cpp)
target_link_libraries(hairbench PRIVATE hb_harness)

if(HAIRBENCH_MICROBENCH)
  find_package(benchmark REQUIRED)
  file(GLOB HB_MICROBENCH_SOURCES CONFIGURE_DEPENDS harness/microbench/*.cpp)
  add_executable(hairbench_microbench ${HB_MICROBENCH_SOURCES})
  target_link_libraries(hairbench_microbench PRIVATE hb_harness benchmark::benchmark)
endif()

if(HAIRBENCH_FUZZ)
  # The libraries carry the asan preset's -fsanitize=fuzzer-no-link,address,undefined
  # (one build serves the sanitized tests and the fuzzers); the targets add
  # libFuzzer's main. Each links only what it parses with.
  add_executable(hairbench_fuzz_hair tests/fuzz/hair_fuzz.cpp)
  target_link_libraries(hairbench_fuzz_hair PRIVATE hb_core)
  add_executable(hairbench_fuzz_tfx tests/fuzz/tfx_fuzz.cpp)
  target_link_libraries(hairbench_fuzz_tfx PRIVATE hb_core)
  add_executable(hairbench_fuzz_hairsalon tests/fuzz/hairsalon_fuzz.cpp)
  target_link_libraries(hairbench_fuzz_hairsalon PRIVATE hb_core)
  add_executable(hairbench_fuzz_config tests/fuzz/config_fuzz.cpp harness/sweep/config.cpp)
  target_link_libraries(hairbench_fuzz_config PRIVATE hb_variants)
  foreach(target hair tfx hairsalon config)
    target_link_options(hairbench_fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

if(HAIRBENCH_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB_RECURSE HB_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
  list(FILTER HB_TEST_SOURCES EXCLUDE REGEX ".*/fuzz/.*")
  add_executable(hairbench_tests ${HB_TEST_SOURCES})
  target_link_libraries(hairbench_tests PRIVATE hb_harness GTest::gtest_main)
  target_compile_definitions(hairbench_tests PRIVATE
    HB_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
    HB_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    HB_CLI="$<TARGET_FILE:hairbench>")
  include(GoogleTest)
  # Each test on its own (label "each": `ctest -L each -R NAME`), and the
  # whole suite in shards of one process each (label "shard", what the
  # release and asan test presets run): starting the binary costs 0.25-0.35 s
  # (OpenImageIO's libraries), ten times what most tests take.
  gtest_discover_tests(hairbench_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS each)
  set(HB_TEST_SHARDS 6)
  math(EXPR last "${HB_TEST_SHARDS} - 1")
  foreach(i RANGE ${last})
    add_test(NAME hairbench_tests.shard-${i} COMMAND hairbench_tests --gtest_brief=1)
    set_tests_properties(hairbench_tests.shard-${i} PROPERTIES LABELS shard
                         ENVIRONMENT "GTEST_TOTAL_SHARDS=${HB_TEST_SHARDS};GTEST_SHARD_INDEX=${i}")
  endforeach()
endif()
