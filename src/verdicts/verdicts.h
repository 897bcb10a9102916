// The passability and clearance verdicts of `check` (docs/model.md §7). For each orientation the
// robot traverses from the start (verdicts/traverse.h) and stops at its first failing pose: its
// reach, the first failure, and the worst place of each check over the part it reached. Over the
// orientations: the worst of each check, the orientations that pass (the pass band, boundaries
// located to 0.1°) and the recommended insertion roll.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "mechanics/poses.h"

namespace pipeclimb::verdicts {

/// The initial spacing of check's search between events, mm. Results do not depend on it: events
/// and every check's extreme are located to kLocateMm.
inline constexpr double kDefaultStepMm = 5;
/// Events, extremes and the first failure are located to this, mm of body-centre arc length.
inline constexpr double kLocateMm = 0.01;
/// Pass-band boundaries are located to this, degrees.
inline constexpr double kBandDeg = 0.1;
/// A warning: a margin under this fraction of its scale (MarginScale).
inline constexpr double kWarnFraction = 0.10;

enum class Status { kPass, kWarn, kFail, kUnreached };
std::string_view ToString(Status s);

/// The checks, in the order they are reported (and, at one pose, the order a failure is named).
enum class CheckKind { kFit, kStroke, kTilt, kContact, kChassis, kTraction, kBranch };
inline constexpr int kCheckCount = 7;
std::string_view ToString(CheckKind c);
std::string_view UnitOf(CheckKind c);

struct Verdict {
  CheckKind check = CheckKind::kFit;
  std::string_view name() const { return ToString(check); }
  Status status = Status::kPass;
  double margin = 0;  ///< how far from failing, in `unit` (negative: failing; inf: not reached)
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
/// The scale a margin is judged against (docs/model.md §7): stroke the stroke c_max,
/// tilt the tilt limit, chassis the clearance the chassis has in the tightest bore the modules
/// reach (rho_free - c_max - chassis circumradius - clearance margin), traction the
/// safety-factored weight. Zero for fit (the bore's place in the modules' range: what it means is
/// judged by stroke and traction), contact and branch (counts, not margins).
double MarginScale(const robot::Robot& robot, CheckKind c);

/// The status of check c with this margin: fail below 0; warn under kWarnFraction of its scale
/// (contact: fewer than one support to spare); else pass. The one rule check and every picture use.
Status StatusOf(const robot::Robot& robot, CheckKind c, double margin);

/// Traction capacity along the pipe of each drive layout, from the normal forces (docs/model.md
/// §4): 3-OOD equal torques: 3 mu min N; cascade (Z = track `z`) 4 min(mu N_Z / 2, mu N_X, mu N_Y);
/// locked or scheduled: each track alone, mu sum N.
struct TractionCapacity {
  double ood3 = 0, cascade = 0, locked = 0;
};
TractionCapacity Capacity(const robot::Robot& robot, const mechanics::PoseState& pose,
                          int cascade_z = 0);
/// What the traction check asks of the 3-OOD at a pose: the safety-factored weight along the
/// climb plus rolling resistance, N.
double TractionNeed(const robot::Robot& robot, const mechanics::PoseState& pose);

/// Every check's margin at one pose and the module it belongs to. Where the body is not held
/// (no equilibrium) only fit, contact (-1) and branch are known; the rest are +inf.
struct PoseMargins {
  std::array<double, kCheckCount> margin{};
  std::array<int, kCheckCount> module{};
  double operator[](CheckKind c) const { return margin[static_cast<int>(c)]; }
  /// The first check (in report order) failing here, if any.
  std::optional<CheckKind> Failure() const;
};
/// `branch_s` is where the route's first turn into a tee branch stops the robot (+inf: none).
PoseMargins Margins(const network::Route& route, const robot::Robot& robot,
                    const mechanics::PoseState& pose, double branch_s);
/// The sentence a planner reads for check c at a pose.
std::string Describe(const network::Route& route, const robot::Robot& robot, CheckKind c,
                     const mechanics::PoseState& pose, const PoseMargins& m);

/// One orientation's traverse, as reported.
struct Orientation {
  double mu_deg = 0;
  Status verdict = Status::kPass;  ///< fail if it stops; warn if a check warns; else pass
  double reach_mm = 0;    ///< body-centre arc length where it stops (the route's end if it passes)
  bool complete = false;  ///< got to the end
  std::optional<Verdict> first_failure;  ///< the check, where, its margin there and why
  /// The body's pose at the first failure, when it is an equilibrium (where the robot stopped:
  /// a survey's drive back starts from it).
  std::optional<mechanics::BodyDof> failure_dof;
  std::vector<Verdict> checks;  ///< worst place of each, over the part reached
  /// The smallest margin over its scale among fit, stroke, tilt, chassis and traction, over the
  /// part reached (what the recommendation maximises).
  double min_normalised = 0;
  /// Every such margin over its scale, ascending: ties of the smallest are broken by the next.
  std::vector<double> normalised;
  int poses = 0;  ///< poses solved for it
};

struct CheckResult {
  double start_s_mm = 0, end_s_mm = 0;    ///< the body centre's traverse
  std::vector<Orientation> orientations;  ///< the ones asked, in order
  std::vector<Verdict> worst;  ///< per check, the worst over the orientations (reached parts)
  /// Intervals of mu that pass, [from, to] degrees; boundaries between asked orientations located
  /// to kBandDeg (the passing end of the final bracket).
  std::vector<std::array<double, 2>> pass_band_deg;
  std::optional<double>
      recommended_mu_deg;  ///< largest smallest normalised margin of those that pass
  std::string mu_zero;     ///< what mu = 0 means on this route
  int poses = 0;           ///< poses solved, band boundaries included
  long evaluations = 0;    ///< balance evaluations of those solves (the work, for benchmarks)
  /// pass: every orientation asked passes; partial: some do; fail: none.
  std::string_view Overall() const;
  /// The orientation that stops soonest (shortest reach; among equal reaches, e.g. all complete,
  /// the smallest normalised margin); null when none was asked.
  const Orientation* Soonest() const;
  bool Failed(bool strict) const;
  int Warnings() const;
};

/// One fitting's verdict at one orientation, from the poses with the body centre in it (a 3-D
/// view's colours and a GLB node's extras).
struct FittingVerdict {
  int index = 0;
  /// fail: the first failure is in it; unreached: it begins beyond the reach; warn: a check warns
  /// at one of its poses; else pass (also when the body centre is never in it: `poses` 0).
  Status status = Status::kPass;
  int poses = 0;
  /// The smallest margin over its scale there (fit, stroke, tilt, chassis, traction), its check,
  /// its margin in the check's unit and where (inf when no pose).
  CheckKind worst_check = CheckKind::kFit;
  double worst_margin = 0, worst_normalised = 0, worst_s_mm = 0;
  bool failure = false;
  std::string failure_message;
};
struct Traversal;
/// `poses`: the traverse's poses within its reach (an envelope of it); the failure from `t`.
std::vector<FittingVerdict> PerFitting(const network::Route& route, const robot::Robot& robot,
                                       const Traversal& t,
                                       const std::vector<mechanics::PoseState>& poses);

/// `step_mm`: the initial spacing of the search (results do not depend on it).
CheckResult Check(const network::Route& route, const robot::Robot& robot,
                  const mechanics::WallModel& wall, const std::vector<double>& mus, double step_mm,
                  int threads = 0);

}  // namespace pipeclimb::verdicts
