#include "report/report.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <kainjow/mustache.hpp>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "analysis/envelope.h"
#include "core/errors.h"
#include "core/files.h"
#include "core/json_dump.h"
#include "core/text.h"
#include "dynamics/simulate.h"
#include "geometry/bore.h"
#include "kinematics/paths.h"
#include "network/route.h"
#include "render/render.h"

namespace pipeclimb::report {
namespace embedded {
std::string_view index_mustache();
std::string_view network_mustache();
std::string_view style_css();
}  // namespace embedded

namespace {

namespace fs = std::filesystem;
using kainjow::mustache::data;
using kainjow::mustache::list;
using kainjow::mustache::mustache;
using nlohmann::json;

std::string F(double v, int d) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(d);
  os << (std::abs(v) < 0.5 * std::pow(10.0, -d) ? 0.0 : v);
  return os.str();
}

void WriteText(const fs::path& p, const std::string& text) { files::WriteFileAtomic(p.string(), text); }

std::mutex g_progress_mutex;

struct Row {
  std::string slug, name, file, pipe, fittings, length, traverse, verdict, verdict_class, worst;
  bool thumb = false;
  bool failed = false, invalid = false, internal = false;
};

std::string Render(std::string_view tmpl, const data& d) {
  mustache m{std::string(tmpl)};
  if (!m.is_valid()) throw std::logic_error("template: " + m.error_message());
  return m.render(d);
}

// Everything for one network into dir; returns its index row.
Row BuildNetwork(const std::string& path, const std::string& slug, const robot::Robot& robot,
                 const ReportOptions& opt, const fs::path& dir,
                 const std::function<void(const std::string&)>& say) {
  Row row;
  row.slug = slug;
  row.file = path;
  row.name = fs::path(path).stem().string();
  fs::create_directory(dir);
  data page;
  page.set("file", text::ValidUtf8(path));
  page.set("robot", robot.name);
  try {
    say("reading");
    network::Route route(network::LoadNetwork(path));
    const network::Network& net = route.network();
    row.name = net.name;
    row.pipe = net.pipe.Describe();
    row.fittings = std::to_string(net.fittings.size());
    row.length = F(route.length(), 1) + " mm";
    page.set("name", text::ValidUtf8(net.name));
    page.set("description", net.description);
    page.set("pipe", row.pipe);
    page.set("fittings", row.fittings);
    page.set("length", row.length);
    kinematics::Timeline tl = kinematics::MakeTimeline(route, robot);
    // Fittings.
    list fitting_rows;
    json info = {{"name", net.name}, {"file", path}, {"centerline_length_mm", route.length()}, {"fittings", json::array()}};
    for (const auto& g : route.fittings()) {
      const network::Fitting& f = net.fittings[g.index];
      std::string dims;
      for (const auto& d : f.dims)
        dims += (dims.empty() ? "" : "; ") + d.name + " " + F(d.mm, 1) + " (" + (d.status == "given" ? d.source : d.source + ", " + d.status) + ")";
      data r;
      r.set("index", std::to_string(g.index));
      r.set("what", f.Describe());
      r.set("dims", dims);
      r.set("length", F(g.s1 - g.s0, 2));
      r.set("span", F(g.s0, 1) + ".." + F(g.s1, 1));
      r.set("bore", F(route.joints()[g.index].bore_radius, 2) + "/" + F(route.joints()[g.index + 1].bore_radius, 2));
      fitting_rows.push_back(r);
      info["fittings"].push_back({{"index", g.index}, {"type", std::string(network::ToString(f.type))}, {"description", f.Describe()}, {"length_mm", g.s1 - g.s0}});
    }
    page.set("fitting_rows", fitting_rows);
    list warnings;
    for (const auto& w : net.warnings) warnings.push_back(w.ToString());
    page.set("warnings", warnings);
    WriteText(dir / "info.json", DumpJson(info, 2));
    // Paths: the orientations asked and the worst of a 1° sweep.
    say("paths");
    page.set("body_speed", F(tl.body_speed_mm_s, 2) + " mm/s");
    std::vector<kinematics::OrientationPaths> sweep;
    for (int mu = 0; mu < 120; ++mu) sweep.push_back(kinematics::ComputePaths(route, robot, tl, mu));
    int worst = 0;
    for (int mu = 0; mu < 120; ++mu)
      if (sweep[mu].widest_spread > sweep[worst].widest_spread) worst = mu;
    list orientations;
    json pj = {{"body_speed_mm_s", tl.body_speed_mm_s}, {"traverse_time_s", tl.traverse_time_s}, {"orientations", json::array()}};
    std::ostringstream csv;
    csv << "mu_deg,index,type,centerline_mm,track,path_mm,speed_ratio,speed_mm_s\n";
    std::vector<std::pair<std::string, kinematics::OrientationPaths>> shown;
    for (double mu : opt.mus) shown.push_back({"μ = " + F(mu, 0) + "°", kinematics::ComputePaths(route, robot, tl, mu)});
    shown.push_back({"worst of the sweep: μ = " + std::to_string(worst) + "° (largest track speed spread, in route[" + std::to_string(sweep[worst].widest_fitting) + "])", sweep[worst]});
    for (const auto& [title, op] : shown) {
      data o;
      o.set("title", title);
      list rows;
      json oj = {{"mu_deg", op.mu_deg}, {"segments", json::array()}};
      for (const auto& f : op.fittings) {
        const auto& t = f.tracks;
        data r;
        r.set("index", std::to_string(f.index));
        r.set("what", net.fittings[f.index].Describe());
        r.set("centreline", F(f.centerline_mm, 2));
        r.set("ratio", F(t[0].speed_ratio, 4) + " : " + F(t[1].speed_ratio, 4) + " : " + F(t[2].speed_ratio, 4));
        r.set("speed", F(t[0].speed_mm_s, 2) + " / " + F(t[1].speed_mm_s, 2) + " / " + F(t[2].speed_mm_s, 2));
        r.set("time", F(f.t_enter_s, 1) + ".." + F(f.t_leave_s, 1));
        rows.push_back(r);
        json tracks = json::array();
        for (int i = 0; i < 3; ++i) tracks.push_back({{"id", std::string(1, static_cast<char>('A' + i))}, {"path_mm", t[i].path_mm}, {"speed_ratio", t[i].speed_ratio}, {"speed_mm_s", t[i].speed_mm_s}});
        oj["segments"].push_back({{"index", f.index}, {"centerline_mm", f.centerline_mm}, {"tracks", tracks}});
      }
      o.set("rows", rows);
      orientations.push_back(o);
      pj["orientations"].push_back(oj);
    }
    for (const auto& op : sweep)
      for (const auto& f : op.fittings)
        for (int i = 0; i < 3; ++i)
          csv << op.mu_deg << "," << f.index << "," << network::ToString(net.fittings[f.index].type) << "," << F(f.centerline_mm, 4) << ","
              << static_cast<char>('A' + i) << "," << F(f.tracks[i].path_mm, 4) << "," << F(f.tracks[i].speed_ratio, 6) << "," << F(f.tracks[i].speed_mm_s, 4) << "\n";
    page.set("orientations", orientations);
    WriteText(dir / "paths.json", DumpJson(pj, 1));
    WriteText(dir / "paths.csv", csv.str());
    // Bore, wall model, verdicts.
    say("mesh");
    geometry::Bore bore(route);
    bore.Write((dir / "bore.ply").string());
    analysis::WallModel wall(route, &bore, analysis::WallMode::kAuto);
    say("check");
    std::vector<double> all;
    for (int mu = 0; mu < 120; ++mu) all.push_back(mu);
    analysis::CheckResult res = analysis::Check(route, robot, wall, all, opt.check_step_mm);
    const bool failed = res.Failed(false);
    int warns = 0;
    const analysis::Verdict* worst_v = nullptr;
    list checks;
    json cj = {{"verdict", failed ? "fail" : "pass"}, {"checks", json::array()}};
    for (const auto& v : res.worst) {
      warns += v.status == analysis::Status::kWarn;
      if (v.status != analysis::Status::kPass && (!worst_v || (v.status == analysis::Status::kFail && worst_v->status != analysis::Status::kFail)))
        worst_v = &v;
      data r;
      std::string unit = v.unit;
      r.set("name", v.name);
      r.set("status", std::string(analysis::ToString(v.status)));
      r.set("margin", F(v.margin, v.unit == "deg" ? 3 : 2) + " " + unit);
      r.set("mu", F(v.mu_deg, 0) + "°");
      r.set("module", v.module >= 0 ? std::string(1, static_cast<char>('A' + v.module)) : "-");
      r.set("where", v.index >= 0 ? "route[" + std::to_string(v.index) + "] " + v.type + ", s = " + F(v.s_mm, 0) + " mm" : "-");
      r.set("message", v.message);
      checks.push_back(r);
      cj["checks"].push_back({{"name", v.name}, {"status", std::string(analysis::ToString(v.status))}, {"margin", std::isfinite(v.margin) ? json(v.margin) : json(nullptr)},
                              {"unit", v.unit}, {"mu_deg", v.mu_deg}, {"where", {{"index", v.index}, {"type", v.type}, {"s_mm", v.s_mm}}}, {"message", v.message}});
    }
    page.set("checks", checks);
    WriteText(dir / "check.json", DumpJson(cj, 2));
    row.failed = failed;
    row.verdict = failed ? "FAIL" : (warns ? "PASS (warnings)" : "PASS");
    row.verdict_class = failed ? "fail" : (warns ? "warn" : "pass");
    if (worst_v)
      row.worst = worst_v->name + " " + std::string(analysis::ToString(worst_v->status)) + ", margin " + F(worst_v->margin, 2) + " " + worst_v->unit +
                  " at route[" + std::to_string(worst_v->index) + "] " + worst_v->type + ", s = " + F(worst_v->s_mm, 0) + " mm, μ = " + F(worst_v->mu_deg, 0) + "°";
    else
      row.worst = "every verdict passes";
    page.set("verdict", row.verdict);
    page.set("verdict_class", failed ? "fail" : "pass");
    page.set("verdict_text", failed ? "the robot does not get through: " + row.worst : (warns ? "the robot gets through, with warnings: " + row.worst : "the robot gets through in every orientation"));
    // Pictures (and the four simulations behind their drive charts).
    render::RenderOutputs pictures;
    say("render");
    {
      render::RenderOptions ro;
      ro.mu_deg = opt.render_mu_deg;
      ro.frames = opt.frames;
      ro.width = 960;
      ro.height = 540;
      ro.out_dir = dir.string();
      pictures = render::RenderNetwork(route, robot, wall, bore, ro);
    }
    // Drives under load: the render's simulations.
    list drives;
    json sj = json::array();
    std::string traverse3;
    const dynamics::Layout layouts[] = {dynamics::Layout::k3ood, dynamics::Layout::kCascade, dynamics::Layout::kLocked, dynamics::Layout::kScheduled};
    for (size_t k = 0; k < pictures.simulations.size() && k < 4; ++k) {
      const dynamics::Layout l = layouts[k];
      const dynamics::SimResult& sim = pictures.simulations[k];
      const auto& s = sim.summary;
      data r;
      r.set("drive", std::string(dynamics::ToString(l)) + (l == dynamics::Layout::kScheduled ? " (for μ 0)" : ""));
      r.set("time", s.completed ? F(s.traverse_time_s, 2) : "stalled after " + F(s.distance_mm, 0) + " mm");
      r.set("lost", F(s.lost_mm, 2));
      r.set("motor", F(s.energy.motor_j, 3));
      r.set("slip", F(s.energy.slip_j, 3));
      r.set("rolling", F(s.energy.rolling_j, 3));
      r.set("balance", F(100 * s.energy.BalanceError(), 3) + " %");
      r.set("margin", F(s.climb_margin, 3) + "×");
      drives.push_back(r);
      sj.push_back({{"drive", std::string(dynamics::ToString(l))}, {"traverse_time_s", s.traverse_time_s}, {"completed", s.completed},
                    {"energy", {{"motor_J", s.energy.motor_j}, {"potential_J", s.energy.potential_j}, {"kinetic_J", s.energy.kinetic_j},
                                {"slip_J", s.energy.slip_j}, {"rolling_J", s.energy.rolling_j}, {"balance_error", s.energy.BalanceError()}}}});
      if (l == dynamics::Layout::k3ood) {
        traverse3 = s.completed ? F(s.traverse_time_s, 1) + " s" : "stalled";
        std::ostringstream ts;
        ts << "t_s,s_mm,v_mm_s,u_A_mm_s,u_B_mm_s,u_C_mm_s,slip_A_mm_s,slip_B_mm_s,slip_C_mm_s\n";
        for (const auto& x : sim.series)
          ts << x.t_s << "," << x.s_mm << "," << x.v_mm_s << "," << x.u_mm_s[0] << "," << x.u_mm_s[1] << "," << x.u_mm_s[2] << ","
             << x.slip_mm_s[0] << "," << x.slip_mm_s[1] << "," << x.slip_mm_s[2] << "\n";
        WriteText(dir / "simulate_3ood.csv", ts.str());
      }
    }
    row.traverse = traverse3;
    page.set("drives", drives);
    page.set("render_mu", F(opt.render_mu_deg, 0));
    WriteText(dir / "simulate.json", DumpJson(sj, 2));
    list drive_charts;
    for (const char* d : {"3ood", "cascade", "locked", "scheduled"})
      for (const char* what : {"track_speeds_", "slip_"}) {
        data c;
        c.set("file", std::string(what) + d + ".png");
        c.set("alt", std::string(what[0] == 't' ? "track speeds" : "slip") + ", " + d);
        drive_charts.push_back(c);
      }
    page.set("drive_charts", drive_charts);
    // Envelope data.
    {
      analysis::PoseSolver solver(route, robot, wall);
      analysis::OrientationEnvelope env = analysis::ComputeEnvelope(solver, analysis::Stations(route, robot, 10), opt.render_mu_deg);
      std::ostringstream es;
      es << "s_mm,module,c_front_mm,c_rear_mm,tilt_deg,contacts,normal_n\n";
      for (const auto& p : env.poses)
        for (int i = 0; i < 3; ++i)
          es << F(p.s, 2) << "," << static_cast<char>('A' + i) << "," << F(p.modules[i].c_front, 4) << "," << F(p.modules[i].c_rear, 4) << ","
             << F(p.modules[i].tilt_deg, 4) << "," << p.modules[i].contacts << "," << F(p.modules[i].normal_n, 3) << "\n";
      WriteText(dir / "envelope.csv", es.str());
    }
    row.thumb = true;
    list frames;
    for (int k = 0; k < opt.frames; k += std::max(1, opt.frames / 6)) {
      char name[48];
      std::snprintf(name, sizeof name, "frames/frame_%03d.png", k);
      frames.push_back(std::string(name));
    }
    page.set("frames", frames);
    // Robot parameters with their sources.
    list robot_rows;
    json rj = robot::RobotToJson(robot);
    for (const auto& [key, src] : robot.sources) {
      data r;
      r.set("key", key);
      size_t dot = key.find('.');
      json v = dot == std::string::npos ? rj[key] : rj[key.substr(0, dot)][key.substr(dot + 1)];
      r.set("value", v.dump());
      r.set("source", src);
      robot_rows.push_back(r);
    }
    page.set("robot_rows", robot_rows);
    // The paper's network: its published numbers beside ours.
    if (fs::path(path).stem() == "mpc3-paper") {
      data paper;
      list rows;
      auto add = [&](const std::string& what, const std::string& p, const std::string& o, const std::string& d, const std::string& why) {
        data r;
        r.set("what", what);
        r.set("paper", p);
        r.set("ours", o);
        r.set("diff", d);
        r.set("why", why);
        rows.push_back(r);
      };
      add("centreline D_pipe", "3023.49 mm", F(route.length(), 2) + " mm", F(route.length() - 3023.49, 2) + " mm", "the paper took π = 3.14");
      add("body speed", "50.24 mm/s", F(tl.body_speed_mm_s, 2) + " mm/s", F(tl.body_speed_mm_s - 50.24, 2) + " mm/s", "π = 3.14 in (P 8)");
      add("traverse time", "60 s", F(tl.traverse_time_s, 2) + " s", F(tl.traverse_time_s - 60, 2) + " s",
          "the paper divides 3016.49 mm, neither D_pipe nor D_R, by 50.24 mm/s; our D_R = " + F(tl.end_s_mm - tl.start_s_mm, 2) +
              " mm at " + F(tl.body_speed_mm_s, 2) + " mm/s is " + F(tl.traverse_time_s, 2) + " s");
      const double paper_speed[3][3] = {{33.69, 58.51, 58.51}, {35.90, 64.57, 50.24}, {41.96, 66.78, 41.96}};
      const double mus[3] = {0, 30, 60};
      for (int k = 0; k < 3; ++k) {
        auto op = kinematics::ComputePaths(route, robot, tl, mus[k]);
        const auto& t = op.fittings[1].tracks;
        add("Table I speeds A / B / C, μ = " + F(mus[k], 0) + "°", F(paper_speed[k][0], 2) + " / " + F(paper_speed[k][1], 2) + " / " + F(paper_speed[k][2], 2),
            F(t[0].speed_mm_s, 2) + " / " + F(t[1].speed_mm_s, 2) + " / " + F(t[2].speed_mm_s, 2),
            F(100 * (t[0].speed_mm_s / paper_speed[k][0] - 1), 2) + " %", "the paper's speeds use π = 3.14 (× π/3.14 = +0.05 %)");
      }
      // Compressions from the suspension model: the middle of the first straight, and the
      // middles of the two bends at the paper's three orientations.
      analysis::PoseSolver solver(route, robot, wall);
      const auto& g0 = route.fittings()[0];
      analysis::PoseState straight = solver.Solve(0.5 * (g0.s0 + g0.s1), 0);
      const double preload = straight.modules[0].MaxCompression();
      double lo = 1e9, hi = -1e9;
      for (int fit : {1, 3})
        for (double mu : {0.0, 30.0, 60.0}) {
          const auto& g = route.fittings()[fit];
          analysis::PoseState p = solver.Solve(0.5 * (g.s0 + g.s1), mu);
          for (const auto& m : p.modules) {
            lo = std::min(lo, m.MaxCompression() - preload);
            hi = std::max(hi, m.MaxCompression() - preload);
          }
        }
      add("preload in the vertical straight", "1.25 mm", F(preload, 2) + " mm", F(preload - 1.25, 2) + " mm",
          "the free radius is chosen from it (138.0 + 1.25 mm)");
      add("compression increase in the bends", "+1.5 mm", "+" + F(lo, 2) + " to +" + F(hi, 2) + " mm",
          F(lo - 1.5, 2) + " to " + F(hi - 1.5, 2) + " mm",
          "rigid bars on a straight chord (ours) against the paper's independent roller wheels (MSC Adams); middles of both bends, μ 0, 30, 60");
      paper.set("rows", rows);
      page.set("paper", paper);
    }
  } catch (const InputError& e) {
    row.invalid = true;
    row.verdict = "INVALID";
    row.verdict_class = "error";
    row.worst = text::ValidUtf8(e.what());
    page.set("name", row.name);
    page.set("error", row.worst);
  } catch (const OutputError&) {
    throw;  // the report as a whole cannot be written
  } catch (const std::exception& e) {
    // A bug or an exhausted resource: this network's error row and page, never a crash.
    row.internal = true;
    row.verdict = "ERROR";
    row.verdict_class = "error";
    row.worst = "internal error: " + text::ValidUtf8(e.what());
    page.set("name", row.name);
    page.set("error", row.worst);
  }
  WriteText(dir / "index.html", Render(embedded::network_mustache(), page));
  return row;
}

}  // namespace

