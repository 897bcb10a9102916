#include "robot/robot.h"

#include <algorithm>
#include <cmath>

#include "core/files.h"
#include "core/format.h"
#include "core/json_reader.h"
#include "core/limits.h"
#include "core/units.h"

namespace pipeclimb::robot {
namespace {

// The lower bounds are physically meaningful (a 10 g robot, a 0.01 N/mm spring), not just
// "positive": a value of 1e-300 would pass "> 0" and make every result meaningless.
using Field = NumericField;
const Field kFields[] = {
    {"drive.input_rpm", &Robot::input_rpm, 0.1, 10000, "paper: omega_u = 120 rpm at the input U"},
    {"drive.reduction_k", &Robot::reduction_k, 0.01, 1000, "paper: worm gear ratio 1/k = 1/20"},
    {"drive.output_ratio_j", &Robot::output_ratio_j, 0.01, 1000, "paper: j = 2 (2:1)"},
    {"drive.sprocket_diameter_mm", &Robot::sprocket_diameter_mm, 1, 1000, "paper: D_s = 80 mm"},
    {"drive.gear_efficiency_forward", &Robot::gear_efficiency_forward, 0.01, 1,
     "assumed: single-start 20:1 worm, lead angle 4 deg, friction angle 4.6 deg (mu 0.08, "
     "lubricated steel on bronze): tan 4 / tan 8.6 = 0.46, times 0.94 for two bevel "
     "differential stages (0.97 each): 0.43"},
    {"drive.gear_efficiency_back", &Robot::gear_efficiency_back, -1, 1,
     "assumed: the same worm driven back, tan(4 - 4.6) / tan 4 = -0.15 (self-locking), times "
     "0.94: -0.14"},
    {"geometry.robot_length_mm", &Robot::robot_length_mm, 10, 10000, "paper: L_R = 200 mm"},
    {"geometry.module_length_mm", &Robot::module_length_mm, 5, 10000, "paper: 150 mm (P 16)"},
    {"geometry.free_radius_mm", &Robot::free_radius_mm, 5, 5000,
     "paper: contact radius 138.0 mm (Table I) + preload 1.25 mm"},
    {"geometry.stroke_mm", &Robot::stroke_mm, 0.1, 1000, "paper: maximum compression 16 mm"},
    {"geometry.tilt_limit_deg", &Robot::tilt_limit_deg, 0.01, 45,
     "paper: atan(12/150) = 4.574 deg (P 16)"},
    {"geometry.chassis_circumradius_mm", &Robot::chassis_circumradius_mm, 1, 5000,
     "assumed: nonagon chassis inside the modules' fully compressed radius (123.25 mm) with room "
     "for the linkages"},
    {"geometry.chassis_length_mm", &Robot::chassis_length_mm, 1, 10000,
     "assumed: central chassis shorter than the 150 mm modules"},
    {"mass_kg", &Robot::mass_kg, 0.01, 1000,
     "assumed: motor, worm gear, nine differentials, three tracked modules (paper gives none)"},
    {"suspension.spring_rate_n_per_mm", &Robot::spring_rate_n_per_mm, 0.01, 1e5,
     "assumed: stiff enough that the 1.25 mm preload holds the robot in a vertical climb "
     "(3 x 2 x 15 N/mm x 1.25 mm = 112.5 N normal force, 0.6 x 112.5 = 67.5 N > 1.5 x 29.4 N "
     "weight)"},
    {"traction.friction_coefficient", &Robot::friction_coefficient, 0.01, 3,
     "assumed: rubber track on steel pipe, 0.6"},
    {"traction.creep_speed_mm_s", &Robot::creep_speed_mm_s, 0.01, 1000,
     "assumed: 2 mm/s (4 % of the track speed) for the regularised Coulomb law"},
    {"traction.rolling_resistance_coefficient", &Robot::rolling_resistance_coefficient, 0, 1,
     "assumed: 0.02 of the normal force, a rubber track"},
    {"inertia.output_inertia_kg_m2", &Robot::output_inertia_kg_m2, 1e-9, 10,
     "assumed: output shaft, bevel gears, sprocket and track of one module, 2e-5 kg m^2"},
    {"motor.stall_torque_nm", &Robot::motor_stall_torque_nm, 0.0001, 1000,
     "assumed: a geared DC motor with 1.5 N m stall torque at U (about 12x the 0.13 N m the paper "
     "robot needs to climb)"},
    {"motor.no_load_rpm", &Robot::motor_no_load_rpm, 1, 100000,
     "assumed: 130 rpm no-load, so the motor runs near the paper's 120 rpm in a climb"},
    {"motor.inertia_kg_m2", &Robot::motor_inertia_kg_m2, 1e-9, 10,
     "assumed: rotor, worm and ring gears at the input, 1e-5 kg m^2"},
    {"checks.clearance_margin_mm", &Robot::clearance_margin_mm, 0, 1000,
     "assumed: 5 mm between chassis and wall"},
    {"checks.traction_safety_factor", &Robot::traction_safety_factor, 0.1, 100,
     "assumed: traction must exceed 1.5 x the weight component along the pipe"},
};

std::string Fmt(double v) { return format::Sig(v, 10); }

std::pair<std::string, std::string> Split(const char* key) {
  std::string k(key);
  size_t dot = k.find('.');
  if (dot == std::string::npos) return {"", k};
  return {k.substr(0, dot), k.substr(dot + 1)};
}

Robot MakeDefault() {
  Robot r;
  r.name = "MPC-III (Kumar et al.), paper values and pipeclimb's assumptions";
  r.input_rpm = 120;
  r.reduction_k = 20;
  r.output_ratio_j = 2;
  r.sprocket_diameter_mm = 80;
  r.gear_efficiency_forward = 0.43;
  r.gear_efficiency_back = -0.14;
  r.robot_length_mm = 200;
  r.module_length_mm = 150;
  r.roller_offsets_mm = {-75, 0, 75};
  r.linkage_offsets_mm = {-50, 50};
  r.free_radius_mm = 139.25;
  r.stroke_mm = 16;
  r.tilt_limit_deg = units::Deg(std::atan(12.0 / 150.0));
  r.chassis_circumradius_mm = 85;
  r.chassis_length_mm = 120;
  r.chassis_sides = 9;
  r.mass_kg = 3.0;
  r.spring_rate_n_per_mm = 15;
  r.friction_coefficient = 0.6;
  r.creep_speed_mm_s = 2.0;
  r.rolling_resistance_coefficient = 0.02;
  r.output_inertia_kg_m2 = 2e-5;
  r.motor_stall_torque_nm = 1.5;
  r.motor_no_load_rpm = 130;
  r.motor_inertia_kg_m2 = 1e-5;
  r.clearance_margin_mm = 5;
  r.traction_safety_factor = 1.5;
  for (const Field& f : kFields) r.sources[f.key] = f.source;
  r.sources["geometry.roller_offsets_mm"] =
      "paper: three rollers per 150 mm module (MSC Adams model); at -75, 0, +75 mm (docs/model.md "
      "§6)";
  r.sources["geometry.linkage_offsets_mm"] =
      "assumed: front and rear linkages 50 mm either side of the module centre";
  r.sources["geometry.chassis_sides"] = "paper: irregular nonagon chassis";
  return r;
}

}  // namespace

double Robot::OutputRadPerS() const {
  return units::RadPerS(input_rpm) * output_ratio_j / reduction_k;
}
double Robot::BodySpeedMmS() const { return OutputRadPerS() * 0.5 * sprocket_diameter_mm; }

const Robot& DefaultRobot() {
  static const Robot r = MakeDefault();
  return r;
}

std::span<const NumericField> NumericFields() { return kFields; }

Robot ReadRobot(const std::string& text, const std::string& file) {
  const JsonDoc doc = JsonDoc::Parse(text, file);
  JsonReader rd(doc);
  Robot r = DefaultRobot();
  r.file = doc.file();
  const std::string from = "file: " + doc.file();
  rd.Object("", "a pipeclimb-robot/1 object");
  rd.AllowOnly("",
               {"format", "name", "drive", "geometry", "mass_kg", "suspension", "traction",
                "inertia", "motor", "checks", "sources"},
               "a pipeclimb-robot/1 file");
  rd.Require("", "format", "a robot file (\"pipeclimb-robot/1\")");
  if (rd.String("/format") != "pipeclimb-robot/1")
    rd.Fail("/format",
            "\"" + rd.String("/format") + "\" is not supported (allowed: \"pipeclimb-robot/1\")");
  r.name = rd.Has("", "name") ? rd.String("/name") : doc.file();
  const std::map<std::string, std::vector<std::string>> sections = {
      {"drive",
       {"input_rpm", "reduction_k", "output_ratio_j", "sprocket_diameter_mm",
        "gear_efficiency_forward", "gear_efficiency_back"}},
      {"geometry",
       {"robot_length_mm", "module_length_mm", "roller_offsets_mm", "linkage_offsets_mm",
        "free_radius_mm", "stroke_mm", "tilt_limit_deg", "chassis_circumradius_mm",
        "chassis_length_mm", "chassis_sides"}},
      {"suspension", {"spring_rate_n_per_mm"}},
      {"traction", {"friction_coefficient", "creep_speed_mm_s", "rolling_resistance_coefficient"}},
      {"inertia", {"output_inertia_kg_m2"}},
      {"motor", {"stall_torque_nm", "no_load_rpm", "inertia_kg_m2"}},
      {"checks", {"clearance_margin_mm", "traction_safety_factor"}}};
  for (const auto& [sec, keys] : sections) {
    if (!rd.Has("", sec)) continue;
    rd.Object("/" + sec, "an object");
    const nlohmann::json& o = rd.At("/" + sec);
    for (auto it = o.begin(); it != o.end(); ++it)
      if (std::find(keys.begin(), keys.end(), it.key()) == keys.end()) {
        std::string list;
        for (const auto& k : keys) list += (list.empty() ? "" : ", ") + k;
        rd.Fail("/" + sec + "/" + it.key(),
                "unknown field \"" + it.key() + "\" for " + sec + " (allowed: " + list + ")");
      }
  }
  for (const Field& f : kFields) {
    auto [sec, name] = Split(f.key);
    std::string obj = sec.empty() ? "" : "/" + sec;
    if (!rd.Has(obj, name)) continue;
    std::string ptr = obj + "/" + name;
    double v = rd.Number(ptr);
    if (!(v >= f.lo) || v > f.hi)
      rd.Fail(ptr, Fmt(v) + " is outside the allowed range [" + Fmt(f.lo) + ", " + Fmt(f.hi) + "]");
    r.*f.member = v;
    r.sources[f.key] = from;
  }
  auto read_list = [&](const std::string& name, std::vector<double>& out, size_t min_n,
                       size_t max_n) {
    std::string ptr = "/geometry/" + name;
    if (!rd.Has("/geometry", name)) return;
    const nlohmann::json& v = rd.At(ptr);
    if (!v.is_array() || v.size() < min_n || v.size() > max_n)
      rd.Fail(ptr, JsonReader::Shown(v) + " is not a list of " + std::to_string(min_n) +
                       (min_n == max_n ? "" : " to " + std::to_string(max_n)) +
                       " numbers (mm from the module centre)");
    out.clear();
    for (size_t i = 0; i < v.size(); ++i) {
      double x = rd.Number(ptr + "/" + std::to_string(i));
      if (!out.empty() && x <= out.back())
        rd.Fail(
            ptr + "/" + std::to_string(i),
            Fmt(x) + " is not larger than the value before it (allowed: ascending, front to back)");
      out.push_back(x);
    }
    r.sources["geometry." + name] = from;
  };
  read_list("roller_offsets_mm", r.roller_offsets_mm, 1, 16);
  read_list("linkage_offsets_mm", r.linkage_offsets_mm, 2, 2);
  if (rd.Has("/geometry", "chassis_sides")) {
    double n = rd.Number("/geometry/chassis_sides");
    if (n != std::floor(n) || n < 3 || n > 64)
      rd.Fail("/geometry/chassis_sides",
              Fmt(n) + " is not allowed (allowed: a whole number from 3 to 64)");
    r.chassis_sides = static_cast<int>(n);
    r.sources["geometry.chassis_sides"] = from;
  }
  // Consistency between fields.
  const double half = 0.5 * r.module_length_mm;
  for (size_t i = 0; i < r.roller_offsets_mm.size(); ++i)
    if (std::abs(r.roller_offsets_mm[i]) > half + 1e-9)
      rd.Fail("/geometry/roller_offsets_mm/" + std::to_string(i),
              Fmt(r.roller_offsets_mm[i]) + " mm lies outside the module (allowed: within ±" +
                  Fmt(half) + " mm of its centre)");
  for (size_t i = 0; i < 2; ++i)
    if (std::abs(r.linkage_offsets_mm[i]) > half + 1e-9)
      rd.Fail(rd.Has("/geometry", "linkage_offsets_mm")
                  ? "/geometry/linkage_offsets_mm/" + std::to_string(i)
                  : "/geometry/module_length_mm",
              "linkage at " + Fmt(r.linkage_offsets_mm[i]) +
                  " mm lies outside the module (allowed: within ±" + Fmt(half) +
                  " mm of its centre)");
  if (r.stroke_mm >= r.free_radius_mm)
    rd.Fail(rd.Has("/geometry", "stroke_mm") ? "/geometry/stroke_mm" : "/geometry/free_radius_mm",
            "stroke " + Fmt(r.stroke_mm) + " mm is not smaller than the free radius " +
                Fmt(r.free_radius_mm) + " mm");
  if (r.chassis_circumradius_mm >= r.free_radius_mm - r.stroke_mm)
    rd.Fail(rd.Has("/geometry", "chassis_circumradius_mm") ? "/geometry/chassis_circumradius_mm"
                                                           : "/geometry",
            "chassis circumradius " + Fmt(r.chassis_circumradius_mm) +
                " mm reaches the modules' fully compressed radius " +
                Fmt(r.free_radius_mm - r.stroke_mm) + " mm");
  if (r.module_length_mm > r.robot_length_mm)
    rd.Fail(rd.Has("/geometry", "module_length_mm") ? "/geometry/module_length_mm"
                                                    : "/geometry/robot_length_mm",
            "module length " + Fmt(r.module_length_mm) + " mm exceeds the robot length " +
                Fmt(r.robot_length_mm) + " mm");
  if (rd.Has("", "sources")) {
    rd.Object("/sources", "an object of strings");
    const nlohmann::json& s = rd.At("/sources");
    for (auto it = s.begin(); it != s.end(); ++it) {
      std::string ptr = "/sources/" + it.key();
      if (!r.sources.count(it.key())) rd.Fail(ptr, "\"" + it.key() + "\" is not a robot parameter");
      r.sources[it.key()] = rd.String(ptr);
    }
  }
  return r;
}

Robot LoadRobot(const std::string& path) {
  return ReadRobot(files::ReadInputFile(path, "robot file", limits::kMaxRobotBytes), path);
}

}  // namespace pipeclimb::robot
