// Internal to the verdicts library: the description of a stretch of route that lets a traverse
// reuse a section it has met before (traverse.cpp).
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "network/route.h"

namespace pipeclimb::verdicts::detail {

// What a stretch of route between two constant stretches looks like to the robot, in the route
// frame at its start: every segment any probe can reach (kind, extent, bore, bend, directions),
// gravity, the stations where events fall, where the traverse ends. Two stretches with equal
// descriptions (to rounding) and equal arrival states give the same traverse.
constexpr double kSameStateMm = 1e-4;  // two poses closer than this are one state (below)
struct SectionKey {
  std::vector<double> v;
  bool valid = false;
  bool Matches(const SectionKey& o, size_t geometry) const {
    if (!valid || !o.valid || v.size() != o.v.size()) return false;
    for (size_t i = 0; i < v.size(); ++i) {
      // Geometry to rounding; the arrival pose (the rest: offsets, and tilts times a 100 mm
      // lever) to 1e-4 mm: where nothing resists a direction, poses solved from different
      // guesses differ by up to ~2e-5 mm along it (the least-tilted member is taken to 1e-6 per
      // pass); a hundredth of the records' last digit.
      const double tol = i < geometry ? 1e-9 * (1 + std::abs(v[i])) : kSameStateMm;
      if (!(std::abs(v[i] - o.v[i]) <= tol)) return false;
    }
    return true;
  }
};

SectionKey GeometryKey(const network::Route& route, double s0, double s1, double x_lo, double x_hi,
                       const std::vector<double>& ev, size_t k0, size_t k1, double end_s);

}  // namespace pipeclimb::verdicts::detail
