// The scene of the pictures, asked of the study: every number in a picture is a study's result.
#include <algorithm>
#include <cmath>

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

VideoPlan PlanVideo(double covered_s, double max_seconds) {
  VideoPlan p;
  p.covered_s = std::max(0.0, covered_s);
  if (!(max_seconds > 0)) max_seconds = 1;
  // The smallest speed-up of 1, 2, 5 x 10^k (k >= 0) that plays the traverse within the cap.
  for (double mag = 1;; mag *= 10) {
    bool found = false;
    for (double m : {1.0, 2.0, 5.0})
      if (p.covered_s / (m * mag) <= max_seconds + 1e-9) {
        p.speedup = m * mag;
        found = true;
        break;
      }
    if (found || mag > 1e12) break;
  }
  p.seconds = p.covered_s / p.speedup;
  // A frame every 1/fps of video, the last on the end, then one second holding the last pose.
  p.frames =
      static_cast<int>(std::ceil(p.seconds * kVideoFps - 1e-9)) + 1 + static_cast<int>(kVideoFps);
  return p;
}

namespace {

// "stops: contact, route[7] tee, s = 13718 mm" for a traverse that stops.
std::string StopLabel(const study::Study& study, verdicts::CheckKind failure,
                      const mechanics::PoseState& p) {
  const auto& fits = study.network().fittings;
  return "stops: " + std::string(verdicts::ToString(failure)) + ", route[" +
         std::to_string(p.fitting) + "] " +
         (p.fitting >= 0 && p.fitting < static_cast<int>(fits.size())
              ? std::string(network::ToString(fits[p.fitting].type()))
              : std::string()) +
         ", s = " + format::Fixed(p.s, 0) + " mm";
}

}  // namespace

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
      sc.stop_label = StopLabel(study, t.failure, *t.failure_pose);
    }
  }
  if (opt.frame_images || opt.video) {
    // Past the first failure the robot stays where it stopped: no frame shows it further on.
    const verdicts::Traversal& t = study.Traverse(opt.mu_deg);
    const kinematics::Timeline& tl = sc.timeline;
    const double last =
        t.complete ? tl.end_s_mm : std::max(tl.start_s_mm, t.reach_s - verdicts::kLocateMm);
    if (opt.frame_images) {
      std::vector<double> stations = FrameStations(tl, opt.frames);
      for (double& s : stations) s = std::min(s, last);
      sc.frames = study.Poses(opt.mu_deg, stations).poses;
    }
    if (opt.video) {
      // The traverse to where it ends (the stop, when it stops) at the plan's speed-up.
      sc.video = PlanVideo((last - tl.start_s_mm) / tl.body_speed_mm_s, opt.video_seconds);
      std::vector<double> stations;
      for (int k = 0; k < sc.video.frames; ++k)
        stations.push_back(
            std::min(last, tl.start_s_mm + tl.body_speed_mm_s * sc.video.speedup * k / kVideoFps));
      sc.video_poses = study.Poses(opt.mu_deg, stations).poses;
    }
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
    for (const auto& [mu, why] : opt.chart_rolls) {
      Scene::Roll r;
      r.mu_deg = mu;
      r.why = why;
      r.suffix = "_" + why.substr(0, why.find_first_of(" :"));
      r.envelope = study.Envelope(mu, 5);
      const verdicts::Traversal& t = study.Traverse(mu);
      if (t.failure_pose) {
        r.stop_s = t.failure_pose->s;
        r.stop_label = StopLabel(study, t.failure, *t.failure_pose);
      }
      sc.rolls.push_back(std::move(r));
    }
  }
  return sc;
}

}  // namespace pipeclimb::render
