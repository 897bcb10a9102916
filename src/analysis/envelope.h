// Module compression envelopes along a route (MODEL.md §6) and the passability verdicts of
// `check` (MODEL.md §7).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "analysis/suspension.h"

namespace pipeclimb::analysis {

/// Body-centre stations over the traverse of kinematics::MakeTimeline at `step_mm`, plus every
/// fitting boundary in it. Throws InputError if the route is shorter than the robot.
std::vector<double> Stations(const network::Route& route, const robot::Robot& robot, double step_mm);

struct OrientationEnvelope {
  double mu_deg = 0;
  std::vector<PoseState> poses;
};

/// Visits the poses along the stations for one orientation in order, each solved from the body
/// offset of the poses before it; only the last two are kept, so memory does not grow.
void ForEachPose(const PoseSolver& solver, const std::vector<double>& stations, double mu_deg,
                 const std::function<void(const PoseState&)>& visit);

/// Poses along the stations for one orientation, each starting from the last body offset.
OrientationEnvelope ComputeEnvelope(const PoseSolver& solver, const std::vector<double>& stations,
                                    double mu_deg);

enum class Status { kPass, kWarn, kFail };
std::string_view ToString(Status s);

struct Verdict {
  std::string name;  ///< fit, stroke, tilt, contact, chassis, traction, branch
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

/// Traction capacity along the pipe of each drive layout, from the normal forces (MODEL.md §4):
/// 3-OOD equal torques: 3 mu min N; cascade (Z = track `z`) 4 min(mu N_Z / 2, mu N_X, mu N_Y);
/// locked or scheduled: each track alone, mu sum N.
struct TractionCapacity {
  double ood3 = 0, cascade = 0, locked = 0;
};
TractionCapacity Capacity(const robot::Robot& robot, const PoseState& pose, int cascade_z = 0);

/// The verdicts of one orientation: the worst place of each.
std::vector<Verdict> Verdicts(const network::Route& route, const robot::Robot& robot,
                              const OrientationEnvelope& env);

struct CheckResult {
  std::vector<Verdict> worst;  ///< one per verdict name, the worst over all orientations
  std::vector<std::pair<double, std::vector<Verdict>>> by_orientation;
  bool Failed(bool strict) const;
};

CheckResult Check(const network::Route& route, const robot::Robot& robot, const WallModel& wall,
                  const std::vector<double>& mus, double step_mm, int threads = 0);

}  // namespace pipeclimb::analysis
