// The robot: the MPC-III of the paper by default, or a pipeclimb-robot/1 file (docs/model.md §8).
//
// Units are in the field names (mm, kg, N, s, deg, rpm), as in the files. Every parameter records
// where its value came from: "paper: ...", "assumed: ...", or the robot file.
#pragma once

#include <map>
#include <span>
#include <string>
#include <vector>

namespace pipeclimb::robot {

struct Robot {
  std::string name;
  std::string file;  ///< empty for the built-in robot
  // Drive: the 3-OOD (paper).
  double input_rpm = 0;             ///< motor speed at the input U (omega_u)
  double reduction_k = 0;           ///< input to ring gears of the 2-ODs, 1/k (P 1)
  double output_ratio_j = 0;        ///< ring gears of the 2-IDs to the outputs, j (P 3)
  double sprocket_diameter_mm = 0;  ///< driving sprocket, track speed = omega_O x D/2
  /// The gear train from the motor to the outputs (worm and differentials), assumed: the share
  /// of the motor's power that reaches the outputs when it drives them, and of the outputs'
  /// power that reaches the motor when they drive it back (negative: self-locking, the motor must
  /// then drive the worm to let the load move: it supplies that share of the load's power).
  double gear_efficiency_forward = 1, gear_efficiency_back = 1;
  // Geometry (paper unless noted).
  double robot_length_mm = 0;  ///< L_R: body length, the path starts and ends L_R/2 inside
  double module_length_mm = 0;
  std::vector<double> roller_offsets_mm;   ///< contact rollers along the module, from its centre
  std::vector<double> linkage_offsets_mm;  ///< front and rear spring linkages (assumed)
  double free_radius_mm = 0;           ///< radius of the track surface at full extension (rho_free)
  double stroke_mm = 0;                ///< c_max
  double tilt_limit_deg = 0;           ///< phi_max (P 16)
  double chassis_circumradius_mm = 0;  ///< nonagon prism (assumed)
  double chassis_length_mm = 0;
  int chassis_sides = 9;
  // Mass, suspension, traction, inertia (assumed).
  double mass_kg = 0;
  double spring_rate_n_per_mm = 0;  ///< per linkage (two per module)
  double friction_coefficient = 0;  ///< mu_f, track on pipe wall
  double creep_speed_mm_s = 0;      ///< v_c of the regularised Coulomb law (docs/model.md §5)
  double rolling_resistance_coefficient = 0;  ///< rolling resistance / normal force
  double output_inertia_kg_m2 = 0;            ///< each output shaft with its sprocket and track
  // The DC motor line (assumed), used by `simulate --motor dc`.
  double motor_stall_torque_nm = 0;  ///< at the input U
  double motor_no_load_rpm = 0;
  double motor_inertia_kg_m2 = 0;  ///< rotor, worm and the ring gears, at the input U
  // Check thresholds (assumed).
  double clearance_margin_mm = 0;
  double traction_safety_factor = 0;
  /// Source of every parameter by its file key ("drive.input_rpm").
  std::map<std::string, std::string> sources;

  /// Output shaft speed j omega_u / k (P 8), rad/s.
  double OutputRadPerS() const;
  /// Track (and body) speed in a straight: output speed x sprocket radius, mm/s.
  double BodySpeedMmS() const;
};

/// The MPC-III of the paper with our assumed values for what the paper does not give.
const Robot& DefaultRobot();

/// Reads a pipeclimb-robot/1 document (`text`, named `file` in messages): fields it gives
/// override the built-in MPC-III, the rest keep the default (and its source). Throws InputError
/// (file, line, column, field, value, allowed range).
Robot ReadRobot(const std::string& text, const std::string& file);
/// Reads a robot file (limits::kMaxRobotBytes, a regular file).
Robot LoadRobot(const std::string& path);

/// One numeric field of a robot file: its key as the file writes it
/// ("suspension.spring_rate_n_per_mm"; a key without a dot is at the top level), the member, the
/// allowed range [lo, hi] (physically meaningful bounds) and the default's source.
struct NumericField {
  const char* key;
  double Robot::*member;
  double lo, hi;
  const char* source;
};
/// Every numeric field, in the order of the format's documentation.
std::span<const NumericField> NumericFields();

}  // namespace pipeclimb::robot
