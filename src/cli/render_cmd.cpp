// `pipeclimb render NET --mu DEG [--frames N] [--size WxH] --out DIR [--what LIST]`: the
// overview picture, frames of the traverse, its video and the charts.
#include <chrono>
#include <iostream>
#include <sstream>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/options.h"
#include "core/format.h"
#include "core/limits.h"
#include "core/text.h"
#include "render/render.h"

namespace pipeclimb::cli {
namespace {

struct RenderCmdOptions {
  std::string network;
  std::string robot;
  double mu_deg = 30;
  int frames = 24;
  double video_seconds = 10;
  std::string size = "1280x720";
  std::string out;
  std::string what = "overview,frames,video,charts";
  WallOptions wall;
};

int RunRender(const RenderCmdOptions& opt) {
  render::RenderOptions ro;
  ro.mu_deg = opt.mu_deg;
  ro.frames = opt.frames;
  ro.video_seconds = opt.video_seconds;
  {
    const size_t x = opt.size.find('x');
    const auto w = x == std::string::npos ? std::nullopt : text::ParseWhole(opt.size.substr(0, x));
    const auto h = x == std::string::npos ? std::nullopt : text::ParseWhole(opt.size.substr(x + 1));
    const bool digits = opt.size.find_first_not_of("0123456789x") == std::string::npos;
    if (!digits || !w || !h || *w < 64 || *h < 64 || *w > 7680 || *h > 4320)
      throw InputError(
          "command line", {}, "--size",
          "\"" + text::Shown(opt.size) +
              "\" is not a frame size (allowed: WxH, 64x64 to 7680x4320, e.g. 1280x720)");
    ro.width = static_cast<int>(*w);
    ro.height = static_cast<int>(*h);
  }
  ro.overview = ro.frame_images = ro.video = ro.charts = false;
  std::stringstream ws(opt.what);
  std::string item;
  int items = 0;
  while (std::getline(ws, item, ',')) {
    ++items;
    if (item == "overview")
      ro.overview = true;
    else if (item == "frames")
      ro.frame_images = true;
    else if (item == "video")
      ro.video = true;
    else if (item == "charts")
      ro.charts = true;
    else
      throw InputError("command line", {}, "--what",
                       "\"" + text::Shown(item) +
                           "\" is not allowed (allowed: overview, frames, video, charts)");
  }
  if (items == 0)
    throw InputError("command line", {}, "--what",
                     "\"\" names nothing to render (allowed: a comma-separated list of overview, "
                     "frames, video, charts)");
  if (ro.frame_images || ro.video)
    // The video's frames at most: its longest length (a plan whose traverse fills the cap).
    CheckLimit(((ro.frame_images ? static_cast<double>(ro.frames) : 0.0) +
                (ro.video ? render::PlanVideo(ro.video_seconds, ro.video_seconds).frames : 0)) *
                   ro.width * ro.height,
               limits::kMaxRenderPixels, "--frames",
               "pixels to render (frames and video frames x width x height)",
               "fewer --frames, a shorter --video-seconds or a smaller --size");
  // The output folder is checked before any work; nothing is touched if it is refused.
  const files::OutputDir out(opt.out, "--out", {opt.network, opt.robot});
  const robot::Robot robot = LoadRobotOption(opt.robot);
  study::Study study(opt.network, robot, opt.wall.ToStudy());
  NoteInput(study);
  study.timeline();  // the route fits the robot
  auto t0 = std::chrono::steady_clock::now();
  const render::Scene scene = render::GatherScene(study, ro);  // the study computes, render draws
  render::RenderOutputs res;
  // Rendered into a fresh folder, then swapped in for --out: a failed run leaves the old one.
  out.Build([&](const std::string& tmp) {
    ro.out_dir = tmp;
    res = render::RenderNetwork(scene, ro);
  });
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& f : res.files) std::cout << out.path() << "/" << f << "\n";
  std::cerr << "pipeclimb: rendered " << res.files.size() << " files in " << format::Fixed(secs, 2)
            << " s (" << format::Fixed(1e3 * res.frame_seconds, 1) << " ms per frame at "
            << ro.width << "x" << ro.height << ")\n";
  return kOk;
}

}  // namespace

void SetupRender(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<RenderCmdOptions>();
  CLI::App* sub = app.add_subcommand("render", kRenderHelp);
  sub->add_option("network", opt->network, "Network file")->required();
  sub->add_option("--robot", opt->robot, "Robot file (default: the built-in MPC-III)");
  sub->add_option("--mu", opt->mu_deg, "Orientation, degrees (default 30)")
      ->check(Decimal(-360, 360, End::kClosed, End::kClosed, "deg"));
  sub->add_option("--frames", opt->frames, "Frame images of the traverse (default 24)")
      ->check(Whole(1, 10000));
  sub->add_option("--video-seconds", opt->video_seconds,
                  "Longest video: the traverse at the smallest 1-2-5 speed-up that fits "
                  "(default 10)")
      ->check(Decimal(1, 600, End::kClosed, End::kClosed, "s"));
  sub->add_option("--size", opt->size, "Frame size WxH (default 1280x720)");
  sub->add_option("--out", opt->out,
                  "Output folder: missing, empty, or one pipeclimb wrote (then replaced whole)")
      ->required();
  sub->add_option("--what", opt->what, "Subset: overview,frames,video,charts (default all)");
  AddWallOptions(sub, &opt->wall);
  sub->callback([opt, run] { *run = [opt] { return RunRender(*opt); }; });
}

}  // namespace pipeclimb::cli
