// `pipeclimb simulate NET --mu DEG [--drive 3ood|cascade|locked|scheduled] [--dt-ms X]
// [--csv F] [--json] [--compare]`: the load-driven simulation of docs/model.md §5
// (pipeclimb-simulate/1).
#include <algorithm>
#include <iostream>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/options.h"
#include "core/format.h"
#include "core/limits.h"
#include "multibody/multibody.h"
#include "records/records.h"

namespace pipeclimb::cli {
namespace {

struct SimulateOptions {
  std::string network;
  std::string robot;
  double mu_deg = 0;
  std::string drive = "3ood";
  std::string cascade_z = "A";
  double design_mu_deg = 0;
  double dt_ms = 10;
  std::string csv;
  bool json = false;
  bool compare = false;
  std::string motor = "speed";
  std::string engine = "reduced";
  bool compare_engines = false;
  double mb_step_ms = 1;
  double mb_contact_stiffness = 3e5;
  double mb_mesh_tolerance_mm = 0.05;
  std::string mb_lateral = "on";
  std::vector<const CLI::Option*> mb_options;  ///< the --mb-* options, to refuse them unused
  WallOptions wall;
};

int RunSimulate(const SimulateOptions& opt) {
  if (opt.compare && !opt.csv.empty())
    throw InputError("command line", {}, "--csv",
                     "--csv writes one drive's series; not with --compare");
  if (opt.compare && opt.compare_engines)
    throw InputError("command line", {}, "--compare-engines",
                     "compares the engines for one drive; not with --compare");
  const bool multibody = opt.engine == "multibody" || opt.compare_engines;
  if (multibody) {
    dynamics::SimOptions probe;
    probe.layout = dynamics::ParseLayout(opt.drive);
    probe.dc_motor = opt.motor == "dc";
    multibody::CheckSupported(probe);
  }
  for (const CLI::Option* o : opt.mb_options)
    if (!multibody && o->count() > 0)
      throw InputError("command line", {}, o->get_name(),
                       "is the multibody engine's (with --engine multibody or --compare-engines)");
  if (multibody && opt.compare)
    throw InputError("command line", {}, "--engine",
                     "multibody runs one drive; --compare is the reduced model's");
  const int z = opt.cascade_z == "A" ? 0 : opt.cascade_z == "B" ? 1 : 2;
  const robot::Robot robot = LoadRobotOption(opt.robot);
  CheckOutputFiles({{"--csv", opt.csv}}, {opt.network, opt.robot});
  study::Study study(opt.network, robot, opt.wall.ToStudy());
  NoteInput(study);
  {
    const kinematics::Timeline& tl = study.timeline();  // the route fits the robot
    const double limit_s =
        dynamics::SimOptions{}.time_limit_factor * std::max(tl.traverse_time_s, 1.0);
    CheckLimit(limit_s / (1e-3 * opt.dt_ms), limits::kMaxSimulationSteps, "--dt-ms",
               "integrator steps over the " + format::Fixed(limit_s, 1) + " s time limit",
               "use a larger --dt-ms");
  }
  multibody::EngineOptions eng;
  eng.step_s = 1e-3 * opt.mb_step_ms;
  eng.contact_stiffness_n_m = opt.mb_contact_stiffness;
  eng.mesh_tolerance_mm = opt.mb_mesh_tolerance_mm;
  eng.lateral_friction = opt.mb_lateral == "on";
  if (multibody) {
    const kinematics::Timeline& tl = study.timeline();
    const double limit_s =
        dynamics::SimOptions{}.time_limit_factor * std::max(tl.traverse_time_s, 1.0);
    CheckLimit(limit_s / eng.step_s, limits::kMaxSimulationSteps, "--mb-step-ms",
               "multibody steps over the " + format::Fixed(limit_s, 1) + " s time limit",
               "use a larger --mb-step-ms");
  }
  std::vector<dynamics::Layout> layouts;
  if (opt.compare)
    layouts = {dynamics::Layout::k3ood, dynamics::Layout::kCascade, dynamics::Layout::kLocked,
               dynamics::Layout::kScheduled};
  else
    layouts = {dynamics::ParseLayout(opt.drive)};
  records::SimulateRun run;
  run.route = &study.route(), run.mu_deg = opt.mu_deg, run.dt_ms = opt.dt_ms;
  run.compare = opt.compare;
  run.compare_engines = opt.compare_engines;
  for (auto l : layouts) {
    if (opt.motor == "dc" && !opt.compare && l == dynamics::Layout::kScheduled)
      throw InputError("command line", {}, "--motor",
                       "dc is not for the scheduled drive (three speed-controlled motors)");
    dynamics::SimOptions so;
    so.layout = l;
    so.cascade_z = z;
    so.design_mu_deg = opt.design_mu_deg;
    so.dt_s = 1e-3 * opt.dt_ms;
    so.record = !opt.csv.empty();
    so.dc_motor = opt.motor == "dc" && l != dynamics::Layout::kScheduled;
    if (opt.engine == "reduced" || opt.compare_engines)
      run.runs.push_back({l, &study.Simulate(opt.mu_deg, so), "reduced"});
    if (multibody) {
      run.runs.push_back({l, &study.SimulateMultibody(opt.mu_deg, so, eng), "multibody"});
      run.multibody_engine = multibody::EngineName();
    }
  }
  if (!opt.csv.empty()) {
    files::AtomicFile file(opt.csv);
    records::WriteSeriesCsv(file.out(), *run.runs.front().result);
    file.Commit();
  }
  if (opt.json)
    PrintJsonDocs(1, [&](JsonWriter& w, size_t) { records::WriteSimulateJson(w, run); });
  else
    records::WriteSimulateText(std::cout, run);
  // Like a failed verdict: exit 1 when a drive does not get the robot through.
  for (const auto& r : run.runs)
    if (!r.result->summary.completed) return kCheckFailed;
  return kOk;
}

}  // namespace

void SetupSimulate(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "Load-driven simulation: body speed, track speeds, slip, traction and normal "
      "forces, motor torque and power; traverse time and the energy balance; exit 1 when the "
      "robot stalls or a verdict stops it");
  sub->add_option("network", opt->network, "Network file")->required();
  sub->add_option("--robot", opt->robot, "Robot file (default: the built-in MPC-III)");
  sub->add_option("--mu", opt->mu_deg, "Orientation, degrees (default 0)")
      ->check(Decimal(-360, 360, End::kClosed, End::kClosed, "deg"));
  sub->add_option("--drive", opt->drive, "Drive layout: 3ood (default), cascade, locked, scheduled")
      ->check(CLI::IsMember({"3ood", "cascade", "locked", "scheduled"}));
  sub->add_option("--cascade-z", opt->cascade_z,
                  "Cascade: the track on the first differential's own output (A, B, C)")
      ->check(CLI::IsMember({"A", "B", "C"}));
  sub->add_option("--design-mu", opt->design_mu_deg,
                  "Scheduled: the orientation its speeds were computed for, degrees")
      ->check(Decimal(-360, 360, End::kClosed, End::kClosed, "deg"));
  sub->add_option("--dt-ms", opt->dt_ms, "Integrator step, ms (default 10)")
      ->check(Decimal(0.01, 1000, End::kClosed, End::kClosed, "ms"));
  sub->add_option("--csv", opt->csv, "Write the time series to this CSV file");
  sub->add_flag("--json", opt->json, "JSON summary");
  sub->add_option("--motor", opt->motor,
                  "Motor: speed (a speed source at the robot's input_rpm, default) or dc (the "
                  "robot's DC motor line; the scheduled drive keeps its speed-controlled motors)")
      ->check(CLI::IsMember({"speed", "dc"}));
  sub->add_flag("--compare", opt->compare, "Run 3ood, cascade, locked and scheduled side by side");
  sub->add_option("--engine", opt->engine,
                  "reduced (the load-driven model, default) or multibody (the independent "
                  "multibody engine, Bullet; docs/model.md §9)")
      ->check(CLI::IsMember({"reduced", "multibody"}));
  sub->add_flag("--compare-engines", opt->compare_engines,
                "Run the drive with both engines side by side");
  opt->mb_options.push_back(
      sub->add_option("--mb-step-ms", opt->mb_step_ms, "Multibody: time step, ms (default 1)")
          ->check(Decimal(0.05, 10, End::kClosed, End::kClosed, "ms")));
  opt->mb_options.push_back(
      sub->add_option("--mb-contact-stiffness", opt->mb_contact_stiffness,
                      "Multibody: roller contact stiffness, N/m (default 3e5)")
          ->check(Decimal(1e3, 1e9, End::kClosed, End::kClosed, "N/m")));
  opt->mb_options.push_back(
      sub->add_option("--mb-mesh-tolerance-mm", opt->mb_mesh_tolerance_mm,
                      "Multibody: the bore mesh's tolerance, mm (default 0.05)")
          ->check(Decimal(0.01, 1, End::kClosed, End::kClosed, "mm")));
  opt->mb_options.push_back(
      sub->add_option("--mb-lateral-friction", opt->mb_lateral,
                      "Multibody: friction across the tracks reaches the body (on, default) or "
                      "each roller also rolls freely across its track (off: omni rollers, no "
                      "force across, the reduced model's assumption)")
          ->check(CLI::IsMember({"on", "off"})));
  AddWallOptions(sub, &opt->wall);
  sub->callback([opt, run] { *run = [opt] { return RunSimulate(*opt); }; });
}

}  // namespace pipeclimb::cli
