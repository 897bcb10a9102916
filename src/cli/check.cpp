// `pipeclimb check NET... [--mu all|LIST] [--step-mm X] [--strict] [--json]`: the passability and
// clearance verdicts of docs/model.md §7 with margins and locations (pipeclimb-check/1). Exit 0 all
// pass, 1 a failure.
#include <iostream>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/options.h"
#include "records/records.h"

namespace pipeclimb::cli {
namespace {

struct CheckOptions {
  std::vector<std::string> networks;
  std::string robot;
  std::string mu = "all";
  double sweep_deg = 0;
  double step_mm = verdicts::kDefaultStepMm;
  int jobs = 0;
  bool strict = false;
  bool json = false;
  WallOptions wall;
};

int RunCheck(const CheckOptions& opt) {
  const std::vector<double> mus =
      ParseMuOption(opt.mu == "all" && opt.sweep_deg > 0 ? "" : opt.mu, opt.sweep_deg);
  const robot::Robot robot = LoadRobotOption(opt.robot);
  const auto studies = LoadStudies(opt.networks, robot, opt.wall.ToStudy());
  for (const auto& s : studies) CheckPoseWork(*s, mus.size(), opt.step_mm);
  bool any_fail = false;
  std::vector<records::CheckRun> runs;
  for (const auto& s : studies) {
    const verdicts::CheckResult& res = s->Check(mus, opt.step_mm, opt.jobs);
    any_fail = any_fail || res.Failed(opt.strict);
    runs.push_back(
        {&s->route(), &res, robot.name, mus.size(), opt.step_mm, opt.strict, opt.wall.wall});
  }
  if (opt.json) {
    PrintJsonDocs(runs.size(),
                  [&](JsonWriter& w, size_t i) { records::WriteCheckJson(w, runs[i]); });
  } else {
    for (size_t i = 0; i < runs.size(); ++i) {
      if (i) std::cout << "\n";
      records::WriteCheckText(std::cout, runs[i]);
    }
  }
  return any_fail ? kCheckFailed : kOk;
}

}  // namespace

void SetupCheck(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<CheckOptions>();
  CLI::App* sub = app.add_subcommand(
      "check",
      "Passability and clearance verdicts (fit, stroke, tilt, contact, chassis, traction, "
      "branch) with margins and where; exit 0 all pass, 1 a failure");
  sub->add_option("networks", opt->networks, "Network files")->required();
  sub->add_option("--robot", opt->robot, "Robot file (default: the built-in MPC-III)");
  sub->add_option("--mu", opt->mu,
                  "Orientations: \"all\" (default, 0..119 at 1°) or degrees, comma-separated");
  sub->add_option("--sweep", opt->sweep_deg, "Sweep one 120° period at this step, degrees")
      ->check(Decimal(0.1, 120, End::kClosed, End::kClosed, "deg"));
  sub->add_option("--jobs", opt->jobs,
                  "Threads for the orientations (default 0: every core; the result is the same)")
      ->check(Whole(0, 256));
  sub->add_option("--step-mm", opt->step_mm,
                  "Body-centre station spacing along the route, mm (default 5)")
      ->check(Decimal(0.05, 1e5, End::kClosed, End::kClosed, "mm"));
  sub->add_flag("--strict", opt->strict, "Warnings fail too");
  sub->add_flag(
      "--json", opt->json,
      "JSON (pipeclimb-check/1): {\"verdict\", \"checks\": [...], \"orientations\": [...]}");
  AddWallOptions(sub, &opt->wall);
  sub->callback([opt, run] { *run = [opt] { return RunCheck(*opt); }; });
}

}  // namespace pipeclimb::cli
