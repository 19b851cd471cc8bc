// hairbench: the command line. Each subcommand lives in harness/commands/.
#include <exception>
#include <iostream>

#include "core/bvh/huge_pages.h"
#include "core/error.h"
#include "harness/cli.h"
#include "harness/memory.h"

int main(int argc, char** argv) {
  CLI::App app{
      "hairbench: ray tracing cubic Bézier hair with the BVH variants of Martinek et al. 2018\n"
      "(AABB, Woop, Quant over curves B and curvature-adaptive segments Bθ) and Intel Embree.\n"
      "Run `hairbench SUBCOMMAND --help` for each subcommand's options."};
  app.require_subcommand(1);
  app.fallthrough();
  // The limit applies from the start (auto) and again as soon as --mem-limit
  // is parsed, before any subcommand runs.
  std::string mem_limit = "auto";
  app.add_option("--mem-limit", mem_limit,
                 "largest memory the process may take: auto (95 % of MemAvailable at start), off, or a size "
                 "such as 8G; past it the command stops with an out-of-memory message (exit 3)")
      ->capture_default_str()
      ->each([](const std::string& spec) { hb::set_memory_limit(hb::parse_memory_limit(spec)); });
  app.add_option_function<std::string>(
         "--huge-pages", [](const std::string& v) { hb::set_huge_pages_enabled(v == "on"); },
         "on: the arrays our traversal reads, and the curves and indices Embree's leaves read, are put on 2 MiB "
         "pages where Linux grants them (Embree's own BVH is, whatever is asked); off: 4 KiB pages, to measure "
         "what they buy. Results are the same either way (default on)")
      ->check(CLI::IsMember({"on", "off"}));
  hb::cli::add_generate(app);
  hb::cli::add_info(app);
  hb::cli::add_export_curves(app);
  hb::cli::add_rays(app);
  hb::cli::add_trace(app);
  hb::cli::add_variants(app);
  hb::cli::add_validate(app);
  hb::cli::add_demo(app);
  hb::cli::add_sweep(app);
  hb::cli::add_merge(app);
  hb::cli::add_render(app);
  hb::cli::add_convert(app);
  try {
    hb::set_memory_limit(hb::parse_memory_limit(mem_limit));
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const hb::OutOfMemory& e) {
    std::cerr << "hairbench: error: " << e.what() << "\n";
    return 3;
  } catch (const hb::Error& e) {
    std::cerr << "hairbench: error: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "hairbench: error: " << hb::out_of_memory_message("") << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "hairbench: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
