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
  std::string label;  ///< drawn at the top of the band
};

struct ChartSpec {
  std::string title;
  std::string x_label;  ///< with its unit, e.g. "time (s)"
  std::string y_label;
  std::vector<Series> series;
  std::vector<Band> bands;
  std::optional<std::pair<double, double>> y_range;
  int width = 1000, height = 560;
};

/// Draws and writes the chart (PNG through a temporary file). Throws std::runtime_error if the
/// font or the file cannot be used.
void WriteChartPng(const ChartSpec& spec, const std::string& path);

/// "Nice" tick values covering [lo, hi] with about `n` intervals (1, 2, 5 x 10^k steps).
std::vector<double> NiceTicks(double lo, double hi, int n);

}  // namespace pipeclimb::render
