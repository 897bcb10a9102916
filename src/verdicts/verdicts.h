// The passability and clearance verdicts of `check` (docs/model.md §7): for each orientation, the
// worst place of each check along the body-centre stations, and over the orientations the worst.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "mechanics/poses.h"

namespace pipeclimb::verdicts {

/// The body-centre station spacing of `check` and of the report's verdicts, mm.
inline constexpr double kDefaultStepMm = 5;

enum class Status { kPass, kWarn, kFail };
std::string_view ToString(Status s);

/// The checks, in the order they are reported.
enum class CheckKind { kFit, kStroke, kTilt, kContact, kChassis, kTraction, kBranch };
inline constexpr int kCheckCount = 7;
std::string_view ToString(CheckKind c);

struct Verdict {
  CheckKind check = CheckKind::kFit;
  std::string_view name() const { return ToString(check); }
  Status status = Status::kPass;
  double margin = 0;  ///< how far from failing, in `unit` (negative: failing)
  std::string unit;
  double mu_deg = 0;
  int module = -1;  ///< 0..2 for A..C, -1 when not a module's
  int index = -1;   ///< route index of the worst place
  std::string type;
  double s_mm = 0;
  std::string message;
};

/// The margins of a pose, the one formula each check and each chart uses (how far from failing;
/// negative: failing). Fit from the bore radius at the body centre, mm.
double FitMargin(const robot::Robot& robot, double bore_radius_mm);
/// The stroke left in one module, mm.
double StrokeMargin(const robot::Robot& robot, const mechanics::ModuleState& m);
/// The tilt left in one module, degrees.
double TiltMargin(const robot::Robot& robot, const mechanics::ModuleState& m);
/// The chassis's clearance beyond the robot's margin, mm.
double ChassisMargin(const robot::Robot& robot, const mechanics::PoseState& p);

/// Traction capacity along the pipe of each drive layout, from the normal forces (docs/model.md
/// §4): 3-OOD equal torques: 3 mu min N; cascade (Z = track `z`) 4 min(mu N_Z / 2, mu N_X, mu N_Y);
/// locked or scheduled: each track alone, mu sum N.
struct TractionCapacity {
  double ood3 = 0, cascade = 0, locked = 0;
};
TractionCapacity Capacity(const robot::Robot& robot, const mechanics::PoseState& pose,
                          int cascade_z = 0);

/// The verdicts of one orientation: the worst place of each.
std::vector<Verdict> Verdicts(const network::Route& route, const robot::Robot& robot,
                              const mechanics::OrientationEnvelope& env);

struct CheckResult {
  std::vector<Verdict> worst;  ///< one per verdict name, the worst over all orientations
  std::vector<std::pair<double, std::vector<Verdict>>> by_orientation;
  bool Failed(bool strict) const;
};

CheckResult Check(const network::Route& route, const robot::Robot& robot,
                  const mechanics::WallModel& wall, const std::vector<double>& mus, double step_mm,
                  int threads = 0);

}  // namespace pipeclimb::verdicts
