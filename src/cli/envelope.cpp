// `pipeclimb envelope NET [--mu LIST|all | --sweep STEP] [--step-mm X] [--csv|--json]`: per module
// the front/rear compression, tilt and rollers in contact along the route, and their min/max per
// fitting and over the route (MODEL.md §6).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include "analysis/envelope.h"
#include "cli/analysis_common.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "core/limits.h"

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

struct Range {
  double c_min = std::numeric_limits<double>::infinity(), c_max = -std::numeric_limits<double>::infinity();
  double tilt_max = 0;
  int contacts_min = 1 << 30;
  double n_max = 0;
  void Add(const analysis::ModuleState& m) {
    c_min = std::min({c_min, m.c_front, m.c_rear});
    c_max = std::max({c_max, m.c_front, m.c_rear});
    tilt_max = std::max(tilt_max, m.tilt_deg);
    contacts_min = std::min(contacts_min, m.contacts);
    n_max = std::max(n_max, m.normal_n);
  }
  nlohmann::json Json() const {
    return {{"compression_min_mm", Round(c_min, 4)}, {"compression_max_mm", Round(c_max, 4)},
            {"tilt_max_deg", Round(tilt_max, 4)}, {"contacts_min", contacts_min}, {"normal_max_n", Round(n_max, 3)}};
  }
  std::string Text() const {
    return Fixed(c_min, 2) + ".." + Fixed(c_max, 2) + " mm, tilt " + Fixed(tilt_max, 2) + "°, " +
           std::to_string(contacts_min) + "+ rollers";
  }
};

int RunEnvelope(const EnvelopeOptions& opt) {
  if (opt.csv && opt.json) throw InputError("command line", {}, "--json/--csv", "give one of --json and --csv");
  std::vector<double> mus = ParseMuOption(opt.mu, opt.sweep_deg);
  robot::Robot robot = LoadRobotOption(opt.robot);
  AnalysedRoute ar(opt.network, opt.wall);
  CheckRouteFitsRobot(ar.route, robot);
  const network::Network& net = ar.route.network();
  CheckPoseWork(ar.route, robot, mus.size(), opt.step_mm);
  analysis::PoseSolver solver(ar.route, robot, *ar.wall);
  const auto stations = analysis::Stations(ar.route, robot, opt.step_mm);
  // One orientation at a time, each pose streamed or folded into its ranges as it is solved:
  // memory does not grow with the route.
  if (opt.csv) {
    std::cout << "mu_deg,s_mm,index,type,module,c_front_mm,c_rear_mm,tilt_deg,contacts,normal_n,"
                 "delta_e1_mm,delta_e2_mm,chassis_clearance_mm,balanced\n";
    for (double mu : mus) {
      analysis::ForEachPose(solver, stations, mu, [&](const analysis::PoseState& p) {
        for (int i = 0; i < 3; ++i) {
          const auto& m = p.modules[i];
          std::cout << mu << "," << Fixed(p.s, 3) << "," << p.fitting << ","
                    << network::ToString(net.fittings[p.fitting].type) << "," << static_cast<char>('A' + i) << ","
                    << Fixed(m.c_front, 4) << "," << Fixed(m.c_rear, 4) << "," << Fixed(m.tilt_deg, 4) << ","
                    << m.contacts << "," << Fixed(m.normal_n, 3) << "," << Fixed(p.delta_e1, 4) << ","
                    << Fixed(p.delta_e2, 4) << "," << Fixed(p.chassis_clearance_mm, 3) << ","
                    << (p.balanced ? 1 : 0) << "\n";
        }
      });
      CheckStdout();
    }
    return kOk;
  }
  nlohmann::json doc;
  doc["format"] = "pipeclimb-envelope/1";
  doc["file"] = net.file;
  doc["name"] = net.name;
  doc["step_mm"] = opt.step_mm;
  doc["orientations"] = nlohmann::json::array();
  if (!opt.json) std::cout << net.name << "  (" << net.file << ")\n";
  for (double mu : mus) {
    std::vector<std::array<Range, 3>> per(net.fittings.size());
    std::array<Range, 3> route_range;
    analysis::ForEachPose(solver, stations, mu, [&](const analysis::PoseState& p) {
      for (int i = 0; i < 3; ++i) {
        per[p.fitting][i].Add(p.modules[i]);
        route_range[i].Add(p.modules[i]);
      }
    });
    if (opt.json) {
      nlohmann::json o = {{"mu_deg", mu}, {"fittings", nlohmann::json::array()}};
      for (size_t f = 0; f < per.size(); ++f) {
        if (per[f][0].contacts_min == (1 << 30)) continue;  // no station in it
        nlohmann::json fj = {{"index", f}, {"type", std::string(network::ToString(net.fittings[f].type))},
                             {"modules", nlohmann::json::array()}};
        for (int i = 0; i < 3; ++i) {
          nlohmann::json mj = per[f][i].Json();
          mj["id"] = std::string(1, static_cast<char>('A' + i));
          fj["modules"].push_back(mj);
        }
        o["fittings"].push_back(fj);
      }
      o["route"] = nlohmann::json::array();
      for (int i = 0; i < 3; ++i) {
        nlohmann::json mj = route_range[i].Json();
        mj["id"] = std::string(1, static_cast<char>('A' + i));
        o["route"].push_back(mj);
      }
      doc["orientations"].push_back(o);
      continue;
    }
    std::cout << "\nmu = " << Fixed(mu, 1) << " deg (compression min..max over front and rear linkages)\n";
    Table t({"#", "fitting", "module A", "module B", "module C"});
    for (size_t f = 0; f < per.size(); ++f) {
      if (per[f][0].contacts_min == (1 << 30)) continue;
      t.Add({std::to_string(f), net.fittings[f].Describe(), per[f][0].Text(), per[f][1].Text(), per[f][2].Text()});
    }
    t.Add({"", "route", route_range[0].Text(), route_range[1].Text(), route_range[2].Text()});
    t.Print(std::cout);
  }
  if (opt.json) PrintJson(doc);
  return kOk;
}

}  // namespace

void SetupEnvelope(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<EnvelopeOptions>();
  CLI::App* sub = app.add_subcommand(
      "envelope", "Module compression envelopes: per module the front/rear compression, tilt and "
                  "rollers in contact along the route, with min/max per fitting and over the route");
  sub->add_option("network", opt->network, "Network file")->required();
  sub->add_option("--robot", opt->robot, "Robot file (default: the built-in MPC-III)");
  sub->add_option("--mu", opt->mu, "Orientations in degrees, comma-separated, or \"all\"; default 0,30,60");
  sub->add_option("--sweep", opt->sweep_deg, "Sweep one 120° period at this step, degrees")
      ->check(Decimal(0.1, 120, End::kClosed, End::kClosed, "deg"));
  sub->add_option("--step-mm", opt->step_mm, "Body-centre station spacing, mm (default 5)")
      ->check(Decimal(0.05, 1e5, End::kClosed, End::kClosed, "mm"));
  sub->add_flag("--csv", opt->csv, "CSV along s: one row per orientation, station and module");
  sub->add_flag("--json", opt->json, "JSON: min/max per fitting and over the route");
  AddWallOptions(sub, &opt->wall);
  sub->callback([opt, run] { *run = [opt] { return RunEnvelope(*opt); }; });
}

}  // namespace pipeclimb::cli
