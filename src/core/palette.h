// The colours every picture and page shares (sRGB, 0..255): the tracks (modules A, B, C; the
// Okabe-Ito colour-blind-safe blue, vermilion and bluish green, as templates/style.css --a --b --c)
// and the verdicts (style.css --pass --warn --fail; "not reached" grey).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace pipeclimb::palette {

using Rgb = std::array<uint8_t, 3>;

inline Rgb TrackColor(int i) {
  static constexpr Rgb k[3] = {{0, 114, 178}, {213, 94, 0}, {0, 158, 115}};
  return k[((i % 3) + 3) % 3];
}

/// By the verdict's name: "pass", "warn", "fail", else (not reached, error) grey.
inline Rgb VerdictColor(std::string_view verdict) {
  if (verdict == "pass") return {0x1a, 0x7f, 0x37};
  if (verdict == "warn") return {0x9a, 0x67, 0x00};
  if (verdict == "fail") return {0xcf, 0x22, 0x2e};
  return {0x6e, 0x77, 0x81};
}

}  // namespace pipeclimb::palette
