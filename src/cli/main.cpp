#include <iostream>

#include "cli/commands.h"
#include "cli/common.h"

#ifndef PIPECLIMB_VERSION
#define PIPECLIMB_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace pipeclimb::cli;
  CLI::App app{
      "pipeclimb: route geometry, track paths, clearance checks and reports for in-pipe "
      "climbing robots of the Modular Pipe Climber III kind."};
  app.set_version_flag("--version", std::string("pipeclimb ") + PIPECLIMB_VERSION);
  app.require_subcommand(1);
  Runner run;
  SetupInfo(app, &run);
  SetupExport(app, &run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message
    return kInvalidInput;
  }
  return Guarded(run);
}
