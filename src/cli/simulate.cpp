// `pipeclimb simulate NET --mu DEG [--drive 3ood|cascade|locked|scheduled] [--dt-ms X]
// [--csv F] [--json] [--compare]`: the load-driven simulation of MODEL.md §5.
#include <cmath>
#include <iostream>
#include <sstream>

#include "cli/analysis_common.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "core/limits.h"
#include "kinematics/paths.h"
#include "dynamics/simulate.h"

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
  WallOptions wall;
};

void WriteSeriesCsv(const dynamics::SimResult& r, std::ostream& os) {
  os.precision(8);
  os << "t_s,s_mm,v_mm_s";
  for (char id : {'A', 'B', 'C'})
    os << ",u_" << id << "_mm_s,g_" << id << "_mm_s,slip_" << id << "_mm_s,F_" << id << "_n,N_" << id << "_n";
  os << ",motor_torque_nm,motor_power_w,motor_rpm\n";
  for (const auto& s : r.series) {
    os << s.t_s << "," << s.s_mm << "," << s.v_mm_s;
    for (int i = 0; i < 3; ++i)
      os << "," << s.u_mm_s[i] << "," << s.g_mm_s[i] << "," << s.slip_mm_s[i] << "," << s.force_n[i] << "," << s.normal_n[i];
    os << "," << s.motor_torque_nm << "," << s.motor_power_w << "," << s.motor_rpm << "\n";
  }
}

nlohmann::json SummaryJson(const dynamics::SimSummary& s) {
  nlohmann::json j;
  j["completed"] = s.completed;
  j["traverse_time_s"] = Round(s.traverse_time_s, 4);
  j["kinematic_time_s"] = Round(s.kinematic_time_s, 4);
  j["distance_mm"] = Round(s.distance_mm, 3);
  j["lost_mm"] = Round(s.lost_mm, 4);
  j["energy"] = {{"motor_J", Round(s.energy.motor_j, 5)},
                 {"potential_J", Round(s.energy.potential_j, 5)},
                 {"kinetic_J", Round(s.energy.kinetic_j, 6)},
                 {"slip_J", Round(s.energy.slip_j, 5)},
                 {"rolling_J", Round(s.energy.rolling_j, 5)},
                 {"balance_error", Round(s.energy.BalanceError(), 6)}};
  j["tracks"] = nlohmann::json::array();
  for (int i = 0; i < 3; ++i)
    j["tracks"].push_back({{"id", std::string(1, static_cast<char>('A' + i))},
                           {"rms_slip_mm_s", Round(s.rms_slip_mm_s[i], 5)},
                           {"max_slip_mm_s", Round(s.max_slip_mm_s[i], 5)}});
  j["climb_margin"] = std::isfinite(s.climb_margin) ? nlohmann::json(Round(s.climb_margin, 4)) : nlohmann::json(nullptr);
  return j;
}

