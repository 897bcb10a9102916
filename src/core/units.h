// Units and angles: one place for the conversions (degrees at interfaces, radians inside; mm in
// geometry, SI in the dynamics). The forms keep the association of the expressions they replace
// ((deg x pi) / 180), so results do not change in the last bit.
#pragma once

#include <cmath>

namespace pipeclimb::units {

inline constexpr double kPi = M_PI;
/// Standard gravity, m/s^2.
inline constexpr double kGravity = 9.80665;

constexpr double Rad(double deg) { return deg * kPi / 180.0; }
constexpr double Deg(double rad) { return rad * 180.0 / kPi; }
/// Revolutions per minute to radians per second.
constexpr double RadPerS(double rpm) { return rpm * 2 * kPi / 60.0; }
/// Radians per second to revolutions per minute.
constexpr double Rpm(double rad_per_s) { return rad_per_s * 60 / (2 * kPi); }

}  // namespace pipeclimb::units
