#include "render/render.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <limits>

#include "core/palette.h"
#include "render/chart.h"
#include "study/study.h"
#include "support/test_networks.h"
#include "verdicts/traverse.h"
#include "verdicts/verdicts.h"

using namespace pipeclimb;

TEST_CASE("render writes an overview, frames, a video and charts with content", "[render][slow]") {
  study::Study study(pipeclimb::testing::SourcePath("networks/mpc3-paper.json"),
                     robot::DefaultRobot());
  auto dir = std::filesystem::temp_directory_path() / "pipeclimb_render_test";
  std::filesystem::remove_all(dir);
  render::RenderOptions o;
  o.mu_deg = 30;
  o.frames = 6;
  o.width = 640;
  o.height = 360;
  o.out_dir = dir.string();
  o.video_seconds = 3;
  const render::Scene scene = render::GatherScene(study, o);
  render::RenderOutputs out = render::RenderNetwork(scene, o);
  // overview, 6 frames, the video, each chart and the margin strip at two sizes
  CHECK(out.files.size() == 1 + 6 + 1 + 2 * (1 + 8 + 1 + 2 + 1));
  const std::vector<std::array<uint8_t, 3>> tracks = {render::TrackColor(0), render::TrackColor(1),
                                                      render::TrackColor(2)};
  auto overview = render::ReadImageStats((dir / "overview.png").string(), tracks);
  CHECK(overview.width == 640);
  CHECK(overview.non_white > 0.05 * 640 * 360);  // not blank
  CHECK(overview.grey > 0.03 * 640 * 360);       // the bore
  for (int k = 0; k < 6; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03d.png", k);
    auto f = render::ReadImageStats((dir / "frames" / name).string(), tracks);
    INFO(name);
    CHECK(f.width == 640);
    CHECK(f.height == 360);
    CHECK(f.grey > 0.05 * 640 * 360);  // bore pixels
    // The robot shows inside the pipe in every frame: pixels of at least two track colours
    // beyond the legend swatches (24 x 24 each).
    int shown = 0;
    for (long c : f.color_pixels) shown += c > 24 * 24 + 200;
    CHECK(shown >= 2);
  }
  auto margins = render::ReadImageStats((dir / "charts" / "margins.png").string(),
                                        {render::NeutralColor(1), render::NeutralColor(2)}, 12);
  for (long n : margins.color_pixels) CHECK(n > 200);
  auto print = render::ReadImageStats((dir / "charts" / "print" / "margins.png").string(), {});
  CHECK(print.width == 1600);
  render::VideoInfo v = render::ReadVideoInfo((dir / "traverse.webm").string());
  // The whole traverse (the paper network passes at 30°) within 3 s: 56.2 s at 20x = 2.81 s,
  // a frame every 1/8 s to its end, then 1 s held.
  const double traverse = study.timeline().traverse_time_s;
  CHECK(scene.video.covered_s == Approx(traverse).epsilon(1e-3));
  CHECK(scene.video.speedup == 20);
  CHECK(v.frames == static_cast<int>(std::ceil(traverse / 20 * 8)) + 1 + 8);
  CHECK(v.width == 640);
  CHECK(v.height == 360);
  for (const char* chart :
       {"compression.png", "track_speeds_3ood.png", "slip_locked.png", "track_speeds_cascade.png",
        "speed_ratio_sweep.png", "path_length_sweep.png", "print/track_speeds_3ood.png"}) {
    auto c = render::ReadImageStats((dir / "charts" / chart).string(), tracks, 12);
    INFO(chart);
    for (long n : c.color_pixels) CHECK(n > 200);  // every track's series is drawn in its colour
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("The overview marks where the robot stops, and only then", "[render]") {
  // In the fail colour: a marker and its label where the traverse at the pictures' roll stops
  // (tee-run-cap at mu 30 stops in its tee); none for the paper network, which it passes.
  const std::vector<std::array<uint8_t, 3>> fail = {palette::VerdictColor("fail")};
  auto red = [&](const std::string& net, bool* stops) {
    study::Study study(pipeclimb::testing::SourcePath(net), robot::DefaultRobot());
    const auto dir = std::filesystem::temp_directory_path() / "pipeclimb_overview_stop_test";
    std::filesystem::remove_all(dir);
    render::RenderOptions o;
    o.mu_deg = 30;
    o.width = 960;
    o.height = 540;
    o.out_dir = dir.string();
    o.frame_images = o.video = o.charts = false;
    const render::Scene scene = render::GatherScene(study, o);
    *stops = scene.stop.has_value();
    render::RenderNetwork(scene, o);
    const long n =
        render::ReadImageStats((dir / "overview.png").string(), fail, 20).color_pixels[0];
    std::filesystem::remove_all(dir);
    return n;
  };
  bool stops = false;
  const long tee = red("networks/tee-run-cap-nps10.json", &stops);
  CHECK(stops);
  CHECK(tee > 150);  // the marker (a disc of radius 8 px: ~200 px) and its label's text and frame
  const long paper = red("networks/mpc3-paper.json", &stops);
  CHECK_FALSE(stops);
  CHECK(paper < 20);
}

TEST_CASE("The video plays the traverse at the smallest 1-2-5 speed-up within its cap",
          "[render]") {
  // 1196 s (a long line) in 10 s: 100x is 11.96 s, too long; 200x is 5.98 s.
  render::VideoPlan p = render::PlanVideo(1196, 10);
  CHECK(p.speedup == 200);
  CHECK(p.seconds == Approx(5.98));
  CHECK(p.frames == 48 + 1 + 8);  // ceil(5.98 x 8) frames to the end, its last, 1 s held
  p = render::PlanVideo(5, 10);   // short: real time
  CHECK(p.speedup == 1);
  CHECK(p.frames == 40 + 1 + 8);
  p = render::PlanVideo(50, 10);  // exactly 5x fits
  CHECK(p.speedup == 5);
  CHECK(p.seconds == Approx(10));
  // Whatever the traverse, the video is within the cap and the next smaller step would not be.
  for (double t : {0.3, 7.0, 99.0, 1234.5, 86400.0}) {
    const render::VideoPlan q = render::PlanVideo(t, 12);
    INFO(t);
    CHECK(q.seconds <= 12 + 1e-9);
    const double m = q.speedup / std::pow(10.0, std::floor(std::log10(q.speedup) + 1e-12));
    const double smaller = q.speedup * (m == 1 ? 0.5 : m == 2 ? 0.5 : 0.4);
    if (q.speedup > 1) CHECK(t / smaller > 12);
  }
}

TEST_CASE("The route strip's smallest margin is the check's, and stops where the robot does",
          "[render]") {
  // The strip's data (5 mm stations) against check's located worst places: the smallest
  // normalised margin along the strip is at or above check's (it locates each extreme to 0.1 mm)
  // and close to it; on tee-run-cap the strip ends where the robot stops and the image shows the
  // unreached part in grey and the stop in the fail colour.
  for (const char* net : {"networks/mpc3-paper.json", "networks/tee-run-cap-nps10.json"}) {
    INFO(net);
    study::Study study(pipeclimb::testing::SourcePath(net), robot::DefaultRobot());
    const robot::Robot& robot = study.robot();
    const verdicts::CheckResult& res = study.Check({30}, verdicts::kDefaultStepMm);
    double checked = std::numeric_limits<double>::infinity();
    for (const auto& v : res.orientations.front().checks) {
      const double scale = verdicts::MarginScale(robot, v.check);
      if (scale > 0 && std::isfinite(v.margin)) checked = std::min(checked, v.margin / scale);
    }
    const render::MarginAlong m =
        render::SmallestMargins(study.route(), robot, study.Envelope(30, 5));
    REQUIRE(!m.v.empty());
    const verdicts::Traversal& t = study.Traverse(30);
    // Where it stops, the strip's stations end at the reach, and the located failure (its
    // events' poses, within 1 mm before the reach) shows in the fail colour.
    size_t n = m.v.size();
    if (!t.complete) {
      CHECK(m.s.back() < t.reach_s);
      CHECK(m.s.back() > t.reach_s - 1);
      bool failing = false;
      while (n > 0 && m.s[n - 1] > t.reach_s - 1) failing |= m.v[--n] < 0;
      CHECK(failing);
    } else {
      CHECK(m.s.back() >= study.timeline().end_s_mm - 5);
    }
    REQUIRE(n > 0);
    const double strip = *std::min_element(m.v.begin(), m.v.begin() + n);
    CHECK(strip >= checked - 1e-6);
    CHECK(strip <= checked + 0.02);
  }
  const auto dir = std::filesystem::temp_directory_path() / "pipeclimb_strip_test";
  std::filesystem::remove_all(dir);
  study::Study study(pipeclimb::testing::SourcePath("networks/tee-run-cap-nps10.json"),
                     robot::DefaultRobot());
  render::RenderOptions o;
  o.out_dir = dir.string();
  o.overview = o.frame_images = o.video = false;
  const render::Scene scene = render::GatherScene(study, o);
  render::RenderNetwork(scene, o);
  // The first pipe's colour: its stroke margin, about 0.21 of 16 mm.
  const double first = render::SmallestMargins(study.route(), study.robot(), scene.envelope).v[0];
  const auto strip =
      render::ReadImageStats((dir / "charts" / "margin_strip.png").string(),
                             {palette::VerdictColor("fail"), render::MarginColor(first)}, 10);
  CHECK(strip.grey > 800 * 48 / 3);     // tee-run-cap stops at 13.7 of 21.9 m: its rest is grey
  CHECK(strip.color_pixels[0] > 100);   // the stop's label and the key's swatch
  CHECK(strip.color_pixels[1] > 3000);  // the first pipe: ~100 of the strip's 752 x 48 px
  std::filesystem::remove_all(dir);
}

TEST_CASE("Nice ticks", "[render]") {
  auto t = render::NiceTicks(0, 56.2, 8);
  REQUIRE(t.size() >= 5);
  CHECK(t.front() == 0);
  CHECK(t[1] - t[0] == Approx(10));
  t = render::NiceTicks(0.33, 1.36, 6);
  CHECK(t[1] - t[0] == Approx(0.2));
}

TEST_CASE("The survey overview colours each component by its coverage", "[render][survey]") {
  // A capped tee branch (tests/pcf/make_plants.py): the run is inspected, the branch is not.
  survey::Options o;
  o.mus = {0, 60};
  const survey::Result r =
      survey::Survey({pipeclimb::testing::SourcePath("tests/pcf/plant-tee-branch-cap.pcf")},
                     robot::DefaultRobot(), o);
  REQUIRE(r.components_covered > 0);
  REQUIRE(r.components_covered < static_cast<int>(r.components.size()));
  for (const auto& c : r.components) REQUIRE_FALSE(c.component.lines_mm.empty());
  auto dir = std::filesystem::temp_directory_path() / "pipeclimb_survey_overview_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::vector<std::array<uint8_t, 3>> colors = {render::CoveredColor(),
                                                      render::UncoveredColor()};
  render::WriteSurveyOverview(r, (dir / "some.png").string(), 640, 360);
  const auto some = render::ReadImageStats((dir / "some.png").string(), colors, 20);
  CHECK(some.width == 640);
  CHECK(some.height == 360);
  // Each legend swatch is 19 x 19 pixels; the tubes add many more of their colour.
  const long swatch = 19 * 19;
  CHECK(some.color_pixels[0] > 5 * swatch);
  CHECK(some.color_pixels[1] > 5 * swatch);
  // The same line with every component covered, then none: only the other colour's swatch stays.
  survey::Result all = r, none = r;
  for (auto& c : all.components) c.covered = true;
  for (auto& c : none.components) c.covered = false;
  render::WriteSurveyOverview(all, (dir / "all.png").string(), 640, 360);
  render::WriteSurveyOverview(none, (dir / "none.png").string(), 640, 360);
  const auto a = render::ReadImageStats((dir / "all.png").string(), colors, 20);
  const auto n = render::ReadImageStats((dir / "none.png").string(), colors, 20);
  CHECK(a.color_pixels[1] <= swatch);
  CHECK(n.color_pixels[0] <= swatch);
  CHECK(a.color_pixels[0] > some.color_pixels[0]);
  CHECK(n.color_pixels[1] > some.color_pixels[1]);
  // The tubes' pixels move between the colours, about all of them (shading changes a few).
  const double moved = static_cast<double>(a.color_pixels[0] - swatch);
  CHECK(std::abs(moved - (some.color_pixels[0] + some.color_pixels[1] - 2 * swatch)) < 0.1 * moved);
  // An output that cannot be written is an OutputError.
  CHECK_THROWS_AS(render::WriteSurveyOverview(r, (dir / "no" / "such" / "x.png").string()),
                  OutputError);
  std::filesystem::remove_all(dir);
}
