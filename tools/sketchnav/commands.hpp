#pragma once
/// @file
/// The subcommands of `sketchnav`. Each `Register*` adds one subcommand to the app; when the
/// subcommand runs, its callback stores the outcome in `outcome`, which main() turns into one
/// stderr line and an exit code (2 usage, 3 bad input, 4 infeasible, 5 internal).

#include <CLI/CLI.hpp>

#include "sketchnav/core/status.hpp"

namespace sketchnav::tools {

/// What a subcommand reports back to main().
struct Outcome {
  core::Status status;
};

void RegisterSketch2Graph(CLI::App& app, Outcome& outcome);
void RegisterGraph(CLI::App& app, Outcome& outcome);
void RegisterRender(CLI::App& app, Outcome& outcome);
void RegisterSamples(CLI::App& app, Outcome& outcome);
void RegisterAlign(CLI::App& app, Outcome& outcome);
void RegisterPlan(CLI::App& app, Outcome& outcome);

}  // namespace sketchnav::tools
