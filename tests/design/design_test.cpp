#include "design/design.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "study/study.h"
#include "support/test_networks.h"
#include "verdicts/verdicts.h"

using namespace pipeclimb;
using pipeclimb::testing::SourcePath;

namespace {

design::Plan StrokePlan(const std::vector<std::string>& nets, const std::string& vary,
                        std::vector<double> mus = {0, 30, 60, 90}) {
  return design::MakePlan(pipeclimb::testing::SourcePaths(nets), robot::DefaultRobot(),
                          {design::ParseVary(vary, false)}, 0, 1, std::move(mus),
                          verdicts::kDefaultStepMm);
}

}  // namespace

TEST_CASE("A --vary names a robot field and a range; the grid is the product, first axis slowest",
          "[design]") {
  const design::Axis a = design::ParseVary("stroke_mm=4:10:2", false);
  CHECK(a.field == "geometry.stroke_mm");
  CHECK(a.values == std::vector<double>{4, 6, 8, 10});
  // A step that does not divide the range stops at the last value within it.
  CHECK(design::ParseVary("geometry.free_radius_mm=130:140:3", false).values.size() == 4);
  const design::Plan p =
      design::MakePlan({SourcePath("networks/mpc3-paper.json")}, robot::DefaultRobot(),
                       {design::ParseVary("stroke_mm=4:8:2", false),
                        design::ParseVary("module_length_mm=100:150:50", false)},
                       0, 1, {0}, 5);
  REQUIRE(p.variants.size() == 6);
  CHECK(p.variants[0] == std::vector<double>{4, 100});
  CHECK(p.variants[1] == std::vector<double>{4, 150});
  CHECK(p.variants[5] == std::vector<double>{8, 150});
  CHECK(p.sha256.front().size() == 64);
  for (const char* bad : {"stroke", "nonsense_mm=1:2:1", "stroke_mm=4:2:1", "stroke_mm=4:8:0",
                          "stroke_mm=4:8", "stroke_mm=0:8:1", "stroke_mm=a:8:1"}) {
    INFO(bad);
    CHECK_THROWS_AS(design::ParseVary(bad, false), InputError);
  }
}

TEST_CASE("A Latin hypercube puts one sample in each stratum of every axis, the same for a seed",
          "[design]") {
  auto plan = [](unsigned long seed) {
    return design::MakePlan({SourcePath("networks/mpc3-paper.json")}, robot::DefaultRobot(),
                            {design::ParseVary("stroke_mm=4:20", true),
                             design::ParseVary("spring_rate_n_per_mm=5:25", true)},
                            40, seed, {0}, 5);
  };
  const design::Plan p = plan(7);
  REQUIRE(p.variants.size() == 40);
  for (int a = 0; a < 2; ++a) {
    const double lo = a ? 5 : 4, hi = a ? 25 : 20;
    std::set<int> strata;
    for (const auto& v : p.variants) {
      CHECK(v[a] >= lo);
      CHECK(v[a] < hi);
      strata.insert(static_cast<int>(std::floor((v[a] - lo) / (hi - lo) * 40)));
    }
    CHECK(strata.size() == 40);
  }
  CHECK(plan(7).variants == p.variants);
  CHECK(plan(8).variants != p.variants);
}

TEST_CASE("A variant is the base robot read back with its values; a module keeps its layout",
          "[design]") {
  const design::Plan p =
      design::MakePlan({SourcePath("networks/mpc3-paper.json")}, robot::DefaultRobot(),
                       {design::ParseVary("module_length_mm=100:250:150", false),
                        design::ParseVary("stroke_mm=16:140:124", false)},
                       0, 1, {0}, 5);
  const robot::Robot r = design::VariantRobot(p, 0);  // 100 mm, stroke 16
  CHECK(r.module_length_mm == 100);
  CHECK(r.stroke_mm == 16);
  const robot::Robot& base = robot::DefaultRobot();
  for (size_t i = 0; i < r.roller_offsets_mm.size(); ++i)
    CHECK(r.roller_offsets_mm[i] == Approx(base.roller_offsets_mm[i] * 100 / 150));
  CHECK(r.linkage_offsets_mm[1] == Approx(base.linkage_offsets_mm[1] * 100 / 150));
  CHECK(r.mass_kg == base.mass_kg);
  // A stroke beyond the free radius makes no robot: the robot reader says why.
  try {
    design::VariantRobot(p, 1);  // stroke 140 > free radius 139.25
    FAIL("a stroke beyond the free radius was accepted");
  } catch (const InputError& e) {
    CHECK(std::string(e.message()).find("not smaller than the free radius") != std::string::npos);
  }
  // A module longer than the robot: refused the same way.
  CHECK_THROWS_AS(design::VariantRobot(p, 2), InputError);
}

