// The survey of plant lines (docs/model.md §10): launch points, traversal along tee runs and not
// into branches, retrieval driven backwards, coverage by hand, two files joined at a
// continuation point. The plant files are tests/pcf/plant-*.pcf (tests/pcf/make_plants.py).
#include "survey/survey.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "pcf/pcf.h"
#include "support/test_networks.h"
#include "verdicts/traverse.h"

using namespace pipeclimb;
using pipeclimb::testing::SourcePath;

namespace {

survey::Result Run(const std::vector<std::string>& rel, const robot::Robot& robot,
                   std::vector<double> mus = {0, 30, 60, 90}) {
  survey::Options o;
  o.mus = std::move(mus);
  o.threads = 2;
  return survey::Survey(pipeclimb::testing::SourcePaths(rel), robot, o);
}

robot::Robot Slippery() {
  // The MPC-III with a track friction of 0.04: 3 mu min N is then just under the 1.5 x weight a
  // vertical climb asks (48.9 N at the riser's foot), while going down needs none.
  return robot::ReadRobot(
      R"({"format": "pipeclimb-robot/1", "name": "slippery", "traction": {"friction_coefficient": 0.04}})",
      "slippery.json");
}

}  // namespace

TEST_CASE("A riser down to a cap: down passes; back up only when the tracks grip", "[survey]") {
  // Flange at z = 7 m, 2 m run, elbow down, 6.2 m riser, elbow, 2 m run, cap: one open end.
  const auto good = Run({"tests/pcf/plant-riser-cap.pcf"}, robot::DefaultRobot());
  REQUIRE(good.launch_points.size() == 1);
  CHECK(good.launch_points[0].what == "flange");
  CHECK(good.launch_points[0].end.line == 7);
  REQUIRE(good.routes.size() == 1);
  const survey::Route& gr = good.routes[0];
  CHECK(gr.to == -1);  // closed by the cap
  CHECK_THAT(gr.ends, Catch::Contains("CAP at line 31"));
  for (const auto& d : gr.drives) {
    CHECK(d.complete);
    CHECK(d.retrievable);
  }
  CHECK(good.components_covered == 7);
  CHECK(good.covered_length_mm == Approx(good.total_length_mm));

  const auto bad = Run({"tests/pcf/plant-riser-cap.pcf"}, Slippery());
  const survey::Route& br = bad.routes[0];
  for (const auto& d : br.drives) {
    INFO("mu " << d.mu_deg);
    CHECK(d.complete);  // down: gravity helps
    CHECK_FALSE(d.retrievable);
    REQUIRE(d.back_failure);
    CHECK(d.back_failure->check == verdicts::CheckKind::kTraction);
    // It stops climbing back in the lower elbow (forward arc length 8.6..9.8 m: the riser's foot).
    CHECK(d.back_failure->type == "bend");  // a PCF ELBOW is emitted as a bend of its radius
    CHECK(d.back_reach_mm > 8600);
    CHECK(d.back_reach_mm < 9800);
    // The route lies in one vertical plane: the reversed frame mirrors the roll (mu' = 180 - mu).
    CHECK(std::fmod(d.back_mu_deg + d.mu_deg, 360.0) == Approx(180).margin(1e-6));
  }
  // Reached but lost: nothing counts as inspected, and the reason says why.
  CHECK(bad.components_covered == 0);
  CHECK(bad.recommended.empty());
  for (const auto& c : bad.components)
    CHECK_THAT(c.blocked_by, Catch::Contains("not retrievable: traction fails driving back"));
}

