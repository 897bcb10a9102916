// `pipeclimb paths NET... [--mu LIST|all | --sweep STEP_DEG] [--robot F] [--json|--csv]`:
// per-track path length and ideal 3-OOD track speed per fitting and in total, and the timeline
// (pipeclimb-paths/1).
#include <iostream>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/options.h"
#include "core/limits.h"
#include "records/records.h"

namespace pipeclimb::cli {
namespace {

struct PathsOptions {
  std::vector<std::string> networks;
  std::string robot;
  std::string mu;
  double sweep_deg = 0;
  bool json = false;
  bool csv = false;
};

int RunPaths(const PathsOptions& opt) {
  if (opt.json && opt.csv)
    throw InputError("command line", {}, "--json/--csv", "give one of --json and --csv");
  const std::vector<double> mus = ParseMuOption(opt.mu, opt.sweep_deg);
  const robot::Robot robot = LoadRobotOption(opt.robot);
  const auto studies = LoadStudies(opt.networks, robot);
  std::vector<const records::Paths*> all;
  for (const auto& s : studies) {
    s->timeline();  // the route fits the robot
    CheckLimit(static_cast<double>(mus.size()) * s->network().fittings.size(),
               limits::kMaxPathRecords, "--mu", "orientations x fittings of " + s->path(),
               "fewer orientations");
    all.push_back(&s->Paths(mus));
  }
  if (opt.json) {
    PrintJsonDocs(all.size(),
                  [&](JsonWriter& w, size_t i) { records::WritePathsJson(w, *all[i]); });
  } else if (opt.csv) {
    records::WritePathsCsvHeader(std::cout);
    for (const auto* p : all) {
      records::WritePathsCsv(std::cout, *p);
      CheckStdout();
    }
  } else {
    for (size_t i = 0; i < all.size(); ++i) {
      if (i) std::cout << "\n";
      records::WritePathsText(std::cout, *all[i]);
    }
  }
  return kOk;
}

}  // namespace

void SetupPaths(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<PathsOptions>();
  CLI::App* sub = app.add_subcommand(
      "paths",
      "Per-track path lengths and ideal 3-OOD track speeds per fitting and in total, for "
      "each orientation mu; the timeline of the body centre");
  sub->add_option("networks", opt->networks, "Network files")->required();
  sub->add_option("--robot", opt->robot, "Robot file (default: the built-in MPC-III)");
  sub->add_option(
      "--mu", opt->mu,
      "Orientations in degrees, comma-separated, or \"all\" (0..119 at 1°); default 0,30,60");
  sub->add_option("--sweep", opt->sweep_deg, "Sweep one 120° period at this step, degrees")
      ->check(Decimal(0.1, 120, End::kClosed, End::kClosed, "deg"));
  sub->add_flag("--json", opt->json, "JSON (pipeclimb-paths/1)");
  sub->add_flag("--csv", opt->csv, "CSV, one row per orientation, fitting and track");
  sub->callback([opt, run] { *run = [opt] { return RunPaths(*opt); }; });
}

}  // namespace pipeclimb::cli
