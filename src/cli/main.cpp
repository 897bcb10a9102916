#include <iostream>
#include <string_view>

#include "cli/commands.h"
#include "cli/common.h"
#include "core/files.h"
#ifdef PIPECLIMB_PICTURES
#include "render/render.h"
#include "report/report.h"
#endif

#ifndef PIPECLIMB_VERSION
#define PIPECLIMB_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace pipeclimb::cli;
#ifndef PIPECLIMB_PICTURES
  // The commands that draw run in pipeclimb-pictures (commands.h).
  if (argc >= 2 &&
      (std::string_view(argv[1]) == "render" || std::string_view(argv[1]) == "report" ||
       ((std::string_view(argv[1]) == "survey" || std::string_view(argv[1]) == "design") &&
        OutGiven(argc, argv))))
    return RunPictures(argc, argv);
#endif
  // Before any thread starts: SIGINT/SIGTERM/SIGHUP remove temporary outputs, then exit.
  pipeclimb::files::InstallSignalCleanup();
  CLI::App app{
      "pipeclimb: route geometry, track paths, clearance checks and reports for in-pipe "
      "climbing robots of the Modular Pipe Climber III kind."};
  app.name("pipeclimb");
  app.set_version_flag("--version", std::string("pipeclimb ") + PIPECLIMB_VERSION);
  app.require_subcommand(0, 1);
  Runner run;
  SetupInfo(app, &run);
  SetupExport(app, &run);
  SetupPaths(app, &run);
  SetupRobot(app, &run);
  SetupEnvelope(app, &run);
  SetupCheck(app, &run);
  SetupSimulate(app, &run);
#ifdef PIPECLIMB_PICTURES
  SetupRender(app, &run);
  SetupReport(app, &run);
#else
  // Listed for --help; run by pipeclimb-pictures (forwarded above).
  app.add_subcommand("render", kRenderHelp)->allow_extras();
  app.add_subcommand("report", kReportHelp)->allow_extras();
#endif
  SetupImport(app, &run);
#ifdef PIPECLIMB_PICTURES
  SetupSurvey(app, &run, [](const pipeclimb::survey::Result& r, const std::string& dir) {
    pipeclimb::render::WriteSurveyOverview(r, dir + "/overview.png");
    return std::vector<std::string>{"overview.png"};
  });
  SetupDesign(
      app, &run,
      [](const pipeclimb::design::Plan& plan,
         const std::vector<pipeclimb::design::VariantResult>& results, const std::string& dir) {
        pipeclimb::report::WriteDesignPage(plan, results, dir, PIPECLIMB_VERSION);
      });
#else
  SetupSurvey(app, &run);
  SetupDesign(app, &run);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "pipeclimb: error: " << e.what() << "\nRun with --help for more information.\n";
    return kInvalidInput;
  }
  if (!run) {
    std::cerr << "pipeclimb: error: a subcommand is required (";
    bool first = true;
    for (const CLI::App* sub : app.get_subcommands({})) {
      std::cerr << (first ? "" : ", ") << sub->get_name();
      first = false;
    }
    std::cerr << ")\nRun with --help for more information.\n";
    return kInvalidInput;
  }
  return Guarded(run);
}