TEST_CASE("A component taken out of the line makes two launch points", "[survey]") {
  // The riser plant with its 6.2 m riser (the PIPE on line 19) taken out: the elbows' ends it
  // joined are open; the riser is no part of the line.
  const auto whole = Run({"tests/pcf/plant-riser-cap.pcf"}, robot::DefaultRobot(), {0, 60});
  std::vector<std::string> files = {SourcePath("tests/pcf/plant-riser-cap.pcf")};
  survey::Options o;
  o.mus = {0, 60};
  o.study.pcf.opened = {{"", 19}};
  const auto cut = survey::Survey(files, robot::DefaultRobot(), o);
  REQUIRE(cut.components.size() == whole.components.size() - 1);
  double riser = 0;
  for (const auto& c : whole.components)
    if (c.component.line == 19) riser = c.component.length_mm;
  CHECK(riser == Approx(6000).margin(500));
  for (const auto& c : cut.components) CHECK(c.component.line != 19);
  CHECK(cut.total_length_mm == Approx(whole.total_length_mm - riser));
  REQUIRE(cut.launch_points.size() == 3);
  int elbow_ends = 0;
  for (const auto& lp : cut.launch_points) elbow_ends += lp.end.component == "ELBOW";
  CHECK(elbow_ends == 2);
  // From the flange: the run and the upper elbow, out through the opening at its far end.
  const survey::Route& from_flange = cut.routes[cut.launch_points[0].route];
  CHECK(from_flange.to >= 0);
  CHECK(cut.launch_points[from_flange.to].end.component == "ELBOW");
  // Every component left is inspected, and the survey says what was taken out.
  CHECK(cut.components_covered == static_cast<int>(cut.components.size()));
  REQUIRE(cut.opened.size() == 1);
  CHECK_THAT(cut.opened[0], Catch::EndsWith("plant-riser-cap.pcf:19"));
  // A line that is no component's record is an error naming --open's option.
  o.study.pcf.opened = {{"", 3}};
  try {
    survey::Survey(files, robot::DefaultRobot(), o);
    FAIL("no error");
  } catch (const pcf::OptionError& e) {
    CHECK(e.option() == "open");
    CHECK_THAT(e.message(), Catch::Contains("3 is not the line of a piping component"));
  }
}

TEST_CASE("A tee's capped branch is reachable only through a branch turn", "[survey]") {
  // Flange, 1378.5 mm pipe, tee (C = 381), 1378.5 mm pipe, 90° elbow, 3519 mm pipe, flange; the
  // branch: 2848 mm pipe and a 152 mm cap. Lengths along the centre line through each corner
  // and tee centre: 11000 mm, the branch 3000 of it.
  const auto r = Run({"tests/pcf/plant-tee-branch-cap.pcf"}, robot::DefaultRobot());
  REQUIRE(r.launch_points.size() == 2);
  CHECK(r.total_length_mm == Approx(11000));
  REQUIRE(r.routes.size() == 2);
  CHECK(r.routes[0].to == 1);
  CHECK(r.routes[1].to == 0);
  // Along the run, not into the branch: the walks hold no branch component.
  for (const auto& rt : r.routes)
    for (const auto& rc : rt.path) CHECK(r.components[rc.component].component.line != 19);
  int uncovered_branch = 0;
  for (const auto& c : r.components)
    if (c.component.line == 19 || c.component.line == 22) {
      CHECK_FALSE(c.covered);
      CHECK_THAT(c.blocked_by, Catch::Contains("branch turn"));
      ++uncovered_branch;
    }
  CHECK(uncovered_branch == 2);
  // The MPC-III stops at the tee's opening (tilt) from both sides at these rolls, so it inspects
  // the two legs up to the tee: 100 + 1378.5 from L1, 1378.5 + 762 + 3519 + 100 from L2.
  for (const auto& rt : r.routes)
    for (const auto& d : rt.drives) {
      CHECK_FALSE(d.complete);
      CHECK(d.retrievable);
    }
  CHECK(r.covered_length_mm == Approx(100 + 1378.5 + 1378.5 + 762 + 3519 + 100));
  CHECK(r.components_covered == 6);
  // Greedy: L2's leg first (5759.5 mm), then L1's (1478.5 mm).
  REQUIRE(r.recommended.size() == 2);
  CHECK(r.recommended[0].launch == 1);
  CHECK(r.recommended[0].adds_mm == Approx(5759.5));
  CHECK(r.recommended[1].launch == 0);
  CHECK(r.recommended[1].covered_fraction == Approx(7238.0 / 11000));
}

