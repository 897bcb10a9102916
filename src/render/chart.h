// Charts as PNG (OpenCV): axes with ticks and units, title, legend, several series, shaded
// bands (fitting spans, envelopes), anti-aliased DejaVu text through cv::freetype, and a
// colour-blind-safe palette (Okabe-Ito) in which tracks A, B, C always have the same colours.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/palette.h"

namespace pipeclimb::render {

/// RGB of track A, B, C (Okabe-Ito blue, vermillion, bluish green) and of neutral series.
using palette::TrackColor;  // the tracks' colours (core/palette.h)
std::array<uint8_t, 3> NeutralColor(int k);

struct Series {
  std::string name;
  std::vector<double> x, y;
  std::array<uint8_t, 3> rgb{0, 0, 0};
  bool dashed = false;
  /// Optional lower edge: fills between it and y (an envelope band) in a light tint.
  std::vector<double> y_low;
};

struct Band {
  double x0 = 0, x1 = 0;
  std::string label;        ///< drawn at the top of the band where it fits
  std::string short_label;  ///< drawn instead where the label does not fit (e.g. the index)
};

struct ChartSpec {
  std::string title;
  std::string x_label;  ///< with its unit, e.g. "time (s)"
  std::string y_label;
  std::vector<Series> series;
  std::vector<Band> bands;
  std::optional<std::pair<double, double>> y_range;
  int width = 800, height = 450;
};

/// Draws and writes the chart (PNG through a temporary file). Throws std::runtime_error if the
/// font or the file cannot be used.
void WriteChartPng(const ChartSpec& spec, const std::string& path);

/// A strip along the route coloured by the smallest normalised margin (docs/formats.md,
/// "Pictures"): where it fails in the fail colour, where the robot does not get to in grey.
struct StripSpec {
  std::string title;
  std::vector<double> x, v;        ///< the smallest margin over its scale at each station
  std::vector<std::string> limit;  ///< the check that gives it, at each station
  std::vector<Band> bands;         ///< the fittings, labelled above the strip
  double x0 = 0, x1 = 1;           ///< the span drawn (beyond the last station: not reached)
  std::optional<double> stop_x;    ///< where the robot stops, marked
  std::string stop_label;
  int width = 800, height = 230;
};
void WriteStripPng(const StripSpec& spec, const std::string& path);
/// The strip's colour (RGB) for a normalised margin: the fail colour below 0, else cividis over
/// 0..kStripFull (dark: little margin; yellow: half a scale or more to spare).
inline constexpr double kStripFull = 0.5;
std::array<uint8_t, 3> MarginColor(double v);
/// The strip's grey where the robot does not get to.
std::array<uint8_t, 3> UnreachedColor();

/// "Nice" tick values covering [lo, hi] with about `n` intervals (1, 2, 5 x 10^k steps).
std::vector<double> NiceTicks(double lo, double hi, int n);

}  // namespace pipeclimb::render
