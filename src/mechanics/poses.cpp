#include "mechanics/poses.h"

#include <algorithm>
#include <cmath>

#include "kinematics/paths.h"

namespace pipeclimb::mechanics {

std::vector<double> Stations(const network::Route& route, const robot::Robot& robot, double step) {
  const kinematics::Timeline tl = kinematics::MakeTimeline(route, robot);
  const double a = tl.start_s_mm, b = tl.end_s_mm;
  std::vector<double> s;
  const int n = std::max(1, static_cast<int>(std::ceil((b - a) / step - 1e-9)));
  for (int k = 0; k <= n; ++k) s.push_back(std::min(b, a + k * step));
  for (const auto& g : route.fittings())
    for (double x : {g.s0, g.s1})
      if (x > a && x < b) s.push_back(x);
  std::sort(s.begin(), s.end());
  s.erase(
      std::unique(s.begin(), s.end(), [](double x, double y) { return std::abs(x - y) < 1e-9; }),
      s.end());
  return s;
}

BodyDof Extrapolate(const PoseState* last, const PoseState* before, double s) {
  if (last && before && last->balanced && before->balanced && last->s > before->s) {
    // No further ahead than the last spacing: beyond it a straight line is no guess.
    const double w = std::min(1.0, (s - last->s) / (last->s - before->s));
    const BodyDof &p = last->dof, &q = before->dof;
    return {p.delta_e1 + w * (p.delta_e1 - q.delta_e1), p.delta_e2 + w * (p.delta_e2 - q.delta_e2),
            p.tilt_e1 + w * (p.tilt_e1 - q.tilt_e1), p.tilt_e2 + w * (p.tilt_e2 - q.tilt_e2)};
  }
  if (last && last->balanced) return last->dof;
  return {};
}

void ForEachPose(const PoseSolver& solver, const std::vector<double>& stations, double mu_deg,
                 const std::function<void(const PoseState&)>& visit) {
  PoseState last, before;
  SolverWarm warm;
  size_t n = 0;
  for (double s : stations) {
    PoseState p = solver.Solve(
        s, mu_deg, Extrapolate(n >= 1 ? &last : nullptr, n >= 2 ? &before : nullptr, s), &warm);
    visit(p);
    before = std::move(last);
    last = std::move(p);
    ++n;
  }
}

OrientationEnvelope ComputeEnvelope(const PoseSolver& solver, const std::vector<double>& stations,
                                    double mu_deg) {
  OrientationEnvelope env;
  env.mu_deg = mu_deg;
  env.poses.reserve(stations.size());
  ForEachPose(solver, stations, mu_deg, [&](const PoseState& p) { env.poses.push_back(p); });
  return env;
}

}  // namespace pipeclimb::mechanics