TEST_CASE("Two files meeting at a continuation point are one line", "[survey]") {
  // plant-two-a.pcf ends at (6381, 2381, 0), where plant-two-b.pcf (another pipeline) begins.
  const auto a = Run({"tests/pcf/plant-two-a.pcf"}, robot::DefaultRobot(), {0});
  CHECK(a.launch_points.size() == 2);  // its flange and the continuation point
  const auto ab =
      Run({"tests/pcf/plant-two-a.pcf", "tests/pcf/plant-two-b.pcf"}, robot::DefaultRobot(), {0});
  REQUIRE(ab.launch_points.size() == 2);  // the two flanges: the joint is no open end
  CHECK(std::filesystem::path(ab.launch_points[0].end.file).filename() == "plant-two-a.pcf");
  CHECK(std::filesystem::path(ab.launch_points[1].end.file).filename() == "plant-two-b.pcf");
  CHECK(ab.launch_points[1].end.line == 20);  // in b's own numbering
  CHECK(ab.components.size() == 8);
  CHECK(ab.total_length_mm == Approx(8762 + 6238));
  REQUIRE(ab.routes.size() == 2);
  CHECK(ab.routes[0].to == 1);
  CHECK(ab.routes[0].drives[0].complete);
  CHECK(ab.components_covered == 8);
  // The route runs through both files' components, in order.
  const auto& path = ab.routes[0].path;
  REQUIRE(path.size() == 8);
  CHECK(std::filesystem::path(ab.components[path[3].component].component.file).filename() ==
        "plant-two-a.pcf");
  CHECK(std::filesystem::path(ab.components[path[4].component].component.file).filename() ==
        "plant-two-b.pcf");
  for (size_t i = 1; i < path.size(); ++i) CHECK(path[i].s0_mm == Approx(path[i - 1].s1_mm));
  CHECK(path.back().s1_mm == Approx(ab.routes[0].length_mm));
}

TEST_CASE("The reversed import is the walk driven back", "[survey][pcf]") {
  const std::string file = SourcePath("tests/pcf/plant-two-a.pcf");
  std::string text;
  {
    std::ifstream in(file);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  pcf::Options o;
  o.start = pcf::Start{};
  o.start->open_end = 0;
  const pcf::Import fwd = pcf::ImportPcf(text, file, o);
  o.reverse = true;
  const pcf::Import back = pcf::ImportPcf(text, file, o);
  network::Route rf(fwd.network), rb(back.network);
  REQUIRE(rb.length() == Approx(rf.length()));
  // The same centre line, run the other way: a point at s is the reversed one's at L - s.
  for (double s : {0.0, 1000.0, 5000.0, 7900.0, rf.length()}) {
    const auto pf = rf.At(s), pb = rb.At(rf.length() - s);
    CHECK((pf.p - pb.p).norm() < 1e-6);
    CHECK((pf.f.t + pb.f.t).norm() < 1e-9);
  }
  CHECK(fwd.start_line == back.end_line);
  CHECK(fwd.end_line == back.start_line);
}

TEST_CASE("The reversed robot mirrors its rollers and linkages along the module", "[survey]") {
  robot::Robot r = robot::DefaultRobot();
  r.roller_offsets_mm = {-70, 10, 75};
  const robot::Robot b = survey::Reversed(r);
  CHECK(b.roller_offsets_mm == std::vector<double>{-75, -10, 70});
  CHECK(survey::Reversed(b).roller_offsets_mm == r.roller_offsets_mm);
  CHECK(survey::Bands({0, 1, 2, 5, 6}, {true, true, false, true, true}) ==
        survey::Band{{0, 1}, {5, 6}});
}

TEST_CASE("Launch points are the open ends of every pipeline; olets are no launch point",
          "[survey][pcf]") {
  for (const std::string rel :
       {"tests/pcf/tee-reducer.pcf", "tests/pcf/latin1-two-pipelines.pcf"}) {
    INFO(rel);
    const std::string file = SourcePath(rel);
    std::ifstream in(file, std::ios::binary);
    const std::string text{std::istreambuf_iterator<char>(in), {}};
    pcf::Options all;
    all.pipeline = "all";
    const pcf::Import imp = pcf::ImportPcf(text, file, all);
    const auto r = Run({rel}, robot::DefaultRobot(), {0});
    REQUIRE(r.launch_points.size() == imp.open_ends.size());
    for (size_t i = 0; i < r.launch_points.size(); ++i)
      CHECK(r.launch_points[i].end.line == imp.open_ends[i].line);
    // Every component is on the plant's list once, with its own line.
    CHECK(r.components.size() == imp.plant.size());
    double inspected = 0;
    for (const auto& c : r.components) {
      CHECK(c.covered != c.from.empty());
      CHECK(c.covered == c.blocked_by.empty());
      if (c.covered) inspected += c.component.length_mm;
      CHECK(c.component.keyword != "OLET");
    }
    CHECK(inspected == Approx(r.covered_length_mm));
  }
}
