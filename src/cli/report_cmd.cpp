// `pipeclimb report NET... --out DIR [--jobs N] [--mu LIST]`: the batch HTML report.
#include <iostream>
#include <thread>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/options.h"
#include "report/report.h"

#ifndef PIPECLIMB_VERSION
#define PIPECLIMB_VERSION "unknown"
#endif

namespace pipeclimb::cli {
namespace {

struct ReportCmdOptions {
  std::vector<std::string> networks;
  std::string out = "out/report";
  std::string robot;
  std::string mu;
  int jobs = 0;
  double render_mu = 30;
  int frames = 12;
  double video_seconds = 10;
  bool pdf = false;
};

void Progress(const std::string& line) { std::cerr << "pipeclimb: " << line << "\n"; }

int RunReport(const ReportCmdOptions& opt) {
  report::ReportOptions ro;
  ro.networks = opt.networks;
  ro.out_dir = opt.out;
  ro.jobs = opt.jobs > 0 ? opt.jobs : std::max(1u, std::thread::hardware_concurrency());
  ro.mus = ParseMuOption(opt.mu, 0);
  ro.render_mu_deg = opt.render_mu;
  ro.frames = opt.frames;
  ro.video_seconds = opt.video_seconds;
  ro.version = PIPECLIMB_VERSION;
  ro.pdf = opt.pdf;
  robot::Robot robot = LoadRobotOption(opt.robot);
  report::ReportResult res;
  try {
    res = report::WriteReport(robot, ro, &Progress);
  } catch (const std::filesystem::filesystem_error& e) {
    throw OutputError(std::string("cannot write the report: ") + e.code().message() + " (" +
                      e.path1().string() + ")");
  }
  std::cout << opt.out << "/index.html: " << res.networks << " networks, " << res.failed_verdicts
            << " failing a verdict, " << res.invalid << " invalid, " << res.internal
            << " failed inside pipeclimb\n";
  if (res.internal) return kInternal;
  if (res.invalid) return kInvalidInput;
  return res.failed_verdicts ? kCheckFailed : kOk;
}

}  // namespace

void SetupReport(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<ReportCmdOptions>();
  CLI::App* sub = app.add_subcommand("report", kReportHelp);
  sub->add_option("networks", opt->networks, "Network files")->required();
  sub->add_option("--out", opt->out,
                  "Report folder (default out/report): missing, empty, or one pipeclimb wrote; "
                  "replaced whole when the new report is complete");
  sub->add_option("--robot", opt->robot, "Robot file (default: the built-in MPC-III)");
  sub->add_option("--mu", opt->mu, "Orientations for the speed tables (default 0,30,60)");
  sub->add_option("--jobs", opt->jobs, "Networks analysed in parallel (default: the core count)")
      ->check(Whole(1, 256));
  sub->add_option("--render-mu", opt->render_mu,
                  "Orientation of the pictures and the simulation (default 30)")
      ->check(Decimal(-360, 360, End::kClosed, End::kClosed, "deg"));
  sub->add_option("--frames", opt->frames, "Frames of the traverse per network (default 12)")
      ->check(Whole(1, 1000));
  sub->add_option("--video-seconds", opt->video_seconds,
                  "Longest video per network: the traverse at the smallest 1-2-5 speed-up that "
                  "fits (default 10)")
      ->check(Decimal(1, 600, End::kClosed, End::kClosed, "s"));
  sub->add_flag("--pdf", opt->pdf,
                "Also report.pdf: a cover (date, version, the inputs' SHA-256) and every page, "
                "printed by headless chromium and joined by pdfunite");
  sub->callback([opt, run] { *run = [opt] { return RunReport(*opt); }; });
}

}  // namespace pipeclimb::cli
