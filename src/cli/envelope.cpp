// `pipeclimb envelope NET [--mu LIST|all | --sweep STEP] [--step-mm X] [--csv|--json]`: per module
// the front/rear compression, tilt and rollers in contact along the route, and their min/max per
// fitting and over the route (pipeclimb-envelope/1, docs/model.md §6).
#include <iostream>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/options.h"
#include "records/records.h"

namespace pipeclimb::cli {
namespace {

struct EnvelopeOptions {
  std::string network;
  std::string robot;
  std::string mu;
  double sweep_deg = 0;
  double step_mm = 5;
  bool csv = false;
  bool json = false;
  WallOptions wall;
};

int RunEnvelope(const EnvelopeOptions& opt) {
  if (opt.csv && opt.json)
    throw InputError("command line", {}, "--json/--csv", "give one of --json and --csv");
  const std::vector<double> mus = ParseMuOption(opt.mu, opt.sweep_deg);
  const robot::Robot robot = LoadRobotOption(opt.robot);
  study::Study study(opt.network, robot, opt.wall.ToStudy());
  NoteInput(study);
  CheckPoseWork(study, mus.size(), opt.step_mm);
  const network::Route& route = study.route();
  const std::vector<double> display = mechanics::Stations(route, robot, opt.step_mm);
  // One orientation at a time, each pose streamed or folded into its ranges as it is solved:
  // memory does not grow with the route. Only the poses within the robot's reach.
  if (opt.csv) {
    records::WriteEnvelopeCsvHeader(std::cout);
    for (double mu : mus) {
      const auto stations = verdicts::ReachedStations(study.Traverse(mu), display);
      mechanics::ForEachPose(study.solver(), stations, mu, [&](const mechanics::PoseState& p) {
        records::WriteEnvelopeCsvRow(std::cout, route, mu, p);
      });
      CheckStdout();
    }
    return kOk;
  }
  records::Envelope env(route, opt.step_mm);
  for (double mu : mus) {
    const verdicts::Traversal& t = study.Traverse(mu);
    env.BeginOrientation(mu, t);
    mechanics::ForEachPose(study.solver(), verdicts::ReachedStations(t, display), mu,
                           [&](const mechanics::PoseState& p) { env.Add(p); });
  }
  if (opt.json)
    PrintJsonDocs(1, [&](JsonWriter& w, size_t) { env.WriteJson(w); });
  else
    env.WriteText(std::cout);
  return kOk;
}

}  // namespace

void SetupEnvelope(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<EnvelopeOptions>();
  CLI::App* sub = app.add_subcommand(
      "envelope",
      "Module compression envelopes: per module the front/rear compression, tilt and "
      "rollers in contact along the route, with min/max per fitting and over the route");
  sub->add_option("network", opt->network, "Network file")->required();
  sub->add_option("--robot", opt->robot, "Robot file (default: the built-in MPC-III)");
  sub->add_option("--mu", opt->mu,
                  "Orientations in degrees, comma-separated, or \"all\"; default 0,30,60");
  sub->add_option("--sweep", opt->sweep_deg, "Sweep one 120° period at this step, degrees")
      ->check(Decimal(0.1, 120, End::kClosed, End::kClosed, "deg"));
  sub->add_option("--step-mm", opt->step_mm,
                  "Display spacing of the body-centre stations, mm (default 5); located contact "
                  "changes and extremes are added")
      ->check(Decimal(0.05, 1e5, End::kClosed, End::kClosed, "mm"));
  sub->add_flag("--csv", opt->csv, "CSV along s: one row per orientation, station and module");
  sub->add_flag("--json", opt->json, "JSON: min/max per fitting and over the route");
  AddWallOptions(sub, &opt->wall);
  sub->callback([opt, run] { *run = [opt] { return RunEnvelope(*opt); }; });
}

}  // namespace pipeclimb::cli
