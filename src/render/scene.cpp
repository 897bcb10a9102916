// The scene of the pictures, asked of the study: every number in a picture is a study's result.
#include <algorithm>

#include "core/format.h"
#include "render/render.h"
#include "study/study.h"

namespace pipeclimb::render {

std::vector<double> FrameStations(const kinematics::Timeline& tl, int frames) {
  std::vector<double> s;
  for (int k = 0; k < frames; ++k)
    s.push_back(tl.start_s_mm + (tl.end_s_mm - tl.start_s_mm) * k / std::max(1, frames - 1));
  return s;
}

Scene GatherScene(study::Study& study, const RenderOptions& opt) {
  Scene sc;
  sc.route = &study.route();
  sc.robot = &study.robot();
  sc.bore = &study.bore();
  sc.timeline = study.timeline();
  if (opt.overview) {
    sc.start = study.Poses(opt.mu_deg, {sc.timeline.start_s_mm}).poses.front();
    const verdicts::Traversal& t = study.Traverse(opt.mu_deg);
    if (t.failure_pose) {
      sc.stop = *t.failure_pose;
      sc.stop_fitting = t.failure_pose->fitting;
      const auto& fits = study.network().fittings;
      sc.stop_label = "stops: " + std::string(verdicts::ToString(t.failure)) + ", route[" +
                      std::to_string(sc.stop_fitting) + "] " +
                      (sc.stop_fitting >= 0 && sc.stop_fitting < static_cast<int>(fits.size())
                           ? std::string(network::ToString(fits[sc.stop_fitting].type()))
                           : std::string()) +
                      ", s = " + format::Fixed(t.failure_pose->s, 0) + " mm";
    }
  }
  if (opt.frame_images || opt.video) {
    // Past the first failure the robot stays where it stopped: no frame shows it further on.
    const verdicts::Traversal& t = study.Traverse(opt.mu_deg);
    const double last = t.complete
                            ? sc.timeline.end_s_mm
                            : std::max(sc.timeline.start_s_mm, t.reach_s - verdicts::kLocateMm);
    std::vector<double> stations = FrameStations(sc.timeline, opt.frames);
    for (double& s : stations) s = std::min(s, last);
    sc.frames = study.Poses(opt.mu_deg, stations).poses;
  }
  if (opt.charts) {
    sc.envelope = study.Envelope(opt.mu_deg, 5);
    for (auto layout : {dynamics::Layout::k3ood, dynamics::Layout::kCascade,
                        dynamics::Layout::kLocked, dynamics::Layout::kScheduled}) {
      dynamics::SimOptions so;
      so.layout = layout;
      sc.drives.push_back({layout, &study.Simulate(opt.mu_deg, so)});
    }
    std::vector<double> mus;
    for (int mu = 0; mu <= 120; ++mu) mus.push_back(mu);
    sc.sweep = study.Paths(mus).orientations;
    sc.widest_fitting = study.Paths({30}).orientations.front().widest_fitting;
  }
  return sc;
}

}  // namespace pipeclimb::render
