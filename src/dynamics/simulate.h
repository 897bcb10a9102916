// The load-driven simulation (docs/model.md §5): body along s, output shafts through the drive
// layout's constraint, regularised Coulomb traction with normal forces from the suspension model,
// gravity and rolling resistance; backward Euler with Newton (the output modes are stiff).
// SI units inside; the results carry their units in their names.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "dynamics/bends.h"
#include "dynamics/drive.h"
#include "mechanics/wall.h"
#include "network/route.h"
#include "robot/robot.h"

namespace pipeclimb::dynamics {

struct SimOptions {
  Layout layout = Layout::k3ood;
  int cascade_z = 0;         ///< cascade: the track on the first differential's own output
  double design_mu_deg = 0;  ///< scheduled: the orientation its speeds were computed for
  double dt_s = 0.01;
  double station_step_mm = 5;    ///< spacing of the suspension poses the normal forces come from
  double time_limit_factor = 4;  ///< stop (stalled) after this many times the kinematic time
  bool record = true;
  /// Where the verdicts stop the robot (check's reach for this orientation, docs/model.md §7):
  /// the simulation ends there, and `stop_reason` (the failing check) says why. +inf: nowhere.
  double stop_s_mm = std::numeric_limits<double>::infinity();
  std::string stop_reason;
  /// The motor: a speed source at the robot's input_rpm (default), or the DC motor line
  /// tau = stall (1 - omega / no_load) with the motor's inertia (not for `scheduled`).
  bool dc_motor = false;
};

struct Sample {
  double t_s = 0, s_mm = 0, v_mm_s = 0;
  std::array<double, 3> u_mm_s{}, g_mm_s{}, slip_mm_s{}, force_n{}, normal_n{};
  std::array<double, 3> compression_mm{};  ///< each module's mean linkage compression
  double motor_torque_nm = 0, motor_power_w = 0, motor_rpm = 0;
  double spring_force_n = 0;  ///< the wall's push-back along the pipe, -dU/ds (docs/model.md §5)
};

struct Energy {
  /// The motor's net work (driving - fed_back), and the outputs' (what the gear train passes on).
  double motor_j = 0, output_j = 0;
  /// The motor's work while it drives, and the energy the outputs feed back into it (>= 0; none
  /// through a self-locking worm, where the motor works to let the load move), and the gear
  /// train's loss (docs/model.md §5).
  double motor_driving_j = 0, motor_fed_back_j = 0, gear_loss_j = 0;
  double potential_j = 0, kinetic_j = 0, slip_j = 0, rolling_j = 0;
  /// The suspension springs' energy gained, U(end) - U(start) from the poses (docs/model.md §5).
  double spring_j = 0;
  /// The work the robot did against the wall's push-back -dU/ds along the way (the equation of
  /// motion's term, integrated as the integrator steps): equals spring_j to the step's accuracy.
  double spring_work_j = 0;
  /// Multibody engine only (the reduced model is quasi-static across the pipe): the linkage
  /// dampers' loss, and the work the wall's normal forces take into the compliant contacts.
  double damping_j = 0, contact_j = 0;
  double BalanceError() const;  ///< (motor - gear loss - the others) / motor
};

struct SimSummary {
  bool completed = false;       ///< reached the end of the traverse
  bool stopped = false;         ///< ended where a verdict stops the robot (SimOptions::stop_s_mm)
  bool stalled = false;         ///< ran out of time before either (the drive could not push on)
  double stop_s_mm = 0;         ///< where it ended: the body centre's arc length
  std::string stop_reason;      ///< the failing check when stopped
  double traverse_time_s = 0;   ///< time to the end (or the time limit)
  double kinematic_time_s = 0;  ///< the no-slip 3-OOD time of kinematics::MakeTimeline
  double distance_mm = 0;       ///< body-centre travel
  Energy energy;
  std::array<double, 3> rms_slip_mm_s{}, max_slip_mm_s{};
  double lost_mm = 0;  ///< integral of the mean slip: how far the tracks ran ahead of the body
  double climb_margin =
      0;  ///< least (traction capacity of the layout) / (weight along the pipe + rolling) in climbs
  long steps = 0;  ///< integrator steps taken
  /// Multibody: steps on which the exact (Dantzig) constraint solver failed and Bullet's
  /// iterative one stood in (docs/model.md §9); 0 for the reduced model.
  long solver_fallbacks = 0;
  /// Track speeds, compressions and normal forces in each bend (dynamics/bends.h).
  std::vector<BendStat> bends;
};

struct SimResult {
  std::vector<Sample> series;
  SimSummary summary;
};

/// The gear train between the motor and the outputs (docs/model.md §5): adds the work over a
/// step of h seconds in which the outputs take power p_out_w (negative: they drive the train
/// back) to the motor's driving / fed-back work and the train's loss.
void AddTrainWork(const robot::Robot& robot, double p_out_w, double h, Energy* e);

/// Ends a run at time t_s with the body centre at s_mm (either engine): a run that neither
/// completed nor stopped at the verdicts' stop stalled; fills the stop, its reason and the
/// distance from the start.
void CloseRun(const SimOptions& options, double t_s, double s_mm, double start_s_mm,
              SimSummary* summary);

SimResult Simulate(const network::Route& route, const robot::Robot& robot,
                   const mechanics::WallModel& wall, double mu_deg, const SimOptions& options);

}  // namespace pipeclimb::dynamics
