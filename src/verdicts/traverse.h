// One orientation's traverse (docs/model.md §7): the robot moves from the start and stops at its
// first failing pose. Stations are events, not samples: fitting boundaries, tee-opening edges and
// the first branch turn as each probe (roller, chassis station, body centre) meets them; a stretch
// where the pose cannot change (a straight of constant bore, or a horizontal bend, with every
// probe inside it) has one pose; between events the search starts at `step_mm` and locates each
// change of contact, the first failure and every check's extreme to kLocateMm.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "verdicts/verdicts.h"

namespace pipeclimb::verdicts {

struct ContactEvent {
  double s_mm = 0;
  int module = 0;    ///< 0..2, -1: the body
  std::string what;  ///< "roller 2 leaves the wall", "front linkage on its stop", ...
};

struct Traversal {
  double mu_deg = 0;
  double start_s = 0, end_s = 0;
  bool complete = false;
  double reach_s = 0;  ///< where it stops (end_s when complete)
  /// The worst pose of each check over the reached part (none: no pose reached).
  struct Worst {
    double margin = 0;
    std::optional<mechanics::PoseState> pose;
    PoseMargins margins;
  };
  std::array<Worst, kCheckCount> worst;
  /// The first failing pose, its margins and the check named.
  std::optional<mechanics::PoseState> failure_pose;
  PoseMargins failure_margins;
  CheckKind failure = CheckKind::kFit;
  std::vector<ContactEvent> events;  ///< changes of contact, located
  int poses = 0;                     ///< poses solved
};

/// Where the route's first turn into a tee branch stops the robot: the body centre when the
/// robot's front reaches the turn (+inf: no such turn); only turns it meets from `from_s` on.
double BranchStop(const network::Route& route, const robot::Robot& robot, double from_s = -1e300);

/// The traverse of one orientation. `reuse_sections`: a section (the stretch between two
/// constant ones) that the robot meets as it met an earlier one, in the same state, is taken
/// from that one (docs/model.md §7); false solves every section (the tests' reference).
/// `from_s`: the body centre starts there instead of at the route's start (a robot driven back
/// from where it stopped; the first pose is searched for widely when the nearby one does not hold).
/// `first_guess`: the first pose's guess (the pose the robot is in there), else the centred one.
Traversal Traverse(const network::Route& route, const robot::Robot& robot,
                   const mechanics::PoseSolver& solver, double mu_deg, double step_mm,
                   bool reuse_sections = true, double from_s = -1e300,
                   const mechanics::BodyDof* first_guess = nullptr);

/// One traverse as check reports it: reach, first failure, each check's worst place and status.
Orientation Summarise(const network::Route& route, const robot::Robot& robot, const Traversal& t);

/// The route's mirror symmetry (docs/model.md §7): when the centre line, every bend, tee branch
/// and eccentric reducer's offset and gravity lie in one plane (a vertical one), and the wall is
/// the analytic one, the robot at roll mu and at roll 2 beta - mu (beta: the plane's angle from
/// e1 in the route frame, the same all along a planar route) are mirror images: the same margins,
/// the poses reflected, modules B and C exchanged (for mu = 0). Returns 2 beta in [0, 360)
/// degrees (the reflection across the pipe), or nothing when the route has no such plane.
std::optional<double> MirrorSum(const network::Route& route, const robot::Robot& robot,
                                const mechanics::WallModel& wall);

/// The roll that mirrors mu (in [0, 120)), given MirrorSum's value.
double MirrorRoll(double mirror_sum_deg, double mu_deg);

/// The traverse at roll MirrorRoll(sum, t.mu_deg), from t's by reflection: each reported pose is
/// the reflected one, solved again at its reflected position (its residuals recomputed there), its
/// margins recomputed; events carry the mirrored module.
Traversal MirroredTraversal(const Traversal& t, double mirror_sum_deg,
                            const mechanics::PoseSolver& solver);

/// The stations of an envelope of this traverse: the display stations within its reach (before
/// the first failure), its located changes of contact and each check's located extreme, sorted.
std::vector<double> ReachedStations(const Traversal& t, const std::vector<double>& display);

}  // namespace pipeclimb::verdicts
