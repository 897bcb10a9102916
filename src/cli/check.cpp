// `pipeclimb check NET... [--mu all|LIST] [--step-mm X] [--strict] [--json]`: the passability and
// clearance verdicts of MODEL.md §7 with margins and locations. Exit 0 all pass, 1 a failure.
#include <cmath>
#include <iostream>

#include "analysis/envelope.h"
#include "cli/analysis_common.h"
#include "cli/commands.h"
#include "cli/options.h"

namespace pipeclimb::cli {
namespace {

struct CheckOptions {
  std::vector<std::string> networks;
  std::string robot;
  std::string mu = "all";
  double sweep_deg = 0;
  double step_mm = 5;
  int jobs = 0;
  bool strict = false;
  bool json = false;
  WallOptions wall;
};

nlohmann::json Num(double v, int d) {
  return std::isfinite(v) ? nlohmann::json(Round(v, d)) : nlohmann::json(nullptr);
}

nlohmann::json VerdictJson(const analysis::Verdict& v, bool detail) {
  nlohmann::json j = {{"name", v.name},
                      {"status", std::string(analysis::ToString(v.status))},
                      {"margin", Num(v.margin, 4)},
                      {"unit", v.unit}};
  if (!detail) return j;
  j["mu_deg"] = v.mu_deg;
  j["module"] = v.module >= 0 ? nlohmann::json(std::string(1, static_cast<char>('A' + v.module)))
                              : nlohmann::json(nullptr);
  j["where"] = {{"index", v.index}, {"type", v.type}, {"s_mm", Round(v.s_mm, 2)}};
  j["message"] = v.message;
  return j;
}

int RunCheck(const CheckOptions& opt) {
  std::vector<double> mus = ParseMuOption(opt.mu == "all" && opt.sweep_deg > 0 ? "" : opt.mu, opt.sweep_deg);
  robot::Robot robot = LoadRobotOption(opt.robot);
  std::vector<std::unique_ptr<AnalysedRoute>> routes;
  for (const auto& path : opt.networks) {
    routes.push_back(std::make_unique<AnalysedRoute>(path, opt.wall));
    CheckPoseWork(routes.back()->route, robot, mus.size(), opt.step_mm);
  }
  bool any_fail = false;
  nlohmann::json docs = nlohmann::json::array();
  for (size_t n = 0; n < routes.size(); ++n) {
    const AnalysedRoute& ar = *routes[n];
    analysis::CheckResult res = analysis::Check(ar.route, robot, *ar.wall, mus, opt.step_mm, opt.jobs);
    const bool failed = res.Failed(opt.strict);
    any_fail = any_fail || failed;
    if (opt.json) {
      nlohmann::json j;
      j["file"] = ar.route.network().file;
      j["name"] = ar.route.network().name;
      j["verdict"] = failed ? "fail" : "pass";
      j["strict"] = opt.strict;
      j["step_mm"] = opt.step_mm;
      j["wall"] = opt.wall.wall;
      j["checks"] = nlohmann::json::array();
      for (const auto& v : res.worst) j["checks"].push_back(VerdictJson(v, true));
      j["orientations"] = nlohmann::json::array();
      for (const auto& [mu, vs] : res.by_orientation) {
        nlohmann::json o = {{"mu_deg", mu}, {"checks", nlohmann::json::array()}};
        for (const auto& v : vs) o["checks"].push_back(VerdictJson(v, false));
        j["orientations"].push_back(o);
      }
      docs.push_back(j);
      continue;
    }
    const network::Network& net = ar.route.network();
    int warns = 0;
    for (const auto& v : res.worst) warns += v.status == analysis::Status::kWarn;
    if (n) std::cout << "\n";
    std::cout << net.name << "  (" << net.file << "): " << (failed ? "FAIL" : "PASS");
    if (warns) std::cout << " (" << warns << " warning" << (warns > 1 ? "s" : "") << ")";
    std::cout << "\n" << mus.size() << " orientations, body-centre stations every " << Fixed(opt.step_mm, 2)
              << " mm, robot " << robot.name << "\n\n";
    Table t({"check", "status", "margin", "worst mu", "module", "where", "detail"});
    for (const auto& v : res.worst) {
      t.Add({v.name, std::string(analysis::ToString(v.status)),
             std::isfinite(v.margin) ? Fixed(v.margin, v.unit == "deg" ? 3 : 2) + " " + v.unit : "-",
             Fixed(v.mu_deg, 0), v.module >= 0 ? std::string(1, static_cast<char>('A' + v.module)) : "-",
             v.index >= 0 ? "route[" + std::to_string(v.index) + "] " + v.type + " s=" + Fixed(v.s_mm, 0) : "-",
             v.message});
    }
    t.Print(std::cout);
  }
  if (opt.json) PrintJson(docs.size() == 1 ? docs[0] : docs);
  return any_fail ? kCheckFailed : kOk;
}

}  // namespace

void SetupCheck(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<CheckOptions>();
  CLI::App* sub = app.add_subcommand(
      "check", "Passability and clearance verdicts (fit, stroke, tilt, contact, chassis, traction, "
               "branch) with margins and where; exit 0 all pass, 1 a failure");
  sub->add_option("networks", opt->networks, "Network files")->required();
  sub->add_option("--robot", opt->robot, "Robot file (default: the built-in MPC-III)");
  sub->add_option("--mu", opt->mu, "Orientations: \"all\" (default, 0..119 at 1°) or degrees, comma-separated");
  sub->add_option("--sweep", opt->sweep_deg, "Sweep one 120° period at this step, degrees")
      ->check(Decimal(0.1, 120, End::kClosed, End::kClosed, "deg"));
  sub->add_option("--jobs", opt->jobs, "Threads for the orientations (default 0: every core; the result is the same)")
      ->check(Whole(0, 256));
  sub->add_option("--step-mm", opt->step_mm, "Body-centre station spacing along the route, mm (default 5)")
      ->check(Decimal(0.05, 1e5, End::kClosed, End::kClosed, "mm"));
  sub->add_flag("--strict", opt->strict, "Warnings fail too");
  sub->add_flag("--json", opt->json, "JSON: {\"verdict\", \"checks\": [...], \"orientations\": [...]}");
  AddWallOptions(sub, &opt->wall);
  sub->callback([opt, run] { *run = [opt] { return RunCheck(*opt); }; });
}

}  // namespace pipeclimb::cli