int RunSimulate(const SimulateOptions& opt) {
  if (opt.compare && !opt.csv.empty()) throw InputError("command line", {}, "--csv", "--csv writes one drive's series; not with --compare");
  int z = opt.cascade_z == "A" ? 0 : opt.cascade_z == "B" ? 1 : 2;
  robot::Robot robot = LoadRobotOption(opt.robot);
  CheckOutputFiles({{"--csv", opt.csv}}, {opt.network, opt.robot});
  AnalysedRoute ar(opt.network, opt.wall);
  {
    const kinematics::Timeline tl = kinematics::MakeTimeline(ar.route, robot);  // route fits robot
    const double limit_s = dynamics::SimOptions{}.time_limit_factor * std::max(tl.traverse_time_s, 1.0);
    CheckLimit(limit_s / (1e-3 * opt.dt_ms), limits::kMaxSimulationSteps, "--dt-ms",
               "integrator steps over the " + Fixed(limit_s, 1) + " s time limit",
               "use a larger --dt-ms");
  }
  std::vector<dynamics::Layout> layouts;
  if (opt.compare)
    layouts = {dynamics::Layout::k3ood, dynamics::Layout::kCascade, dynamics::Layout::kLocked, dynamics::Layout::kScheduled};
  else
    layouts = {dynamics::ParseLayout(opt.drive)};
  std::vector<dynamics::SimResult> results;
  for (auto l : layouts) {
    dynamics::SimOptions so;
    so.layout = l;
    so.cascade_z = z;
    so.design_mu_deg = opt.design_mu_deg;
    so.dt_s = 1e-3 * opt.dt_ms;
    so.record = !opt.csv.empty();
    so.dc_motor = opt.motor == "dc" && l != dynamics::Layout::kScheduled;
    if (opt.motor == "dc" && !opt.compare && l == dynamics::Layout::kScheduled)
      throw InputError("command line", {}, "--motor", "dc is not for the scheduled drive (three speed-controlled motors)");
    results.push_back(dynamics::Simulate(ar.route, robot, *ar.wall, opt.mu_deg, so));
  }
  if (!opt.csv.empty()) {
    files::AtomicFile file(opt.csv);
    WriteSeriesCsv(results.front(), file.out());
    file.Commit();
  }
  const network::Network& net = ar.route.network();
  if (opt.json) {
    nlohmann::json j;
    j["format"] = "pipeclimb-simulate/1";
    j["file"] = net.file;
    j["name"] = net.name;
    j["mu_deg"] = opt.mu_deg;
    j["dt_ms"] = opt.dt_ms;
    if (opt.compare) {
      j["drives"] = nlohmann::json::array();
      for (size_t k = 0; k < layouts.size(); ++k)
        j["drives"].push_back({{"drive", std::string(dynamics::ToString(layouts[k]))}, {"summary", SummaryJson(results[k].summary)}});
    } else {
      j["drive"] = std::string(dynamics::ToString(layouts[0]));
      j["summary"] = SummaryJson(results[0].summary);
    }
    PrintJson(j);
    return kOk;
  }
  std::cout << net.name << "  (" << net.file << "), mu = " << Fixed(opt.mu_deg, 1) << " deg, step "
            << Fixed(opt.dt_ms, 2) << " ms\n\n";
  std::vector<std::string> header = {"quantity"};
  for (auto l : layouts) header.push_back(std::string(dynamics::ToString(l)));
  Table t(header);
  auto row = [&](const std::string& name, auto get) {
    std::vector<std::string> r = {name};
    for (const auto& res : results) r.push_back(get(res.summary));
    t.Add(r);
  };
  row("traverse time s", [](const auto& s) { return s.completed ? Fixed(s.traverse_time_s, 3) : "stalled at " + Fixed(s.distance_mm, 0) + " mm"; });
  row("kinematic time s", [](const auto& s) { return Fixed(s.kinematic_time_s, 3); });
  row("tracks ahead of body mm", [](const auto& s) { return Fixed(s.lost_mm, 2); });
  row("motor work J", [](const auto& s) { return Fixed(s.energy.motor_j, 3); });
  row("potential J", [](const auto& s) { return Fixed(s.energy.potential_j, 3); });
  row("slip loss J", [](const auto& s) { return Fixed(s.energy.slip_j, 4); });
  row("rolling loss J", [](const auto& s) { return Fixed(s.energy.rolling_j, 3); });
  row("balance error %", [](const auto& s) { return Fixed(100 * s.energy.BalanceError(), 4); });
  for (int i = 0; i < 3; ++i) {
    std::string id(1, static_cast<char>('A' + i));
    row("rms / max slip " + id + " mm/s", [i](const auto& s) { return Fixed(s.rms_slip_mm_s[i], 3) + " / " + Fixed(s.max_slip_mm_s[i], 2); });
  }
  row("climb margin x", [](const auto& s) { return std::isfinite(s.climb_margin) ? Fixed(s.climb_margin, 3) : "-"; });
  t.Print(std::cout);
  return kOk;
}

}  // namespace

void SetupSimulate(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand(
      "simulate", "Load-driven simulation: body speed, track speeds, slip, traction and normal "
                  "forces, motor torque and power; traverse time and the energy balance");
  sub->add_option("network", opt->network, "Network file")->required();
  sub->add_option("--robot", opt->robot, "Robot file (default: the built-in MPC-III)");
  sub->add_option("--mu", opt->mu_deg, "Orientation, degrees (default 0)")->check(Decimal(-360, 360, End::kClosed, End::kClosed, "deg"));
  sub->add_option("--drive", opt->drive, "Drive layout: 3ood (default), cascade, locked, scheduled")
      ->check(CLI::IsMember({"3ood", "cascade", "locked", "scheduled"}));
  sub->add_option("--cascade-z", opt->cascade_z, "Cascade: the track on the first differential's own output (A, B, C)")
      ->check(CLI::IsMember({"A", "B", "C"}));
  sub->add_option("--design-mu", opt->design_mu_deg, "Scheduled: the orientation its speeds were computed for, degrees")
      ->check(Decimal(-360, 360, End::kClosed, End::kClosed, "deg"));
  sub->add_option("--dt-ms", opt->dt_ms, "Integrator step, ms (default 10)")->check(Decimal(0.01, 1000, End::kClosed, End::kClosed, "ms"));
  sub->add_option("--csv", opt->csv, "Write the time series to this CSV file");
  sub->add_flag("--json", opt->json, "JSON summary");
  sub->add_option("--motor", opt->motor, "Motor: speed (a speed source at the robot's input_rpm, default) or dc (the robot's DC motor line; the scheduled drive keeps its speed-controlled motors)")
      ->check(CLI::IsMember({"speed", "dc"}));
  sub->add_flag("--compare", opt->compare, "Run 3ood, cascade, locked and scheduled side by side");
  AddWallOptions(sub, &opt->wall);
  sub->callback([opt, run] { *run = [opt] { return RunSimulate(*opt); }; });
}

}  // namespace pipeclimb::cli
