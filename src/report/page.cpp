// The page of one network: verdicts, the paper's comparison (for its network), the network and
// its fittings, track speeds, the drives under load, envelopes, the traverse, the robot. Its data
// files are the records the CLI writes for the same network and options.
#include <cmath>
#include <ostream>
#include <sstream>

#include "core/errors.h"
#include "core/files.h"
#include "core/format.h"
#include "core/ids.h"
#include "core/text.h"
#include "render/render.h"
#include "report/internal.h"
#include "scene3d/scene3d.h"
#include "survey/survey.h"
#include "verdicts/verdicts.h"

namespace pipeclimb::report::detail {
namespace {

namespace fs = std::filesystem;
using kainjow::mustache::data;
using kainjow::mustache::list;

std::string Utf8(const std::string& s) { return text::ValidUtf8(s); }

// Writes a record as the CLI prints it: the JSON document and a newline.
void WriteJsonFile(const fs::path& p, const std::function<void(JsonWriter&)>& write) {
  files::AtomicFile f(p.string());
  {
    JsonWriter w(f.out());
    write(w);
  }
  f.out() << "\n";
  f.Commit();
}

void WriteTextFile(const fs::path& p, const std::function<void(std::ostream&)>& write) {
  files::AtomicFile f(p.string());
  write(f.out());
  f.Commit();
}

std::string Dims(const network::Fitting& f) {
  std::string dims;
  for (const auto& d : f.dims)
    dims += (dims.empty() ? "" : "; ") + d.name + " " + F(d.mm, 1) + " (" +
            (d.status == "given" ? d.source : d.source + ", " + d.status) + ")";
  return dims;
}

list SpeedRows(const network::Network& net, const kinematics::OrientationPaths& op) {
  list rows;
  for (const auto& f : op.fittings) {
    const auto& t = f.tracks;
    data r;
    r.set("index", std::to_string(f.index));
    r.set("what", net.fittings[f.index].Describe());
    r.set("centreline", F(f.centerline_mm, 2));
    r.set("ratio",
          F(t[0].speed_ratio, 4) + " : " + F(t[1].speed_ratio, 4) + " : " + F(t[2].speed_ratio, 4));
    r.set("speed",
          F(t[0].speed_mm_s, 2) + " / " + F(t[1].speed_mm_s, 2) + " / " + F(t[2].speed_mm_s, 2));
    r.set("time", F(f.t_enter_s, 1) + ".." + F(f.t_leave_s, 1));
    rows.push_back(r);
  }
  return rows;
}

// The page's 3-D view data (scene3d::WriteViewJson) for the drawn roll, the recommended one and
// the one that stops soonest (else the one with the smallest margin), made safe inside a
// <script> element: every '<' is written as \u003c, which JSON reads back as '<'.
std::string View3dJson(study::Study& study, const verdicts::CheckResult& res, double drawn_mu,
                       const std::string& glb) {
  std::vector<double> mus = {drawn_mu};
  std::vector<std::string> labels = {"μ " + F(drawn_mu, 0) + "° (the pictures' roll)"};
  auto add = [&](double mu, const std::string& why) {
    for (double m : mus)
      if (std::abs(m - mu) < 1e-9) return;
    mus.push_back(mu);
    labels.push_back("μ " + F(mu, 1) + "° (" + why + ")");
  };
  if (res.recommended_mu_deg) add(*res.recommended_mu_deg, "recommended");
  if (const verdicts::Orientation* worst = res.Soonest())
    add(worst->mu_deg, worst->complete ? "smallest margin" : "stops soonest");
  // Poses about every (traverse / 400), at least every 10 mm: a picture, not a record.
  const kinematics::Timeline& tl = study.timeline();
  const double step = std::max(10.0, (tl.end_s_mm - tl.start_s_mm) / 400);
  std::vector<scene3d::View> views;
  for (double mu : mus) views.push_back(scene3d::GatherView(study, mu, step));
  std::ostringstream os;
  scene3d::WriteViewJson(os, study.route(), study.robot(), study.bore(), views, labels, glb);
  std::string json = os.str(), out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

}  // namespace

Row BuildNetwork(const std::string& path, const std::string& slug, const robot::Robot& robot,
                 const ReportOptions& opt, const fs::path& dir,
                 const std::function<void(const std::string&)>& say) {
  Row row;
  row.slug = slug;
  row.file = path;
  row.name = fs::path(path).stem().string();
  fs::create_directory(dir);
  data page;
  page.set("file", Utf8(path));
  page.set("robot", robot.name);
  try {
    say("reading");
    study::Study study(path, robot);
    const network::Route& route = study.route();
    const network::Network& net = route.network();
    row.name = net.name;
    row.pipe = net.pipe.Describe();
    row.fittings = std::to_string(net.fittings.size());
    row.length = F(route.length(), 1) + " mm";
    page.set("name", Utf8(net.name));
    page.set("description", net.description);
    page.set("pipe", row.pipe);
    page.set("fittings", row.fittings);
    page.set("length", row.length);
    const kinematics::Timeline& tl = study.timeline();
    // The network: info.json = `info NET --json`.
    list fitting_rows;
    for (const auto& g : route.fittings()) {
      const network::Fitting& f = net.fittings[g.index];
      data r;
      r.set("index", std::to_string(g.index));
      r.set("what", f.Describe());
      r.set("dims", Dims(f));
      r.set("length", F(g.s1 - g.s0, 2));
      r.set("span", F(g.s0, 1) + ".." + F(g.s1, 1));
      r.set("bore", F(route.joints()[g.index].bore_radius, 2) + "/" +
                        F(route.joints()[g.index + 1].bore_radius, 2));
      fitting_rows.push_back(r);
    }
    page.set("fitting_rows", fitting_rows);
    list warnings;
    for (const auto& w : net.warnings) warnings.push_back(w.ToString());
    page.set("warnings", warnings);
    WriteJsonFile(dir / "info.json", [&](JsonWriter& w) { records::WriteInfoJson(w, route); });
    // Paths: the tables for the orientations asked and the worst of a 1° sweep; paths.json and
    // paths.csv = `paths NET --mu all --json` / `--csv`.
    say("paths");
    page.set("body_speed", F(tl.body_speed_mm_s, 2) + " mm/s");
    const records::Paths& sweep = study.Paths(kinematics::SweepAngles(1.0));
    const records::Paths& asked = study.Paths(opt.mus);
    list orientations;
    for (const auto& op : asked.orientations) {
      data o;
      o.set("title", "μ = " + F(op.mu_deg, 0) + "°");
      o.set("rows", SpeedRows(net, op));
      orientations.push_back(o);
    }
    {
      const auto& worst = sweep.orientations[sweep.worst];
      data o;
      o.set("title", "worst of the sweep: μ = " + F(worst.mu_deg, 0) +
                         "° (largest track speed spread, in route[" +
                         std::to_string(worst.widest_fitting) + "])");
      o.set("rows", SpeedRows(net, worst));
      orientations.push_back(o);
    }
    page.set("orientations", orientations);
    WriteJsonFile(dir / "paths.json", [&](JsonWriter& w) { records::WritePathsJson(w, sweep); });
    WriteTextFile(dir / "paths.csv", [&](std::ostream& os) {
      records::WritePathsCsvHeader(os);
      records::WritePathsCsv(os, sweep);
    });
    // The bore: bore.ply = `export NET --mesh bore.ply`.
    say("mesh");
    study.bore().Write((dir / "bore.ply").string());
    // Verdicts: check.json = `check NET --json`.
    say("check");
    const std::vector<double> all = kinematics::SweepAngles(1.0);
    const verdicts::CheckResult& res = study.Check(all, verdicts::kDefaultStepMm);
    const records::CheckRun run{&route, &res,  robot.name, all.size(), verdicts::kDefaultStepMm,
                                false,  "auto"};
    WriteJsonFile(dir / "check.json", [&](JsonWriter& w) { records::WriteCheckJson(w, run); });
    const bool failed = res.Failed(false);
    list checks;
    for (const auto& v : res.worst) {
      data r;
      r.set("name", std::string(v.name()));
      r.set("status", std::string(verdicts::ToString(v.status)));
      r.set("margin",
            std::isfinite(v.margin) ? F(v.margin, v.unit == "deg" ? 3 : 2) + " " + v.unit : "-");
      r.set("mu", v.status == verdicts::Status::kUnreached ? "-" : F(v.mu_deg, 0) + "°");
      r.set("module", v.module >= 0 ? TrackName(v.module) : "-");
      r.set("where", v.index >= 0 ? "route[" + std::to_string(v.index) + "] " + v.type +
                                        ", s = " + F(v.s_mm, 2) + " mm"
                                  : "-");
      r.set("message", v.message);
      checks.push_back(r);
    }
    page.set("checks", checks);
    // The same answer as `check`'s text, from the same writer.
    const std::vector<std::string> summary = records::CheckSummary(run);
    const std::string overall(res.Overall());
    row.failed = failed;
    row.verdict = records::CheckHeadline(run);
    row.verdict_class = overall == "pass" ? (res.Warnings() ? "warn" : "pass")
                                          : (overall == "partial" ? "warn" : "fail");
    row.worst = summary.size() > 1 ? summary[0] + "; " + summary[1] : summary[0];
    row.overall = overall;
    row.pass_band_deg = res.pass_band_deg;
    row.recommended_mu_deg = res.recommended_mu_deg;
    row.end_mm = res.end_s_mm;
    if (const verdicts::Orientation* soonest = res.Soonest()) {
      row.reach_mm = soonest->reach_mm;
      row.reach_mu_deg = soonest->mu_deg;
    }
    for (const auto& v : res.worst) {
      const double scale = verdicts::MarginScale(robot, v.check);
      if (scale <= 0 || !std::isfinite(v.margin) || v.margin / scale >= row.worst_normalised)
        continue;
      row.worst_normalised = v.margin / scale;
      row.worst_check = std::string(v.name());
      row.worst_margin = v.margin;
      row.worst_unit = v.unit;
      row.worst_mu_deg = v.mu_deg;
      row.worst_index = v.index;
      row.worst_type = v.type;
      row.worst_s_mm = v.s_mm;
    }
    page.set("verdict", row.verdict);
    page.set("verdict_class", row.verdict_class);
    std::string text;
    for (const auto& l : summary) text += (text.empty() ? "" : "\n") + l;
    page.set("verdict_text", text);
    // The scene in 3-D: bore.glb = `export NET --mesh bore.glb --mu R`.
    say("glb");
    const std::string glb =
        scene3d::GlbBytes(route, study.bore(), scene3d::GatherView(study, opt.render_mu_deg));
    files::WriteFileAtomic((dir / "bore.glb").string(), glb);
    page.set("view3d", View3dJson(study, res, opt.render_mu_deg, glb));
    // Pictures, from the study's results.
    say("render");
    render::RenderOptions ro;
    ro.mu_deg = opt.render_mu_deg;
    ro.frames = opt.frames;
    ro.width = 960;
    ro.height = 540;
    ro.out_dir = dir.string();
    ro.video_seconds = opt.video_seconds;
    // The envelope charts also at the recommended roll and at the worst (the one that stops
    // soonest, else the one with the smallest margin), where they differ from the pictures'.
    auto add_roll = [&](double mu, const std::string& why) {
      if (std::abs(mu - ro.mu_deg) < 1e-9) return;
      for (const auto& r : ro.chart_rolls)
        if (std::abs(r.first - mu) < 1e-9) return;
      ro.chart_rolls.push_back({mu, why});
    };
    if (res.recommended_mu_deg) add_roll(*res.recommended_mu_deg, "recommended");
    if (const verdicts::Orientation* worst = res.Soonest())
      add_roll(worst->mu_deg, worst->complete ? "worst: smallest margin" : "worst: stops soonest");
    const render::Scene scene = render::GatherScene(study, ro);
    render::RenderNetwork(scene, ro);
    // Drives under load: simulate.json = `simulate NET --mu R --compare --json`, and
    // simulate_3ood.csv = `simulate NET --mu R --csv F`.
    records::SimulateRun sims;
    sims.route = &route, sims.mu_deg = opt.render_mu_deg, sims.dt_ms = 10, sims.compare = true;
    list drives;
    for (const auto& [layout, sim] : scene.drives) {
      sims.runs.push_back({layout, sim});
      const auto& s = sim->summary;
      data r;
      r.set("drive", std::string(dynamics::ToString(layout)) +
                         (layout == dynamics::Layout::kScheduled ? " (for μ 0)" : ""));
      r.set("time",
            s.completed ? F(s.traverse_time_s, 2) : "stalled after " + F(s.distance_mm, 0) + " mm");
      r.set("lost", F(s.lost_mm, 2));
      r.set("motor", F(s.energy.motor_j, 3));
      r.set("slip", F(s.energy.slip_j, 3));
      r.set("rolling", F(s.energy.rolling_j, 3));
      r.set("balance", F(100 * s.energy.BalanceError(), 3) + " %");
      r.set("margin", F(s.climb_margin, 3) + "×");
      drives.push_back(r);
      if (layout == dynamics::Layout::k3ood) {
        row.traverse = s.completed ? F(s.traverse_time_s, 1) + " s" : "stalled";
        WriteTextFile(dir / "simulate_3ood.csv",
                      [&](std::ostream& os) { records::WriteSeriesCsv(os, *sim); });
      }
    }
    WriteJsonFile(dir / "simulate.json",
                  [&](JsonWriter& w) { records::WriteSimulateJson(w, sims); });
    page.set("drives", drives);
    page.set("render_mu", F(opt.render_mu_deg, 0));
    list drive_charts;
    for (const char* d : {"3ood", "cascade", "locked", "scheduled"})
      for (const char* what : {"track_speeds_", "slip_"}) {
        data c;
        c.set("file", std::string(what) + d + ".png");
        c.set("alt", std::string(what[0] == 't' ? "track speeds" : "slip") + ", " + d);
        drive_charts.push_back(c);
      }
    page.set("drive_charts", drive_charts);
    // Envelopes: envelope.csv = `envelope NET --mu R --csv`, and envelope_recommended.csv,
    // envelope_worst.csv the same at those rolls.
    list rolls;
    auto roll = [&](const mechanics::OrientationEnvelope& env, double mu, const std::string& why,
                    const std::string& suffix) {
      const std::string csv = "envelope" + suffix + ".csv";
      WriteTextFile(dir / csv, [&](std::ostream& os) {
        records::WriteEnvelopeCsvHeader(os);
        for (const auto& p : env.poses) records::WriteEnvelopeCsvRow(os, route, mu, p);
      });
      data r;
      r.set("title", "μ = " + F(mu, std::abs(mu - std::round(mu)) < 1e-9 ? 0 : 1) + "°" +
                         (why.empty() ? " (the pictures' roll)" : " (" + why + ")"));
      r.set("suffix", suffix);
      r.set("csv", csv);
      rolls.push_back(r);
    };
    roll(scene.envelope, opt.render_mu_deg, "", "");
    for (const auto& r : scene.rolls) roll(r.envelope, r.mu_deg, r.why, r.suffix);
    page.set("rolls", rolls);
    {
      const render::VideoPlan& v = scene.video;
      page.set("video_caption", "The traverse at μ " + F(opt.render_mu_deg, 0) + "°, " +
                                    F(v.speedup, 0) + "× real time: " + F(v.seconds, 1) +
                                    " s of video for " + F(v.covered_s, 1) + " s of traverse" +
                                    (scene.stop ? " to where it " + scene.stop_label : "") +
                                    ", then the last pose held 1 s (at most " +
                                    F(opt.video_seconds, 0) + " s: --video-seconds).");
    }
    row.thumb = true;
    list frames;
    for (int k = 0; k < opt.frames; k += std::max(1, opt.frames / 6)) {
      char name[48];
      std::snprintf(name, sizeof name, "frames/frame_%03d.png", k);
      frames.push_back(std::string(name));
    }
    page.set("frames", frames);
    // The robot: robot.json = `robot show [--robot F]`.
    WriteJsonFile(dir / "robot.json", [&](JsonWriter& w) { records::WriteRobotJson(w, robot); });
    list robot_rows;
    for (const auto& [key, src] : robot.sources) {
      data r;
      r.set("key", key);
      r.set("value", records::RobotValueText(robot, key));
      r.set("source", src);
      robot_rows.push_back(r);
    }
    page.set("robot_rows", robot_rows);
    // The paper's network, recognised by its route: its published numbers beside ours.
    if (study.IsPaperNetwork()) page.set("paper", PaperComparison(study));
    // A PCF file is a plant: its whole line surveyed (survey.json, survey.csv, survey.txt and
    // survey_overview.png = `survey FILE --out DIR` with its defaults: every roll, every open end).
    if (study.pcf_import()) {
      say("survey");
      survey::Options so;
      so.mus = kinematics::SweepAngles(1.0);
      const survey::Result sv = survey::Survey({path}, robot, so);
      WriteJsonFile(dir / "survey.json", [&](JsonWriter& w) { survey::WriteSurveyJson(w, sv); });
      WriteTextFile(dir / "survey.csv", [&](std::ostream& os) { survey::WriteSurveyCsv(os, sv); });
      std::ostringstream text;
      survey::WriteSurveyText(text, sv);
      files::WriteFileAtomic((dir / "survey.txt").string(), text.str());
      render::WriteSurveyOverview(sv, (dir / "survey_overview.png").string(), 960, 540);
      data s;
      s.set("coverage",
            F(sv.total_length_mm > 0 ? 100 * sv.covered_length_mm / sv.total_length_mm : 0.0, 1) +
                " % of " + F(sv.total_length_mm / 1000, 1) + " m (" +
                std::to_string(sv.components_covered) + " of " +
                std::to_string(sv.components.size()) + " components)");
      s.set("text", Utf8(text.str()));
      page.set("survey", s);
    }
  } catch (const InputError& e) {
    row.invalid = true;
    row.overall = "invalid";
    row.verdict = "INVALID";
    row.verdict_class = "error";
    row.worst = Utf8(e.what());
    page.set("name", row.name);
    page.set("error", row.worst);
  } catch (const OutputError&) {
    throw;  // the report as a whole cannot be written
  } catch (const std::exception& e) {
    // A bug or an exhausted resource: this network's error row and page, never a crash.
    row.internal = true;
    row.overall = "error";
    row.verdict = "ERROR";
    row.verdict_class = "error";
    row.worst = "internal error: " + Utf8(e.what());
    page.set("name", row.name);
    page.set("error", row.worst);
  }
  files::WriteFileAtomic((dir / "index.html").string(), Render(embedded::network_mustache(), page));
  return row;
}

}  // namespace pipeclimb::report::detail