TEST_CASE("The base robot's variant is check's answer for it", "[design]") {
  // The same study work: the band, the recommended roll and the margin at the best roll are
  // check's, on the paper network and on tee-run-cap (which fails at every roll).
  for (const char* net : {"networks/mpc3-paper.json", "networks/tee-run-cap-nps10.json"}) {
    INFO(net);
    const std::vector<double> mus = {0, 20, 40, 60, 80, 100};
    const design::Plan p = StrokePlan({net}, "stroke_mm=16:16:1", mus);
    const design::Engine engine(p, {});
    const design::VariantResult r = engine.Evaluate(0);
    REQUIRE(r.inputs.size() == 1);
    study::Study s(SourcePath(net), robot::DefaultRobot());
    const verdicts::CheckResult& c = s.Check(mus, verdicts::kDefaultStepMm);
    double band = 0;
    for (const auto& b : c.pass_band_deg) band += b[1] - b[0];
    CHECK(r.inputs[0].band_deg == band);
    CHECK(r.inputs[0].overall == std::string(c.Overall()));
    CHECK(r.inputs[0].recommended_mu_deg == c.recommended_mu_deg);
    double best = -1e300, reach = 0;
    for (const auto& o : c.orientations) {
      if (o.complete && o.verdict != verdicts::Status::kFail)
        best = std::max(best, o.min_normalised);
      reach = std::max(reach, o.reach_mm);
    }
    CHECK(r.inputs[0].reach_mm == reach);
    if (!c.pass_band_deg.empty()) {
      CHECK(r.Pass());
      CHECK(r.Margin() == best);
    } else {
      // What limits it: the first failure of the roll that gets farthest (tee-run-cap: in its tee).
      const verdicts::Orientation* far = nullptr;
      for (const auto& o : c.orientations)
        if (!far || o.reach_mm > far->reach_mm) far = &o;
      CHECK_FALSE(r.Pass());
      REQUIRE(r.Limit());
      REQUIRE(far->first_failure);
      CHECK(r.Limit()->check == std::string(far->first_failure->name()));
      CHECK(r.Limit()->index == far->first_failure->index);
      CHECK(r.Limit()->type == "tee");
      CHECK(r.Limit()->s_mm == far->first_failure->s_mm);
    }
  }
}

TEST_CASE("On the paper network the stroke boundary is the largest bend compression, in a bend",
          "[design]") {
  // Independently: the stroke the base robot uses at each roll is stroke - check's stroke margin
  // (its largest compression, located); a variant passes iff its stroke exceeds that at some
  // roll, i.e. the smallest over the rolls. Below it the stroke check fails in an elbow.
  const std::vector<double> mus = {0, 30, 60, 90};
  study::Study s(SourcePath("networks/mpc3-paper.json"), robot::DefaultRobot());
  const verdicts::CheckResult& c = s.Check(mus, verdicts::kDefaultStepMm);
  double need = 1e300;
  for (const auto& o : c.orientations)
    for (const auto& v : o.checks)
      if (v.check == verdicts::CheckKind::kStroke) need = std::min(need, 16 - v.margin);
  INFO("largest compression at the best roll " << need << " mm");
  REQUIRE(need > 3);
  REQUIRE(need < 5);
  const design::Plan p = StrokePlan({"networks/mpc3-paper.json"}, "stroke_mm=2.5:6:0.25", mus);
  const design::Engine engine(p, {});
  int below = 0, above = 0;
  for (size_t v = 0; v < p.variants.size(); ++v) {
    const double stroke = p.variants[v][0];
    const design::VariantResult r = engine.Evaluate(v);
    INFO("stroke " << stroke);
    if (stroke > need + 0.05) {
      CHECK(r.Pass());
      ++above;
    } else if (stroke < need - 0.05) {
      CHECK_FALSE(r.Pass());
      REQUIRE(r.Limit());
      CHECK(r.Limit()->check == "stroke");
      if (stroke > need - 1) {
        // Just short of it, the robot gets into a bend before the stroke runs out there.
        CHECK(r.Limit()->type == "elbow");
        CHECK(r.inputs[0].reach_mm > 500);
      }
      ++below;
    }
  }
  CHECK(below >= 3);
  CHECK(above >= 3);
  // MPC-III's own stroke passes with the base robot's margin.
  const design::Plan own = StrokePlan({"networks/mpc3-paper.json"}, "stroke_mm=16:16:1", mus);
  CHECK(design::Engine(own, {}).Evaluate(0).Pass());
}

