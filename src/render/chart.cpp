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
#include "render/canvas.h"
#include "render/png_write.h"

namespace pipeclimb::render {
namespace {

cv::Scalar Bgr(const std::array<uint8_t, 3>& c) { return cv::Scalar(c[2], c[1], c[0]); }

std::string TickLabel(double v, double step) {
  int dec = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  return format::Fixed(std::abs(v) < 0.5 * step * 1e-6 ? 0.0 : v, dec);
}

// The font size at which a text `width` px wide at `size` fits in `room` px (never larger).
double FitSize(int width, double size, double room) {
  return width <= room ? size : std::max(8.0, size * room / width);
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
  const double scale = H / 450.0;
  Canvas canvas(W, H);
  cv::Mat& img = canvas.img;
  cv::Ptr<cv::freetype::FreeType2>& ft = canvas.ft;
  auto text = [&](const std::string& s, cv::Point org, double px, cv::Scalar col, int align = 0) {
    canvas.Text(s, org, px, col, align);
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
  auto yt = NiceTicks(y0, y1, 6), xt = NiceTicks(x0, x1, 7);
  // Font sizes (px at the 450 px design height): readable when a chart is shown at about 540 px
  // wide on a page (12 px ticks) and in print (twice the pixels).
  const double f_title = 22 * scale, f_axis = 18 * scale, f_tick = 17 * scale,
               f_legend = 16 * scale, f_band = 14 * scale;
  auto width_of = [&](const std::string& s, double size) { return canvas.Width(s, size); };
  // The legend sits above the plot, in rows under the title: never over the data.
  const int left = static_cast<int>(92 * scale), right = W - static_cast<int>(24 * scale);
  const int swatch = static_cast<int>(28 * scale), gap = static_cast<int>(22 * scale);
  const int row_h = static_cast<int>(24 * scale);
  struct Item {
    const Series* s;
    int x, row;
  };
  std::vector<Item> items;
  {
    int x = left, row = 0;
    for (const auto& s : spec.series) {
      const int w = swatch + static_cast<int>(6 * scale) + width_of(s.name, f_legend);
      if (x > left && x + w > right) x = left, ++row;
      items.push_back({&s, x, row});
      x += w + gap;
    }
  }
  const int legend_rows = items.empty() ? 0 : items.back().row + 1;
  const int legend_top = static_cast<int>(48 * scale);
  // The fittings' names sit in a row above the plot, outside the data.
  const int band_row = spec.bands.empty() ? 0 : static_cast<int>(20 * scale);
  const int top = legend_top + legend_rows * row_h + band_row + static_cast<int>(10 * scale);
  const int bottom = H - static_cast<int>(70 * scale);
  auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * (right - left); };
  auto py = [&](double y) { return bottom - (y - y0) / (y1 - y0) * (bottom - top); };
  // Bands (fitting spans) in alternating light greys, labelled at the top: the full label where
  // it fits, else the short one, else none.
  for (size_t b = 0; b < spec.bands.size(); ++b) {
    const Band& band = spec.bands[b];
    int a = static_cast<int>(std::clamp(px(band.x0), double(left), double(right)));
    int c = static_cast<int>(std::clamp(px(band.x1), double(left), double(right)));
    if (c <= a) continue;
    cv::rectangle(img, {a, top}, {c, bottom},
                  b % 2 ? cv::Scalar(246, 246, 246) : cv::Scalar(232, 236, 240), cv::FILLED);
    const int room = c - a - static_cast<int>(4 * scale);
    const std::string& label =
        !band.label.empty() && width_of(band.label, f_band) <= room ? band.label : band.short_label;
    if (!label.empty() && width_of(label, f_band) <= room)
      text(label, {(a + c) / 2, top - static_cast<int>(6 * scale)}, f_band, cv::Scalar(90, 90, 90),
           1);
  }
  // Grid and ticks.
  for (double v : yt) {
    int y = static_cast<int>(py(v));
    if (y < top || y > bottom) continue;
    cv::line(img, {left, y}, {right, y}, cv::Scalar(215, 215, 215), 1, cv::LINE_AA);
    text(TickLabel(v, yt.size() > 1 ? yt[1] - yt[0] : 1),
         {left - static_cast<int>(8 * scale), y + static_cast<int>(6 * scale)}, f_tick,
         cv::Scalar(40, 40, 40), 2);
  }
  for (double v : xt) {
    int x = static_cast<int>(px(v));
    if (x < left || x > right) continue;
    cv::line(img, {x, bottom}, {x, bottom + static_cast<int>(6 * scale)}, cv::Scalar(40, 40, 40), 1,
             cv::LINE_AA);
    text(TickLabel(v, xt.size() > 1 ? xt[1] - xt[0] : 1),
         {x, bottom + static_cast<int>(26 * scale)}, f_tick, cv::Scalar(40, 40, 40), 1);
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
  text(spec.title, {W / 2, static_cast<int>(32 * scale)},
       FitSize(width_of(spec.title, f_title), f_title, W - 16 * scale), cv::Scalar(0, 0, 0), 1);
  text(spec.x_label, {(left + right) / 2, H - static_cast<int>(18 * scale)}, f_axis,
       cv::Scalar(0, 0, 0), 1);
  {
    // Vertical y label: draw on a rotated canvas.
    int base = 0;
    cv::Size sz = ft->getTextSize(spec.y_label, static_cast<int>(f_axis), -1, &base);
    cv::Mat lab(sz.height + 8, sz.width + 8, CV_8UC3, cv::Scalar(255, 255, 255));
    ft->putText(lab, spec.y_label, {4, sz.height + 2}, static_cast<int>(f_axis),
                cv::Scalar(0, 0, 0), -1, cv::LINE_AA, true);
    cv::Mat rot;
    cv::rotate(lab, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
    int yy = std::max(0, (top + bottom) / 2 - rot.rows / 2);
    int xx = static_cast<int>(6 * scale);
    if (yy + rot.rows <= H && xx + rot.cols <= W)
      rot.copyTo(img(cv::Rect(xx, yy, rot.cols, rot.rows)));
  }
  for (const Item& it : items) {
    const int base_y = legend_top + it.row * row_h + static_cast<int>(16 * scale);
    const int mid_y = base_y - static_cast<int>(6 * scale);
    for (int x = it.x; x < it.x + swatch; x += it.s->dashed ? 2 * swatch / 5 : swatch) {
      const int x_end = std::min(it.x + swatch, x + (it.s->dashed ? swatch / 5 : swatch));
      cv::line(img, {x, mid_y}, {x_end, mid_y}, Bgr(it.s->rgb), thick, cv::LINE_AA);
    }
    text(it.s->name, {it.x + swatch + static_cast<int>(6 * scale), base_y}, f_legend,
         cv::Scalar(20, 20, 20));
  }
  WritePngFile(img, path);
}

std::array<uint8_t, 3> MarginColor(double v) {
  if (v < 0) return palette::VerdictColor("fail");
  static const cv::Mat lut = [] {
    cv::Mat ramp(1, 256, CV_8UC1), colored;
    for (int i = 0; i < 256; ++i) ramp.at<uint8_t>(0, i) = static_cast<uint8_t>(i);
    cv::applyColorMap(ramp, colored, cv::COLORMAP_CIVIDIS);
    return colored;
  }();
  const int i = static_cast<int>(std::lround(255 * std::clamp(v / kStripFull, 0.0, 1.0)));
  const cv::Vec3b c = lut.at<cv::Vec3b>(0, i);
  return {c[2], c[1], c[0]};
}

std::array<uint8_t, 3> UnreachedColor() { return {200, 200, 200}; }

void WriteStripPng(const StripSpec& spec, const std::string& path) {
  const int W = spec.width, H = spec.height;
  const double scale = H / 230.0;
  Canvas canvas(W, H);
  cv::Mat& img = canvas.img;
  auto width_of = [&](const std::string& s, double size) { return canvas.Width(s, size); };
  auto text = [&](const std::string& s, cv::Point org, double size, cv::Scalar col, int align) {
    canvas.Text(s, org, size, col, align);
  };
  const double f_title = 20 * scale, f_text = 15 * scale;
  const int left = static_cast<int>(24 * scale), right = W - static_cast<int>(24 * scale);
  const int top = static_cast<int>(64 * scale), bottom = static_cast<int>(112 * scale);
  const double x0 = spec.x0, x1 = spec.x1 > spec.x0 ? spec.x1 : spec.x0 + 1;
  auto px = [&](double x) {
    return static_cast<int>(std::lround(left + (x - x0) / (x1 - x0) * (right - left)));
  };
  text(spec.title, {W / 2, static_cast<int>(26 * scale)},
       FitSize(width_of(spec.title, f_title), f_title, W - 16 * scale), cv::Scalar(0, 0, 0), 1);
  // Not reached: grey under everything; then each station's span in its colour.
  cv::rectangle(img, {left, top}, {right, bottom}, Bgr(UnreachedColor()), cv::FILLED);
  for (size_t i = 0; i < spec.x.size(); ++i) {
    const double a = i == 0 ? spec.x[i] : 0.5 * (spec.x[i - 1] + spec.x[i]);
    const double b = i + 1 == spec.x.size() ? spec.x[i] : 0.5 * (spec.x[i] + spec.x[i + 1]);
    cv::rectangle(img, {px(a), top}, {std::max(px(a) + 1, px(b)), bottom},
                  Bgr(MarginColor(spec.v[i])), cv::FILLED);
  }
  // Fittings: their edges as ticks, their names above where they fit; under each, the check
  // that limits its smallest margin.
  for (const Band& band : spec.bands) {
    const int a = std::clamp(px(band.x0), left, right), c = std::clamp(px(band.x1), left, right);
    cv::line(img, {a, top - static_cast<int>(6 * scale)}, {a, bottom}, cv::Scalar(255, 255, 255),
             1);
    const int room = c - a - static_cast<int>(4 * scale);
    const std::string& label = width_of(band.label, f_text) <= room ? band.label : band.short_label;
    if (!label.empty() && width_of(label, f_text) <= room)
      text(label, {(a + c) / 2, top - static_cast<int>(10 * scale)}, f_text, cv::Scalar(70, 70, 70),
           1);
    size_t best = spec.x.size();
    for (size_t i = 0; i < spec.x.size(); ++i)
      if (spec.x[i] >= band.x0 && spec.x[i] <= band.x1 &&
          (best == spec.x.size() || spec.v[i] < spec.v[best]))
        best = i;
    if (best < spec.x.size() && width_of(spec.limit[best], f_text) <= room)
      text(spec.limit[best], {(a + c) / 2, bottom + static_cast<int>(20 * scale)}, f_text,
           cv::Scalar(70, 70, 70), 1);
  }
  cv::rectangle(img, {left, top}, {right, bottom}, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  if (spec.stop_x) {
    const int x = px(*spec.stop_x);
    const cv::Scalar red = Bgr(palette::VerdictColor("fail"));
    cv::line(img, {x, top - static_cast<int>(4 * scale)}, {x, bottom + static_cast<int>(4 * scale)},
             cv::Scalar(0, 0, 0), std::max(2, static_cast<int>(3 * scale)));
    const int w = width_of(spec.stop_label, f_text);
    const int tx = std::clamp(x, left + w / 2, right - w / 2);
    text(spec.stop_label, {tx, bottom + static_cast<int>(42 * scale)}, f_text, red, 1);
  }
  // The key: the colour scale with its ticks, the fail colour and the grey.
  const int ky = H - static_cast<int>(46 * scale), kh = static_cast<int>(14 * scale);
  const int k0 = left + width_of("margin / scale", f_text) + static_cast<int>(10 * scale);
  const int k1 = k0 + static_cast<int>(220 * scale);
  text("margin / scale", {left, ky + kh}, f_text, cv::Scalar(20, 20, 20), 0);
  for (int x = k0; x < k1; ++x)
    cv::line(img, {x, ky}, {x, ky + kh}, Bgr(MarginColor(kStripFull * (x - k0) / double(k1 - k0))),
             1);
  cv::rectangle(img, {k0, ky}, {k1, ky + kh}, cv::Scalar(60, 60, 60), 1);
  for (double t : {0.0, 0.1, 0.25, 0.5}) {
    const int x = k0 + static_cast<int>(t / kStripFull * (k1 - k0));
    cv::line(img, {x, ky + kh}, {x, ky + kh + static_cast<int>(4 * scale)}, cv::Scalar(40, 40, 40),
             1);
    text(t == 0 ? "0" : format::Fixed(t, t == 0.25 ? 2 : 1) + (t == kStripFull ? "+" : ""),
         {x, ky + kh + static_cast<int>(20 * scale)}, 13 * scale, cv::Scalar(40, 40, 40), 1);
  }
  text("under 0.1 warns", {k0, ky - static_cast<int>(6 * scale)}, 13 * scale,
       cv::Scalar(70, 70, 70), 0);
  int x = k1 + static_cast<int>(30 * scale);
  for (const auto& [rgb, what] : std::vector<std::pair<std::array<uint8_t, 3>, std::string>>{
           {MarginColor(-1), "fails (< 0)"}, {UnreachedColor(), "not reached"}}) {
    cv::rectangle(img, {x, ky}, {x + kh, ky + kh}, Bgr(rgb), cv::FILLED);
    text(what, {x + kh + static_cast<int>(6 * scale), ky + kh}, f_text, cv::Scalar(20, 20, 20), 0);
    x += kh + width_of(what, f_text) + static_cast<int>(24 * scale);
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
