// Number formatting, one place for every table, message and CSV: fixed decimals without "-0",
// and significant digits for values a user typed (never hundreds of digits).
#pragma once

#include <Eigen/Core>
#include <string>

namespace pipeclimb::format {

/// `decimals` places (std::to_chars, the same digits as printf "%.*f"); values that round to zero
/// print as 0; "nan", "inf", "-inf" for non-finite values.
std::string Fixed(double v, int decimals);
/// Like Fixed, but `none` for a non-finite value.
std::string FixedOr(double v, int decimals, const char* none);
/// Up to `digits` significant digits (printf "%.*g").
std::string Sig(double v, int digits);
/// "(x, y, z)" with Fixed.
std::string Vec(const Eigen::Vector3d& v, int decimals);
/// Rounded to `decimals` places, with -0 as 0 (for stable JSON output).
double Round(double v, int decimals);

}  // namespace pipeclimb::format
