// The raster property run at scale: thousands of generated and perturbed plans
// (sketchnav/fixtures/raster_property.hpp) through RasterToGraph, as `sketchnav sketch2graph`
// converts them. Prints one Markdown table: cases, exit codes, invalid graphs, the repair net's
// actions by kind (cases and items), refusals by message, time. Exit 0 once the table is printed,
// 1 when a plan cannot be written, 2 on bad arguments.
//
// Usage: raster_property DIR [--cases N] [--seed S] [--list]
//   DIR      an existing folder for the plan files (one at a time, overwritten).
//   --cases  number of cases (default 3000); --seed  the set's seed (default 1).
//   --list   also print one line per case that failed, was repaired or refused.

#include "sketchnav/fixtures/raster_property.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace {

using namespace sketchnav;  // NOLINT: a benchmark program

struct Kind {
  int cases = 0;
  int items = 0;
  void Add(int n) {
    cases += n > 0 ? 1 : 0;
    items += n;
  }
};

// The message without its positions and numbers, to group refusals.
std::string Shape(const std::string& message) {
  std::string s;
  for (const char ch : message) {
    if (ch == '(') break;
    s += (ch >= '0' && ch <= '9') ? 'N' : ch;
  }
  return s.substr(0, 90);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: raster_property DIR [--cases N] [--seed S] [--list]\n");
    return 2;
  }
  const std::string dir = argv[1];
  int cases = 3000;
  uint64_t seed = 1;
  bool list = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--cases" && i + 1 < argc) {
      cases = std::atoi(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--list") {
      list = true;
    } else {
      std::fprintf(stderr, "raster_property: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  cv::setNumThreads(1);
  std::map<int, int> exits;
  std::map<std::string, int> refusals;
  Kind portals_dropped, regions_exact, regions_dropped, openings, any;
  int invalid = 0;
  double generate_s = 0.0, convert_s = 0.0;
  for (int i = 0; i < cases; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const fixtures::RasterPropertyCase c = fixtures::MakeRasterPropertyCase(seed, i);
    const auto t1 = std::chrono::steady_clock::now();
    const core::Result<fixtures::RasterPropertyOutcome> r =
        fixtures::RunRasterPropertyCase(c, dir, "case");
    const auto t2 = std::chrono::steady_clock::now();
    generate_s += std::chrono::duration<double>(t1 - t0).count();
    convert_s += std::chrono::duration<double>(t2 - t1).count();
    if (!r.ok()) {
      std::fprintf(stderr, "raster_property: %s\n", r.status().ToString().c_str());
      return 1;
    }
    ++exits[r->exit_code];
    invalid += r->exit_code == 5 ? 1 : 0;
    if (r->exit_code != 0 && r->exit_code != 5) ++refusals[Shape(r->error)];
    portals_dropped.Add(r->portals_dropped);
    regions_exact.Add(r->regions_exact);
    regions_dropped.Add(r->regions_dropped);
    openings.Add(r->openings_without_portal);
    any.Add(r->Repaired() ? 1 : 0);
    if (list && (r->exit_code != 0 || r->Repaired())) {
      std::printf("case %d: exit %d %s| %d/%d/%d/%d | %s\n", i, r->exit_code, r->error.c_str(),
                  r->portals_dropped, r->regions_exact, r->regions_dropped,
                  r->openings_without_portal, c.description.c_str());
    }
  }
  const int converted = exits[0] + exits[5];
  auto pct = [&](int n, int of) { return of > 0 ? 100.0 * n / of : 0.0; };
  std::printf(
      "| cases | seed | converted | refused (exit 3) | other exits | invalid graphs | "
      "net acted (cases) | portals dropped | regions kept at pixel accuracy | regions "
      "dropped | openings without portal | generate (s) | convert (s) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::printf(
      "| %d | %llu | %d | %d | %d | %d | %d (%.1f %%) | %d in %d cases | %d in %d cases | "
      "%d in %d cases | %d in %d cases | %.1f | %.1f |\n",
      cases, static_cast<unsigned long long>(seed), converted, exits[3],
      cases - converted - exits[3], invalid, any.cases, pct(any.cases, converted),
      portals_dropped.items, portals_dropped.cases, regions_exact.items, regions_exact.cases,
      regions_dropped.items, regions_dropped.cases, openings.items, openings.cases, generate_s,
      convert_s);
  if (!refusals.empty()) {
    std::printf("\nRefusals (exit 3) by message:\n\n");
    for (const auto& [message, n] : refusals) std::printf("- %d: %s\n", n, message.c_str());
  }
  // Invalid graphs are reported in the table (the unit test RasterProperty fails on them).
  return 0;
}
