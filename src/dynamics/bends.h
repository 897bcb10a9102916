// Track speeds, compressions and normal forces in the bends of a simulated traverse, measured the
// same way for every engine (docs/model.md §5, "Bends"): the mean track speed over the time the
// body centre is in a bend's core (every roller on the arc), and the compressions and normal
// forces where the body centre passes the bend's middle.
#pragma once

#include <array>
#include <vector>

#include "network/route.h"
#include "robot/robot.h"

namespace pipeclimb::dynamics {

struct BendStat {
  int fitting = 0;       ///< route index of the bend
  double angle_deg = 0;  ///< its turn
  double s0_mm = 0;      ///< the core: body-centre arc lengths with every roller on the arc
  double s1_mm = 0;      ///< (s0 = s1 = the middle when the arc is shorter than a module)
  bool covered = false;  ///< the run passed the whole core
  double time_s = 0;     ///< time the body centre spent in the core
  std::array<double, 3> mean_u_mm_s{};         ///< track speeds A, B, C averaged over that time
  std::array<double, 3> mid_compression_mm{};  ///< each module's mean linkage compression there
  std::array<double, 3> mid_normal_n{};        ///< the wall's push on each module there
};

class BendMeter {
 public:
  BendMeter(const network::Route& route, const robot::Robot& robot);
  /// One step of length dt_s ending at body-centre arc length s_mm with these track speeds,
  /// module compressions (mean of the two linkages) and normal forces.
  void Add(double dt_s, double s_mm, const std::array<double, 3>& u_mm_s,
           const std::array<double, 3>& compression_mm, const std::array<double, 3>& normal_n);
  std::vector<BendStat> Finish() const;

 private:
  struct Acc {
    BendStat stat;
    double mid = 0;
    std::array<double, 3> sum_u{};
    bool have_before = false, have_mid = false;
  };
  std::vector<Acc> acc_;
  double last_s_ = 0;
  std::array<double, 3> last_c_{}, last_n_{};
  bool first_ = true;
};

}  // namespace pipeclimb::dynamics
