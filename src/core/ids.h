// Typed ids shared by every layer: the three tracks (modules) A, B, C and a fitting's place on
// the route.
#pragma once

#include <array>
#include <string>

namespace pipeclimb {

/// Track (and module) A, B or C: module A points along the roll reference at mu = 0, B and C
/// follow at +120° and +240°.
enum class Track : int { kA = 0, kB = 1, kC = 2 };
inline constexpr std::array<Track, 3> kTracks = {Track::kA, Track::kB, Track::kC};

/// 'A', 'B' or 'C' for track 0, 1, 2.
constexpr char TrackLetter(int track) { return static_cast<char>('A' + track); }
constexpr char TrackLetter(Track t) { return TrackLetter(static_cast<int>(t)); }
inline std::string TrackName(int track) { return std::string(1, TrackLetter(track)); }

/// A fitting's position in the route (route[i]), distinct from counts and sizes.
struct RouteIndex {
  int value = -1;
  constexpr bool valid() const { return value >= 0; }
  friend constexpr bool operator==(RouteIndex a, RouteIndex b) { return a.value == b.value; }
};

}  // namespace pipeclimb