std::string Slug(const std::string& path) {
  std::string stem = fs::path(path).stem().string(), out;
  for (char c : stem) {
    char l = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    out += (std::isalnum(static_cast<unsigned char>(l)) || l == '-' || l == '_') ? l : '_';
  }
  if (out.empty() || out == "." || out == "..") out = "network";
  return out;
}

ReportResult WriteReport(const robot::Robot& robot, const ReportOptions& opt, void (*progress)(const std::string&)) {
  // The output folder's rule is checked before any work (InputError: nothing is touched).
  std::vector<std::string> inputs = opt.networks;
  inputs.push_back(robot.file);
  const files::OutputDir out(opt.out_dir, "--out", inputs);
  // Unique slugs.
  std::vector<std::string> slugs;
  for (const auto& p : opt.networks) {
    std::string s = Slug(p), u = s;
    for (int k = 2; std::find(slugs.begin(), slugs.end(), u) != slugs.end(); ++k) u = s + "-" + std::to_string(k);
    slugs.push_back(u);
  }
  ReportResult res;
  out.Build([&](const std::string& tmp_dir) {
    const fs::path tmp(tmp_dir);
    std::vector<Row> rows(opt.networks.size());
    std::atomic<size_t> next{0}, done{0};
    std::mutex failure_mutex;
    std::exception_ptr failure;  // an output that could not be written stops the whole report
    auto worker = [&] {
      for (size_t i; (i = next++) < opt.networks.size();) {
        {
          std::lock_guard<std::mutex> lock(failure_mutex);
          if (failure) return;
        }
        auto say = [&](const std::string& stage) {
          if (!progress) return;
          std::lock_guard<std::mutex> lock(g_progress_mutex);
          progress("[" + std::to_string(done.load()) + "/" + std::to_string(opt.networks.size()) + " done] " + opt.networks[i] + ": " + stage);
        };
        try {
          rows[i] = BuildNetwork(opt.networks[i], slugs[i], robot, opt, tmp / slugs[i], say);
        } catch (...) {
          std::lock_guard<std::mutex> lock(failure_mutex);
          if (!failure) failure = std::current_exception();
          return;
        }
        ++done;
        say(rows[i].invalid ? "invalid input" : rows[i].verdict);
      }
    };
    std::vector<std::thread> pool;
    for (int k = 0; k < std::max(1, std::min<int>(opt.jobs, static_cast<int>(opt.networks.size()))); ++k) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
    res.networks = static_cast<int>(rows.size());
    data index;
    list rl;
    for (const Row& r : rows) {
      res.failed_verdicts += r.failed;
      res.invalid += r.invalid;
      res.internal += r.internal;
      data d;
      d.set("slug", r.slug);
      d.set("name", text::ValidUtf8(r.name));
      d.set("file", text::ValidUtf8(r.file));
      d.set("pipe", r.pipe);
      d.set("fittings", r.fittings);
      d.set("length", r.length);
      d.set("traverse", r.traverse);
      d.set("verdict", r.verdict);
      d.set("verdict_class", r.verdict_class);
      d.set("worst", r.worst);
      d.set("thumb", r.thumb);
      rl.push_back(d);
    }
    index.set("rows", rl);
    index.set("count", std::to_string(rows.size()));
    index.set("robot", robot.name);
    std::string mus;
    for (double m : opt.mus) mus += (mus.empty() ? "" : ", ") + F(m, 0) + "°";
    index.set("mus", mus);
    index.set("version", opt.version);
    const int pass = res.networks - res.failed_verdicts - res.invalid - res.internal;
    index.set("overall_class", res.failed_verdicts || res.invalid || res.internal ? "fail" : "pass");
    index.set("overall_text", std::to_string(pass) + " of " + std::to_string(res.networks) + " networks pass; " +
                                  std::to_string(res.failed_verdicts) + " fail a verdict; " + std::to_string(res.invalid + res.internal) + " could not be analysed.");
    WriteText(tmp / "index.html", Render(embedded::index_mustache(), index));
    WriteText(tmp / "style.css", std::string(embedded::style_css()));
  });
  return res;
}

}  // namespace pipeclimb::report
