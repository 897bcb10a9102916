// Sequences of poses along the route (docs/model.md §6): the body-centre stations of a
// traverse, and the poses along them, each solved from the body offset of the ones before it.
#pragma once

#include <functional>
#include <vector>

#include "mechanics/suspension.h"

namespace pipeclimb::mechanics {

/// Body-centre stations over the traverse of kinematics::MakeTimeline at `step_mm`, plus every
/// fitting boundary in it. Throws InputError if the route is shorter than the robot.
std::vector<double> Stations(const network::Route& route, const robot::Robot& robot,
                             double step_mm);

struct OrientationEnvelope {
  double mu_deg = 0;
  std::vector<PoseState> poses;
};

/// The continuation guess at s: the body position extrapolated from the last two balanced poses
/// (or the last one; or the centred, untilted body).
BodyDof Extrapolate(const PoseState* last, const PoseState* before, double s);

/// Visits the poses along the stations for one orientation in order, each solved from the body
/// offset of the poses before it; only the last two are kept, so memory does not grow.
void ForEachPose(const PoseSolver& solver, const std::vector<double>& stations, double mu_deg,
                 const std::function<void(const PoseState&)>& visit);

/// Poses along the stations for one orientation, each starting from the last body offset.
OrientationEnvelope ComputeEnvelope(const PoseSolver& solver, const std::vector<double>& stations,
                                    double mu_deg);

}  // namespace pipeclimb::mechanics