TEST_CASE("The body size that fits NPS 8 and NPS 12 lies between the bore and the bore plus stroke",
          "[design]") {
  // Closed form bounds: the modules reach the wall when free radius >= bore radius and enter
  // when free radius - stroke <= bore radius; the sweep's passing range lies within, its ends
  // limited by fit (or stroke in a bend at the upper end).
  for (const char* net : {"networks/too-small-nps8.json", "networks/too-big-nps12.json"}) {
    INFO(net);
    study::Study s(SourcePath(net), robot::DefaultRobot());
    double r_min = 1e300, r_max = 0;
    for (const auto& j : s.route().joints()) {
      r_min = std::min(r_min, j.bore_radius);
      r_max = std::max(r_max, j.bore_radius);
    }
    const design::Plan p = StrokePlan({net}, "free_radius_mm=95:180:2.5", {0, 60});
    const design::Engine engine(p, {});
    std::vector<double> pass;
    for (size_t v = 0; v < p.variants.size(); ++v) {
      const design::VariantResult r = engine.Evaluate(v);
      const double free = p.variants[v][0];
      if (r.Pass()) {
        pass.push_back(free);
        CHECK(free >= r_max);
        CHECK(free - 16 <= r_min);
      } else if (r.invalid.empty() && (free < r_max - 1e-9 || free - 16 > r_min + 1e-9)) {
        REQUIRE(r.Limit());
        CHECK(r.Limit()->check == "fit");
      }
    }
    REQUIRE(!pass.empty());
    // One range, no holes.
    CHECK(pass.back() - pass.front() == Approx(2.5 * (pass.size() - 1)));
  }
}

TEST_CASE("Shards keep what they finished, drop a cut line, and merge into the whole run",
          "[design]") {
  // In process (the sanitizers run this; tests/design/design_shards_test.sh runs the program).
  const design::Plan plan = StrokePlan({"networks/mpc3-paper.json"}, "stroke_mm=4:16:4", {0});
  const design::Engine engine(plan, {});
  auto json = [&](const design::Plan& p, const std::vector<design::VariantResult>& r) {
    std::ostringstream os;
    {
      JsonWriter w(os);
      design::WriteDesignJson(w, p, r);
    }
    return os.str();
  };
  const std::string whole = json(plan, design::RunAll(plan, engine, 1, {}));
  const auto dir = std::filesystem::temp_directory_path() / "pipeclimb_design_shards";
  std::filesystem::remove_all(dir);
  design::ShardRun a = design::RunShard(plan, engine, {1, 2}, dir.string(), 1, {});
  CHECK(a.variants == 2);  // variants 0 and 2 of 4
  CHECK(a.computed == 2);
  // A kill mid-write leaves a line cut short: dropped, and what was finished is kept.
  { std::ofstream(a.file, std::ios::app) << R"({"variant":1,"values":[8)"; }
  a = design::RunShard(plan, engine, {1, 2}, dir.string(), 1, {});
  CHECK(a.computed == 0);
  CHECK(a.reused == 2);
  design::Plan merged;
  CHECK_THROWS_AS(design::Merge(dir.string(), &merged), InputError);  // shard 2 is missing
  a = design::RunShard(plan, engine, {2, 2}, dir.string(), 2, {});
  CHECK(a.computed == 2);
  const std::vector<design::VariantResult> r = design::Merge(dir.string(), &merged);
  CHECK(json(merged, r) == whole);
  // Another plan into the same files: refused.
  const design::Plan other = StrokePlan({"networks/mpc3-paper.json"}, "stroke_mm=4:16:6", {0});
  CHECK_THROWS_AS(design::RunShard(other, design::Engine(other, {}), {1, 2}, dir.string(), 1, {}),
                  InputError);
  std::filesystem::remove_all(dir);
}
