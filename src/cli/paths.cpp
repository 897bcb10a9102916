// `pipeclimb paths NET... [--mu LIST|all | --sweep STEP_DEG] [--robot F] [--json|--csv]`:
// per-track path length and ideal 3-OOD track speed per fitting and in total, and the timeline.
#include <iostream>
#include <sstream>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/options.h"
#include "core/json_dump.h"
#include "core/limits.h"
#include "kinematics/paths.h"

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

struct NetworkPaths {
  network::Route route;
  kinematics::Timeline timeline;
  std::vector<kinematics::OrientationPaths> orientations;
  int worst = 0;  // index into orientations with the widest speed spread
};

std::string Id(int i) { return std::string(1, kinematics::kTrackIds[i]); }

constexpr const char* kOrientationsMark = "@orientations@";

nlohmann::json ToJson(const NetworkPaths& np, const robot::Robot& robot) {
  const network::Network& net = np.route.network();
  nlohmann::json j;
  j["format"] = "pipeclimb-paths/1";
  j["file"] = net.file;
  j["name"] = net.name;
  j["robot"] = robot.name;
  j["body_speed_mm_s"] = Round(np.timeline.body_speed_mm_s, 4);
  j["body_start_s_mm"] = Round(np.timeline.start_s_mm, 3);
  j["body_end_s_mm"] = Round(np.timeline.end_s_mm, 3);
  j["traverse_time_s"] = Round(np.timeline.traverse_time_s, 3);
  j["centerline_length_mm"] = Round(np.route.length(), 3);
  j["orientations"] = kOrientationsMark;
  const auto& w = np.orientations[np.worst];
  j["worst"] = {{"mu_deg", w.mu_deg},
                {"index", w.widest_fitting},
                {"type", std::string(network::ToString(net.fittings[w.widest_fitting].type))},
                {"speed_ratio_spread", Round(w.widest_spread, 6)},
                {"speed_spread_mm_s", Round(w.widest_spread * np.timeline.body_speed_mm_s, 4)}};
  return j;
}

nlohmann::json OrientationJson(const NetworkPaths& np, const kinematics::OrientationPaths& o) {
  const network::Network& net = np.route.network();
  {
    nlohmann::json oj;
    oj["mu_deg"] = o.mu_deg;
    oj["tracks"] = nlohmann::json::array();
    for (int i = 0; i < 3; ++i) oj["tracks"].push_back({{"id", Id(i)}, {"path_mm", Round(o.total_path_mm[i], 4)}});
    oj["segments"] = nlohmann::json::array();
    for (const auto& f : o.fittings) {
      const network::Fitting& fit = net.fittings[f.index];
      nlohmann::json sj = {{"index", f.index},
                           {"type", std::string(network::ToString(fit.type))},
                           {"description", fit.Describe()},
                           {"centerline_mm", Round(f.centerline_mm, 4)},
                           {"t_enter_s", Round(f.t_enter_s, 3)},
                           {"t_leave_s", Round(f.t_leave_s, 3)}};
      if (f.corner) sj["corner"] = true;
      sj["tracks"] = nlohmann::json::array();
      for (int i = 0; i < 3; ++i)
        sj["tracks"].push_back({{"id", Id(i)},
                                {"path_mm", Round(f.tracks[i].path_mm, 4)},
                                {"speed_ratio", Round(f.tracks[i].speed_ratio, 6)},
                                {"speed_mm_s", Round(f.tracks[i].speed_mm_s, 4)}});
      oj["segments"].push_back(sj);
    }
    oj["widest"] = {{"index", o.widest_fitting}, {"speed_ratio_spread", Round(o.widest_spread, 6)}};
    return oj;
  }
}

// Writes `text` with every line indented by `indent` spaces.
void WriteIndented(std::ostream& os, const std::string& text, int indent) {
  const std::string pad(indent, ' ');
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    os << pad;
    os.write(text.data() + pos, static_cast<std::streamsize>(end - pos));
    if (end < text.size()) os << '\n';
    pos = end + 1;
  }
}

