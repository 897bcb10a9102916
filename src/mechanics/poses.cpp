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

namespace {
// Continuation: the pose at s starts from the body offset extrapolated from the last two.
PoseState SolveNext(const PoseSolver& solver, double s, double mu_deg, const PoseState* last,
                    const PoseState* before) {
  double g1 = 0, g2 = 0;
  if (last && before && last->balanced && before->balanced && last->s > before->s) {
    double w = (s - last->s) / (last->s - before->s);
    g1 = last->delta_e1 + w * (last->delta_e1 - before->delta_e1);
    g2 = last->delta_e2 + w * (last->delta_e2 - before->delta_e2);
  } else if (last && last->balanced) {
    g1 = last->delta_e1;
    g2 = last->delta_e2;
  }
  return solver.Solve(s, mu_deg, g1, g2);
}
}  // namespace

void ForEachPose(const PoseSolver& solver, const std::vector<double>& stations, double mu_deg,
                 const std::function<void(const PoseState&)>& visit) {
  PoseState last, before;
  size_t n = 0;
  for (double s : stations) {
    PoseState p =
        SolveNext(solver, s, mu_deg, n >= 1 ? &last : nullptr, n >= 2 ? &before : nullptr);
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
