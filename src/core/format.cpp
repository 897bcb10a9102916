#include "core/format.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace pipeclimb::format {

std::string Fixed(double v, int decimals) {
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0;  // no "-0.00"
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[352];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  return std::string(buf, r.ptr);
}

std::string FixedOr(double v, int decimals, const char* none) {
  return std::isfinite(v) ? Fixed(v, decimals) : std::string(none);
}

std::string Sig(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string Vec(const Eigen::Vector3d& v, int decimals) {
  return "(" + Fixed(v.x(), decimals) + ", " + Fixed(v.y(), decimals) + ", " +
         Fixed(v.z(), decimals) + ")";
}

double Round(double v, int decimals) {
  static const double kPow[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12};
  const double f = decimals >= 0 && decimals <= 12 ? kPow[decimals] : std::pow(10.0, decimals);
  const double r = std::round(v * f) / f;
  return r == 0 ? 0.0 : r;
}

}  // namespace pipeclimb::format