// The document as nlohmann's dump(2) would print it, but streamed one orientation at a time, so
// a 10,000-fitting route's --mu all (870 MB of JSON) never sits in memory as one tree.
void StreamJson(const NetworkPaths& np, const robot::Robot& robot, std::ostream& os, int indent) {
  const std::string head = DumpJson(ToJson(np, robot), 2);
  const std::string mark = "\"orientations\": \"" + std::string(kOrientationsMark) + "\"";
  const size_t at = head.find(mark);
  WriteIndented(os, head.substr(0, at) + "\"orientations\": [", indent);
  os << "\n";
  for (size_t i = 0; i < np.orientations.size(); ++i) {
    WriteIndented(os, DumpJson(OrientationJson(np, np.orientations[i]), 2), indent + 4);
    os << (i + 1 < np.orientations.size() ? ",\n" : "\n");
    CheckStdout();
  }
  os << std::string(indent + 2, ' ') << "]";
  const std::string rest = head.substr(at + mark.size());  // ",\n  \"robot\": ...\n}"
  const size_t nl = rest.find('\n');
  os << rest.substr(0, nl);
  if (nl != std::string::npos) {
    os << '\n';
    WriteIndented(os, rest.substr(nl + 1), indent);
  }
}

void PrintTable(const NetworkPaths& np, std::ostream& os) {
  const network::Network& net = np.route.network();
  os << net.name << "  (" << net.file << ")\n";
  os << "body speed " << Fixed(np.timeline.body_speed_mm_s, 2) << " mm/s; the body centre runs from s = "
     << Fixed(np.timeline.start_s_mm, 1) << " to " << Fixed(np.timeline.end_s_mm, 1) << " mm in "
     << Fixed(np.timeline.traverse_time_s, 2) << " s\n";
  for (const auto& o : np.orientations) {
    os << "\nmu = " << Fixed(o.mu_deg, 1) << " deg\n";
    Table t({"#", "fitting", "centreline mm", "path A/B/C mm", "ratio A:B:C", "speed A/B/C mm/s",
             "body in..out s"});
    for (const auto& f : o.fittings) {
      const auto& tr = f.tracks;
      t.Add({std::to_string(f.index), net.fittings[f.index].Describe() + (f.corner ? " (corner)" : ""),
             Fixed(f.centerline_mm, 2),
             Fixed(tr[0].path_mm, 2) + " / " + Fixed(tr[1].path_mm, 2) + " / " + Fixed(tr[2].path_mm, 2),
             Fixed(tr[0].speed_ratio, 4) + " : " + Fixed(tr[1].speed_ratio, 4) + " : " + Fixed(tr[2].speed_ratio, 4),
             Fixed(tr[0].speed_mm_s, 2) + " / " + Fixed(tr[1].speed_mm_s, 2) + " / " + Fixed(tr[2].speed_mm_s, 2),
             Fixed(f.t_enter_s, 1) + ".." + Fixed(f.t_leave_s, 1)});
    }
    t.Add({"", "total", Fixed(np.route.length(), 2),
           Fixed(o.total_path_mm[0], 2) + " / " + Fixed(o.total_path_mm[1], 2) + " / " + Fixed(o.total_path_mm[2], 2),
           "", "", "0.0.." + Fixed(np.timeline.traverse_time_s, 1)});
    t.Print(os);
  }
  const auto& w = np.orientations[np.worst];
  os << "\nworst orientation: mu = " << Fixed(w.mu_deg, 1) << " deg, route[" << w.widest_fitting
     << "] (" << net.fittings[w.widest_fitting].Describe() << "): track speeds differ by "
     << Fixed(w.widest_spread, 4) << " x body speed = "
     << Fixed(w.widest_spread * np.timeline.body_speed_mm_s, 2) << " mm/s\n";
}

