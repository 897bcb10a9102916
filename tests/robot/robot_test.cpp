#include "robot/robot.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>

#include "core/errors.h"
#include "records/records.h"

using namespace pipeclimb;

namespace {
robot::Robot Read(const std::string& text) { return robot::ReadRobot(text, "r.json"); }
InputError ErrorOf(const std::string& text) {
  try {
    Read(text);
  } catch (const InputError& e) {
    return e;
  }
  FAIL("accepted: " << text);
  throw;
}
}  // namespace

TEST_CASE("The built-in MPC-III carries the paper's values and says where each comes from",
          "[robot]") {
  const robot::Robot& r = robot::DefaultRobot();
  CHECK(r.BodySpeedMmS() == Approx(50.265).margin(1e-3));
  CHECK(r.OutputRadPerS() * 60 / (2 * M_PI) == Approx(12));  // 12 rpm (P 8)
  CHECK(r.tilt_limit_deg == Approx(4.574).margin(5e-4));
  CHECK(r.free_radius_mm - 1.25 == Approx(138.0));
  for (const auto& [key, src] : r.sources) {
    INFO(key);
    CHECK((src.rfind("paper", 0) == 0 || src.rfind("assumed", 0) == 0));
  }
  // The assumed values hold the robot in a vertical climb of its own pipe (docs/model.md §7).
  double normal = 3 * 2 * r.spring_rate_n_per_mm * (r.free_radius_mm - 138.0);
  CHECK(r.friction_coefficient * normal > r.traction_safety_factor * r.mass_kg * 9.81);
  // ... and its sag in a horizontal pipe (three springs at 120°: 1.5 k per module) stays inside
  // the preload, so the top module keeps contact.
  double sag = r.mass_kg * 9.81 / (1.5 * 2 * r.spring_rate_n_per_mm);
  CHECK(sag < r.free_radius_mm - 138.0);
}

TEST_CASE("A robot file overrides what it gives and round-trips", "[robot]") {
  robot::Robot r = Read(R"({"format": "pipeclimb-robot/1", "name": "heavy", "mass_kg": 5.5,
                            "drive": {"input_rpm": 90}})");
  CHECK(r.mass_kg == 5.5);
  CHECK(r.input_rpm == 90);
  CHECK(r.sources.at("mass_kg") == "file: r.json");
  CHECK(r.reduction_k == 20);
  std::ostringstream text;
  {
    JsonWriter w(text);
    records::WriteRobotJson(w, r);  // what `robot show` prints
  }
  robot::Robot back = Read(text.str());
  CHECK(back.mass_kg == 5.5);
  CHECK(back.sources.at("mass_kg") == "file: r.json");
  CHECK(back.roller_offsets_mm == r.roller_offsets_mm);
}

TEST_CASE("Bad robot files name the field and the value", "[robot]") {
  auto e = ErrorOf(R"({"format": "pipeclimb-robot/1",
    "mass_kg": -3})");
  CHECK(e.field() == "mass_kg");
  CHECK(e.loc().line == 2);
  CHECK_THAT(e.message(), Catch::Contains("-3") && Catch::Contains("[0.01, 1000]"));
  // Physically meaningful lower bounds: 1e-300 passes "> 0" but not these.
  for (const char* field :
       {R"("mass_kg": 1e-300)", R"("suspension": {"spring_rate_n_per_mm": 1e-300})",
        R"("traction": {"creep_speed_mm_s": 1e-300})",
        R"("inertia": {"output_inertia_kg_m2": 1e-300})"}) {
    e = ErrorOf(std::string(R"({"format": "pipeclimb-robot/1", )") + field + "}");
    CHECK_THAT(e.message(), Catch::Contains("1e-300 is outside the allowed range ["));
  }
  e = ErrorOf(R"({"format": "pipeclimb-robot/1", "drive": {"input_rpm": "fast"}})");
  CHECK(e.field() == "drive.input_rpm");
  e = ErrorOf(R"({"format": "pipeclimb-robot/1", "drive": {"rpm": 100}})");
  CHECK(e.field() == "drive.rpm");
  CHECK_THAT(e.message(), Catch::Contains("unknown field"));
  e = ErrorOf(
      R"({"format": "pipeclimb-robot/1", "geometry": {"roller_offsets_mm": [-75, 0, 90]}})");
  CHECK(e.field() == "geometry.roller_offsets_mm[2]");
  e = ErrorOf(R"({"format": "pipeclimb-robot/1", "geometry": {"stroke_mm": 140}})");
  CHECK(e.field() == "geometry.stroke_mm");
  // Zero is allowed where it means "none", and the message says so.
  CHECK(Read(R"({"format": "pipeclimb-robot/1", "checks": {"clearance_margin_mm": 0}})")
            .clearance_margin_mm == 0);
  e = ErrorOf(R"({"format": "pipeclimb-robot/1", "checks": {"clearance_margin_mm": -1}})");
  CHECK(e.field() == "checks.clearance_margin_mm");
  CHECK_THAT(e.message(), Catch::Contains("[0, 1000]"));
  e = ErrorOf(R"({"format": "pipeclimb-robot/2"})");
  CHECK(e.field() == "format");
}
