#include "render/render.h"

#include <catch2/catch.hpp>
#include <filesystem>

#include "core/palette.h"
#include "render/chart.h"
#include "study/study.h"
#include "support/test_networks.h"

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
  render::RenderOutputs out = render::RenderNetwork(render::GatherScene(study, o), o);
  CHECK(out.files.size() == 1 + 6 + 1 + 2 * (1 + 8 + 1 + 2));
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
  CHECK(print.width == 2000);
  render::VideoInfo v = render::ReadVideoInfo((dir / "traverse.webm").string());
  CHECK(v.frames == 6);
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