void PrintCsv(const NetworkPaths& np, std::ostream& os) {
  const network::Network& net = np.route.network();
  for (const auto& o : np.orientations)
    for (const auto& f : o.fittings)
      for (int i = 0; i < 3; ++i) {
        os << '"' << net.name << "\"," << o.mu_deg << "," << f.index << ","
           << network::ToString(net.fittings[f.index].type) << "," << Fixed(f.centerline_mm, 4) << ","
           << Id(i) << "," << Fixed(f.tracks[i].path_mm, 4) << "," << Fixed(f.tracks[i].speed_ratio, 6)
           << "," << Fixed(f.tracks[i].speed_mm_s, 4) << "," << Fixed(f.t_enter_s, 3) << ","
           << Fixed(f.t_leave_s, 3) << "\n";
      }
}

int RunPaths(const PathsOptions& opt) {
  if (opt.json && opt.csv) throw InputError("command line", {}, "--json/--csv", "give one of --json and --csv");
  std::vector<double> mus = ParseMuOption(opt.mu, opt.sweep_deg);
  robot::Robot robot = LoadRobotOption(opt.robot);
  std::vector<NetworkPaths> all;
  for (const auto& path : opt.networks) {
    network::Route route = LoadRoute(path);
    kinematics::Timeline tl = kinematics::MakeTimeline(route, robot);
    CheckLimit(static_cast<double>(mus.size()) * route.network().fittings.size(),
               limits::kMaxPathRecords, "--mu", "orientations x fittings of " + path,
               "fewer orientations");
    NetworkPaths np{std::move(route), tl, {}, 0};
    for (double mu : mus) {
      np.orientations.push_back(kinematics::ComputePaths(np.route, robot, np.timeline, mu));
      if (np.orientations.back().widest_spread > np.orientations[np.worst].widest_spread)
        np.worst = static_cast<int>(np.orientations.size()) - 1;
    }
    all.push_back(std::move(np));
  }
  if (opt.json) {
    if (all.size() == 1) {
      StreamJson(all.front(), robot, std::cout, 0);
    } else {
      std::cout << "[\n";
      for (size_t i = 0; i < all.size(); ++i) {
        StreamJson(all[i], robot, std::cout, 2);
        std::cout << (i + 1 < all.size() ? ",\n" : "\n");
      }
      std::cout << "]";
    }
    std::cout << "\n";
  } else if (opt.csv) {
    std::cout << "network,mu_deg,index,type,centerline_mm,track,path_mm,speed_ratio,speed_mm_s,t_enter_s,t_leave_s\n";
    for (const auto& np : all) PrintCsv(np, std::cout);
  } else {
    for (size_t i = 0; i < all.size(); ++i) {
      if (i) std::cout << "\n";
      PrintTable(all[i], std::cout);
    }
  }
  return kOk;
}

}  // namespace

void SetupPaths(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<PathsOptions>();
  CLI::App* sub = app.add_subcommand(
      "paths", "Per-track path lengths and ideal 3-OOD track speeds per fitting and in total, for "
               "each orientation mu; the timeline of the body centre");
  sub->add_option("networks", opt->networks, "Network files")->required();
  sub->add_option("--robot", opt->robot, "Robot file (default: the built-in MPC-III)");
  sub->add_option("--mu", opt->mu, "Orientations in degrees, comma-separated, or \"all\" (0..119 at 1°); default 0,30,60");
  sub->add_option("--sweep", opt->sweep_deg, "Sweep one 120° period at this step, degrees")
      ->check(Decimal(0.1, 120, End::kClosed, End::kClosed, "deg"));
  sub->add_flag("--json", opt->json, "JSON (pipeclimb-paths/1)");
  sub->add_flag("--csv", opt->csv, "CSV, one row per orientation, fitting and track");
  sub->callback([opt, run] { *run = [opt] { return RunPaths(*opt); }; });
}

}  // namespace pipeclimb::cli
