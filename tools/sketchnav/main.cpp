// sketchnav: one binary, one subcommand per pipeline step (docs/architecture.md).
#include <cstdio>
#include <exception>
#include <string>

#include "commands.hpp"

namespace {

int Fail(const std::string& message, int code) {
  std::fprintf(stderr, "sketchnav: error: %s\n", message.c_str());
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  using sketchnav::tools::Outcome;
  CLI::App app{
      "sketchnav: offline mission compiler and replay toolkit for indoor UAV teams flying with a "
      "floor-plan prior.",
      "sketchnav"};
  app.set_version_flag("--version", std::string("sketchnav ") + SKETCHNAV_VERSION);
  app.require_subcommand(1);
  app.get_formatter()->column_width(34);
  // Every flag's help shows its default (subcommands copy this setting when registered).
  app.option_defaults()->always_capture_default();

  Outcome outcome;
  sketchnav::tools::RegisterSketch2Graph(app, outcome);
  sketchnav::tools::RegisterGraph(app, outcome);
  sketchnav::tools::RegisterRender(app, outcome);
  sketchnav::tools::RegisterSamples(app, outcome);
  sketchnav::tools::RegisterAlign(app, outcome);
  sketchnav::tools::RegisterPlan(app, outcome);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return Fail(std::string(e.what()) + " (see --help)", 2);
  } catch (const std::exception& e) {
    // Nothing should throw past the library boundary; if something does, say so and exit 5.
    return Fail(std::string("internal error: ") + e.what(), 5);
  }
  if (!outcome.status.ok()) {
    return Fail(outcome.status.ToString(), static_cast<int>(outcome.status.code()));
  }
  return 0;
}
