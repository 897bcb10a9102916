#include "render/chart.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/freetype.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "core/errors.h"
#include "core/files.h"
#include "core/format.h"
#include "render/png_write.h"

namespace pipeclimb::render {
namespace {

const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

cv::Scalar Bgr(const std::array<uint8_t, 3>& c) { return cv::Scalar(c[2], c[1], c[0]); }

std::string TickLabel(double v, double step) {
  int dec = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  return format::Fixed(std::abs(v) < 0.5 * step * 1e-6 ? 0.0 : v, dec);
}

}  // namespace

std::array<uint8_t, 3> NeutralColor(int k) {
  static const std::array<uint8_t, 3> c[4] = {
      {0, 0, 0}, {230, 159, 0}, {204, 121, 167}, {86, 180, 233}};
  return c[((k % 4) + 4) % 4];
}

std::vector<double> NiceTicks(double lo, double hi, int n) {
  if (!(hi > lo)) hi = lo + 1;
  double raw = (hi - lo) / std::max(1, n);
  double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> t;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
    t.push_back(v);
  return t;
}

void WriteChartPng(const ChartSpec& spec, const std::string& path) {
  const int W = spec.width, H = spec.height;
  const double scale = H / 560.0;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Ptr<cv::freetype::FreeType2> ft = cv::freetype::createFreeType2();
  if (!std::filesystem::exists(kFont))
    throw std::runtime_error(std::string("font not found: ") + kFont);
  ft->loadFontData(kFont, 0);
  auto text = [&](const std::string& s, cv::Point org, double px, cv::Scalar col, int align = 0) {
    int base = 0;
    cv::Size sz = ft->getTextSize(s, static_cast<int>(px), -1, &base);
    if (align == 1) org.x -= sz.width / 2;
    if (align == 2) org.x -= sz.width;
    ft->putText(img, s, org, static_cast<int>(px), col, -1, cv::LINE_AA, true);
    return sz;
  };
  // Data ranges.
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& s : spec.series) {
    for (size_t i = 0; i < s.x.size(); ++i) {
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      if (std::isfinite(s.y[i])) {
        y0 = std::min(y0, s.y[i]);
        y1 = std::max(y1, s.y[i]);
      }
      if (i < s.y_low.size() && std::isfinite(s.y_low[i])) y0 = std::min(y0, s.y_low[i]);
    }
  }
  if (x0 > x1) x0 = 0, x1 = 1;
  if (y0 > y1) y0 = 0, y1 = 1;
  if (spec.y_range) std::tie(y0, y1) = *spec.y_range;
  if (y1 - y0 < 1e-9 * std::max(1.0, std::abs(y1))) y0 -= 0.5, y1 += 0.5;
  const double pad = 0.06 * (y1 - y0);
  if (!spec.y_range) y0 -= pad, y1 += pad;
  auto yt = NiceTicks(y0, y1, 6), xt = NiceTicks(x0, x1, 8);
  // Plot area.
  const int left = static_cast<int>(90 * scale), right = W - static_cast<int>(30 * scale);
  const int top = static_cast<int>(60 * scale), bottom = H - static_cast<int>(75 * scale);
  auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * (right - left); };
  auto py = [&](double y) { return bottom - (y - y0) / (y1 - y0) * (bottom - top); };
  // Bands (fitting spans) in alternating light greys, labelled at the top.
  for (size_t b = 0; b < spec.bands.size(); ++b) {
    const Band& band = spec.bands[b];
    int a = static_cast<int>(std::clamp(px(band.x0), double(left), double(right)));
    int c = static_cast<int>(std::clamp(px(band.x1), double(left), double(right)));
    if (c <= a) continue;
    cv::rectangle(img, {a, top}, {c, bottom},
                  b % 2 ? cv::Scalar(246, 246, 246) : cv::Scalar(232, 236, 240), cv::FILLED);
    if (!band.label.empty() && c - a > 30 * scale)
      text(band.label, {(a + c) / 2, top + static_cast<int>(16 * scale)}, 12 * scale,
           cv::Scalar(90, 90, 90), 1);
  }
  // Grid and ticks.
  for (double v : yt) {
    int y = static_cast<int>(py(v));
    if (y < top || y > bottom) continue;
    cv::line(img, {left, y}, {right, y}, cv::Scalar(215, 215, 215), 1, cv::LINE_AA);
    text(TickLabel(v, yt.size() > 1 ? yt[1] - yt[0] : 1),
         {left - static_cast<int>(8 * scale), y + static_cast<int>(5 * scale)}, 13 * scale,
         cv::Scalar(40, 40, 40), 2);
  }
  for (double v : xt) {
    int x = static_cast<int>(px(v));
    if (x < left || x > right) continue;
    cv::line(img, {x, bottom}, {x, bottom + static_cast<int>(6 * scale)}, cv::Scalar(40, 40, 40), 1,
             cv::LINE_AA);
    text(TickLabel(v, xt.size() > 1 ? xt[1] - xt[0] : 1),
         {x, bottom + static_cast<int>(24 * scale)}, 13 * scale, cv::Scalar(40, 40, 40), 1);
  }
  cv::rectangle(img, {left, top}, {right, bottom}, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  // Envelope fills, then lines.
  for (const auto& s : spec.series) {
    if (s.y_low.size() != s.y.size() || s.y.size() < 2) continue;
    std::vector<cv::Point> poly;
    for (size_t i = 0; i < s.x.size(); ++i)
      poly.emplace_back(static_cast<int>(px(s.x[i])), static_cast<int>(py(s.y[i])));
    for (size_t i = s.x.size(); i-- > 0;)
      poly.emplace_back(static_cast<int>(px(s.x[i])), static_cast<int>(py(s.y_low[i])));
    cv::Mat layer = img.clone();
    cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{poly}, Bgr(s.rgb), cv::LINE_AA);
    cv::addWeighted(layer, 0.22, img, 0.78, 0, img);
  }
  const int thick = std::max(2, static_cast<int>(std::round(2 * scale)));
  for (const auto& s : spec.series) {
    for (size_t i = 1; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i]) || !std::isfinite(s.y[i - 1])) continue;
      if (s.dashed && (i / 6) % 2) continue;
      cv::Point a(static_cast<int>(px(s.x[i - 1])),
                  static_cast<int>(py(std::clamp(s.y[i - 1], y0, y1))));
      cv::Point b(static_cast<int>(px(s.x[i])), static_cast<int>(py(std::clamp(s.y[i], y0, y1))));
      cv::line(img, a, b, Bgr(s.rgb), thick, cv::LINE_AA);
    }
  }
  // Title, axis labels, legend.
  text(spec.title, {W / 2, static_cast<int>(34 * scale)}, 20 * scale, cv::Scalar(0, 0, 0), 1);
  text(spec.x_label, {(left + right) / 2, H - static_cast<int>(22 * scale)}, 15 * scale,
       cv::Scalar(0, 0, 0), 1);
  {
    // Vertical y label: draw on a rotated canvas.
    int base = 0;
    cv::Size sz = ft->getTextSize(spec.y_label, static_cast<int>(15 * scale), -1, &base);
    cv::Mat lab(sz.height + 8, sz.width + 8, CV_8UC3, cv::Scalar(255, 255, 255));
    ft->putText(lab, spec.y_label, {4, sz.height + 2}, static_cast<int>(15 * scale),
                cv::Scalar(0, 0, 0), -1, cv::LINE_AA, true);
    cv::Mat rot;
    cv::rotate(lab, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
    int yy = std::max(0, (top + bottom) / 2 - rot.rows / 2);
    int xx = static_cast<int>(10 * scale);
    if (yy + rot.rows <= H && xx + rot.cols <= W)
      rot.copyTo(img(cv::Rect(xx, yy, rot.cols, rot.rows)));
  }
  int lx = right - static_cast<int>(10 * scale), ly = top + static_cast<int>(34 * scale);
  int maxw = 0;
  for (const auto& s : spec.series) {
    int base = 0;
    maxw = std::max(maxw, ft->getTextSize(s.name, static_cast<int>(13 * scale), -1, &base).width);
  }
  int box_left = lx - maxw - static_cast<int>(40 * scale);
  if (!spec.series.empty()) {
    cv::rectangle(img, {box_left - 6, ly - static_cast<int>(18 * scale)},
                  {lx + 4, ly + static_cast<int>(20 * scale * spec.series.size()) -
                               static_cast<int>(10 * scale)},
                  cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(img, {box_left - 6, ly - static_cast<int>(18 * scale)},
                  {lx + 4, ly + static_cast<int>(20 * scale * spec.series.size()) -
                               static_cast<int>(10 * scale)},
                  cv::Scalar(160, 160, 160), 1);
  }
  for (const auto& s : spec.series) {
    cv::line(img, {box_left, ly - static_cast<int>(5 * scale)},
             {box_left + static_cast<int>(26 * scale), ly - static_cast<int>(5 * scale)},
             Bgr(s.rgb), thick, cv::LINE_AA);
    text(s.name, {box_left + static_cast<int>(32 * scale), ly}, 13 * scale, cv::Scalar(20, 20, 20));
    ly += static_cast<int>(20 * scale);
  }
  WritePngFile(img, path);
}

void WritePngFile(const cv::Mat& img, const std::string& path) {
  std::vector<unsigned char> png;
  bool ok = false;
  try {
    ok = cv::imencode(".png", img, png);
  } catch (const cv::Exception&) {
  }
  if (!ok) throw OutputError("cannot encode " + path + " as PNG");
  files::WriteFileAtomic(path,
                         std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace pipeclimb::render
