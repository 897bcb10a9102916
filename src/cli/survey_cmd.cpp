// `pipeclimb survey PCF... [--robot R] [--mu all|LIST] [--json|--csv] [--out DIR]`: every route of
// a plant line from each open end, in and back out, and the line's coverage
// (pipeclimb-survey/1, docs/formats.md "survey"). Exit 0 when every component is covered, 1 when
// some are not.
#include <array>
#include <iostream>
#include <sstream>
#include <string_view>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/options.h"
#include "core/limits.h"
#include "core/text.h"
#include "survey/survey.h"

namespace pipeclimb::cli {
namespace {

struct SurveyOptions {
  std::vector<std::string> files;
  std::string robot;
  SweepOptions sweep{"all"};
  std::string out;
  std::string pipeline = "all";
  std::string schedule = "40";
  double pcf_tolerance_mm = 1.0;
  std::vector<std::string> open;
  WallOptions wall;
};

// --open FILE:LINE or LINE (in the first file).
pcf::Opening ParseOpening(const std::string& v) {
  const size_t colon = v.rfind(':');
  const std::string line = colon == std::string::npos ? v : v.substr(colon + 1);
  const auto n = text::ParseWhole(line);
  if (line.empty() || line.find_first_not_of("0123456789") != std::string::npos || !n || *n < 1 ||
      *n > 100000000 || (colon != std::string::npos && colon == 0))
    throw InputError("command line", {}, "--open",
                     "\"" + text::Shown(v) +
                         "\" is not a component's line (allowed: LINE, or FILE:LINE for another "
                         "file than the first, e.g. 42 or plant-b.pcf:42)");
  return {colon == std::string::npos ? "" : v.substr(0, colon), static_cast<int>(*n)};
}

int RunSurvey(const SurveyOptions& opt, const SurveyPictures& pictures) {
  const SweepOptions& sw = opt.sweep;
  if (sw.json && sw.csv)
    throw InputError("command line", {}, "--json", "--json and --csv cannot both be given");
  const std::vector<double> mus =
      ParseMuOption(sw.mu == "all" && sw.sweep_deg > 0 ? "" : sw.mu, sw.sweep_deg);
  const robot::Robot robot = LoadRobotOption(opt.robot);
  std::vector<std::string> inputs = opt.files;
  if (!opt.robot.empty()) inputs.push_back(opt.robot);
  std::optional<files::OutputDir> out;
  if (!opt.out.empty()) out.emplace(opt.out, "--out", inputs);
  survey::Options so;
  so.mus = mus;
  so.step_mm = sw.step_mm;
  so.threads = sw.jobs;
  so.study = opt.wall.ToStudy();
  so.study.pcf.pipeline = opt.pipeline;
  so.study.pcf.schedule = opt.schedule;
  so.study.pcf.tolerance_mm = opt.pcf_tolerance_mm;
  for (const auto& v : opt.open) so.study.pcf.opened.push_back(ParseOpening(v));
  const survey::Result r = survey::Survey(opt.files, robot, so);
  // The import's warnings: the first ones, and how many more (--json lists every one).
  constexpr size_t kShown = 20;
  for (size_t i = 0; i < r.warnings.size() && i < kShown; ++i)
    std::cerr << "pipeclimb: warning: " << r.warnings[i].ToString() << "\n";
  if (r.warnings.size() > kShown)
    std::cerr << "pipeclimb: ... and " << r.warnings.size() - kShown
              << " more warnings about the plant's routes (survey --json lists every one)\n";
  // Each encoding once: the folder's files are the bytes the command prints.
  auto encode = [&](int which) {
    std::ostringstream os;
    if (which == 0) {
      JsonWriter w(os);
      survey::WriteSurveyJson(w, r);
      w.Flush();
      os << "\n";
    } else if (which == 1) {
      survey::WriteSurveyCsv(os, r);
    } else {
      survey::WriteSurveyText(os, r);
    }
    return os.str();
  };
  PrintRecord(sw, encode, out ? &*out : nullptr, "survey",
              [&](const std::string& dir) { pictures(r, dir); });
  return r.components_covered == static_cast<int>(r.components.size()) ? kOk : kCheckFailed;
}

}  // namespace

bool OutGiven(int argc, char** argv) {
  for (int i = 2; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--") return false;  // positionals only from here
    if (a == "--out" || a.substr(0, 6) == "--out=") return true;
  }
  return false;
}

void SetupSurvey(CLI::App& app, Runner* run, SurveyPictures pictures) {
  auto opt = std::make_shared<SurveyOptions>();
  CLI::App* sub = app.add_subcommand(
      "survey",
      "A whole plant line (PCF files joined at shared end points): every open end as a launch "
      "point, each route in and back out at every roll, coverage and the launch points that "
      "cover the most; exit 0 all covered, 1 not");
  sub->add_option("pcf", opt->files, "PCF files of the plant")->required();
  sub->add_option("--robot", opt->robot, "Robot file (default: the built-in MPC-III)");
  AddSweepOptions(sub, &opt->sweep,
                  "Orientations: \"all\" (default, 0..119 at 1°) or degrees, comma-separated",
                  "JSON (pipeclimb-survey/1)", "CSV, one row per component");
  sub->add_option("--out", opt->out,
                  "Also write survey.json, survey.csv, survey.txt and overview.png (the line in "
                  "3-D coloured by coverage, launch points and where each route stops) into "
                  "this folder");
  sub->add_option("--open", opt->open,
                  "Take the component whose record is on LINE (or FILE:LINE) out of the line to "
                  "insert the robot there (a spool, valve or flange pair): the ends it joined "
                  "become launch points (repeatable)");
  sub->add_option("--pipeline", opt->pipeline,
                  "PIPELINE-REFERENCE to survey (default \"all\": every pipeline of every file)");
  sub->add_option("--schedule", opt->schedule,
                  "ASME B36.10M schedule for bores the files give no wall for")
      ->capture_default_str();
  sub->add_option("--pcf-tolerance-mm", opt->pcf_tolerance_mm,
                  "End points closer than this are one joint (also across files), mm")
      ->capture_default_str()
      ->check(Decimal(0.001, 100, End::kClosed, End::kClosed, "mm"));
  AddWallOptions(sub, &opt->wall);
  sub->callback(
      [opt, run, pictures] { *run = [opt, pictures] { return RunSurvey(*opt, pictures); }; });
}

}  // namespace pipeclimb::cli
