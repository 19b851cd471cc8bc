// Boxed leaves' tests in sixteen lanes (AVX-512), for the CPUs that have it:
// a leaf of 9 to 16 segments in one step where the AVX2 tests of
// leaf_boxes.h take two. The portable build (x86-64-v3) compiles them in a
// file of their own with AVX-512 enabled, and traversal calls them only when
// the CPU runs them (as Embree picks its ISA at run time). Each lane performs
// the operations of the eight-lane tests in the same order, so the masks and
// entries are theirs bit for bit (tests/core/bvh/leaf_boxes_test.cpp, which
// fails when a change reaches one and not the other).
#pragma once

#include <cstdint>

#include "core/bvh/bvh.h"
#include "core/bvh/layout/child_test.h"

namespace hb {

/// Whether this build has the 16-lane tests and this CPU runs them
/// (AVX-512 F, VL, BW and DQ, and the OS keeps their registers).
bool have_leaf_tests16();

/// leaf_mask<Leaf, true> of a leaf of n ≤ 16 segments in one 16-lane step;
/// `entry` gets 16 floats. Reads no byte past the leaf's codes (masked
/// loads). Call only where have_leaf_tests16().
template <LeafLayout Leaf>
unsigned leaf_mask16(const uint8_t* q, unsigned n, const LeafRay& l, float tnear, float tfar, float* entry);

}  // namespace hb
