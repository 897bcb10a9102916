// `pipeclimb info NET...`: the fittings with their standard dimensions, lengths, end points,
// bore radii, totals, bounding box and warnings.
#include <iostream>

#include "cli/commands.h"
#include "cli/common.h"

namespace pipeclimb::cli {
namespace {

struct InfoOptions {
  std::vector<std::string> networks;
  bool json = false;
};

std::string Dims(const network::Fitting& f) {
  std::string s;
  for (const auto& d : f.dims) {
    if (!s.empty()) s += "; ";
    s += d.name + " " + Fixed(d.mm, 1) + " (" + (d.status == "given" ? d.source : d.source + ", " + d.status) + ")";
  }
  return s;
}

nlohmann::json InfoJson(const network::Route& route) {
  const network::Network& net = route.network();
  nlohmann::json j;
  j["format"] = "pipeclimb-info/1";
  j["file"] = net.file;
  j["name"] = net.name;
  j["description"] = net.description;
  j["pipe"] = {{"description", net.pipe.Describe()},
               {"source", net.pipe.source},
               {"nps", net.pipe.nps},
               {"schedule", net.pipe.schedule},
               {"od_mm", Round(net.pipe.od_mm, 3)},
               {"wall_mm", Round(net.pipe.wall_mm, 3)},
               {"id_mm", Round(net.pipe.id_mm, 3)}};
  j["centerline_length_mm"] = Round(route.length(), 3);
  auto [lo, hi] = route.Bounds();
  j["bounds_mm"] = {{"min", VecJson(lo, 3)}, {"max", VecJson(hi, 3)}};
  j["mu_reference"] = route.mu_reference();
  j["fittings"] = nlohmann::json::array();
  for (const auto& g : route.fittings()) {
    const network::Fitting& f = net.fittings[g.index];
    const network::Joint& in = route.joints()[g.index];
    const network::Joint& out = route.joints()[g.index + 1];
    nlohmann::json fj = {{"index", f.index},
                         {"type", std::string(network::ToString(f.type))},
                         {"description", f.Describe()},
                         {"pipe", f.pipe.Describe()},
                         {"length_mm", Round(g.s1 - g.s0, 3)},
                         {"s_start_mm", Round(g.s0, 3)},
                         {"s_end_mm", Round(g.s1, 3)},
                         {"start_point_mm", VecJson(in.p, 3)},
                         {"start_direction", VecJson(in.f.t, 6)},
                         {"end_point_mm", VecJson(out.p, 3)},
                         {"end_direction", VecJson(out.f.t, 6)},
                         {"bore_radius_in_mm", Round(in.bore_radius, 3)},
                         {"bore_radius_out_mm", Round(out.bore_radius, 3)}};
    if (f.type == network::FittingType::kElbow || f.type == network::FittingType::kBend) {
      fj["angle_deg"] = f.angle_deg;
      fj["radius_mm"] = Round(f.radius_mm, 3);
    }
    if (f.type == network::FittingType::kTee) {
      fj["follow"] = f.follow_branch ? "branch" : "run";
      fj["branch_direction"] = VecJson(g.branch_dir, 6);
      fj["branch_bore_radius_mm"] = Round(f.branch.bore_radius_mm(), 3);
    }
    fj["dimensions"] = nlohmann::json::array();
    for (const auto& d : f.dims)
      fj["dimensions"].push_back({{"name", d.name},
                                  {"mm", Round(d.mm, 3)},
                                  {"source", d.source},
                                  {"status", d.status},
                                  {"note", d.note}});
    j["fittings"].push_back(fj);
  }
  j["warnings"] = nlohmann::json::array();
  for (const auto& w : net.warnings) j["warnings"].push_back(w.ToString());
  return j;
}

void PrintInfo(const network::Route& route, std::ostream& os) {
  const network::Network& net = route.network();
  os << net.name << "  (" << net.file << ")\n";
  if (!net.description.empty()) os << net.description << "\n";
  os << "pipe: " << net.pipe.Describe() << "  [" << net.pipe.source << "]  ID "
     << Fixed(net.pipe.id_mm, 2) << " mm";
  if (net.pipe.od_mm > 0) os << ", OD " << Fixed(net.pipe.od_mm, 2) << " mm, wall " << Fixed(net.pipe.wall_mm, 2) << " mm";
  os << "\n\n";
  Table t({"#", "fitting", "dimensions used (source, status)", "length mm", "s in..out mm",
           "start point mm", "end point mm", "end dir", "bore r in/out mm"});
  for (const auto& g : route.fittings()) {
    const network::Fitting& f = net.fittings[g.index];
    const network::Joint& in = route.joints()[g.index];
    const network::Joint& out = route.joints()[g.index + 1];
    t.Add({std::to_string(f.index), f.Describe(), Dims(f), Fixed(g.s1 - g.s0, 2),
           Fixed(g.s0, 1) + ".." + Fixed(g.s1, 1), VecStr(in.p, 1), VecStr(out.p, 1),
           VecStr(out.f.t, 3), Fixed(in.bore_radius, 2) + "/" + Fixed(out.bore_radius, 2)});
  }
  t.Print(os);
  auto [lo, hi] = route.Bounds();
  os << "\ncentreline length: " << Fixed(route.length(), 2) << " mm over "
     << net.fittings.size() << " fittings\n";
  os << "bounding box of the bore: " << VecStr(lo, 1) << " .. " << VecStr(hi, 1) << " mm\n";
  os << "roll reference (mu = 0): " << route.mu_reference() << "\n";
  if (net.warnings.empty()) {
    os << "warnings: none\n";
  } else {
    os << "warnings:\n";
    for (const auto& w : net.warnings) os << "  " << w.ToString() << "\n";
  }
}

int RunInfo(const InfoOptions& opt) {
  // Validate every file before printing anything.
  std::vector<network::Route> routes;
  for (const auto& path : opt.networks) routes.push_back(LoadRoute(path));
  if (opt.json) {
    nlohmann::json out;
    if (routes.size() == 1) {
      out = InfoJson(routes.front());
    } else {
      out = nlohmann::json::array();
      for (const auto& r : routes) out.push_back(InfoJson(r));
    }
    PrintJson(out);
  } else {
    for (size_t i = 0; i < routes.size(); ++i) {
      if (i) std::cout << "\n";
      PrintInfo(routes[i], std::cout);
    }
  }
  for (const auto& r : routes)
    for (const auto& w : r.network().warnings) std::cerr << "pipeclimb: warning: " << w.ToString() << "\n";
  return kOk;
}

}  // namespace

void SetupInfo(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<InfoOptions>();
  CLI::App* sub = app.add_subcommand(
      "info", "Fittings with their ASME dimensions, lengths, end points, bore radii, totals, "
              "bounding box and warnings");
  sub->add_option("networks", opt->networks, "Network files (pipeclimb-network/1 JSON)")
      ->required();
  sub->add_flag("--json", opt->json, "Print one JSON document (an array for several files)");
  sub->callback([opt, run] { *run = [opt] { return RunInfo(*opt); }; });
}

}  // namespace pipeclimb::cli
