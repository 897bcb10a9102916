// The feasible-region charts of a design sweep (docs/formats.md "design"): for each pair of varied
// fields, the variants in the plane of the two, coloured by their smallest margin where they pass
// every input and in the fail colour (paler the more inputs they pass) where not; the boundary
// between the two drawn, each failing cell on it labelled with what limits it; the base robot and
// the most robust variant marked. They draw the sweep's results; nothing here computes physics.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <opencv2/imgproc.hpp>

#include "core/format.h"
#include "core/palette.h"
#include "design/design.h"
#include "render/canvas.h"
#include "render/chart.h"
#include "render/png_write.h"
#include "render/render.h"

namespace pipeclimb::render {
namespace {

namespace fs = std::filesystem;

cv::Scalar Bgr(const std::array<uint8_t, 3>& c) { return cv::Scalar(c[2], c[1], c[0]); }

// A variant's colour: its margin where it passes, else the fail colour mixed with white by the
// share of the inputs it passes (a pale red: most lines pass).
cv::Scalar VariantColor(const design::VariantResult& r) {
  if (r.Pass()) return Bgr(MarginColor(r.Margin()));
  const auto f = palette::VerdictColor("fail");
  const double share = r.inputs.empty() ? 0 : 0.6 * r.Passes() / double(r.inputs.size());
  cv::Scalar c = Bgr(f);
  for (int i = 0; i < 3; ++i) c[i] = c[i] + (255 - c[i]) * share;
  return c;
}

// What limits a failing variant, short: "stroke route[3] elbow" (with the input's name when the
// plan has several).
std::string ShortLimit(const design::Plan& plan, const design::VariantResult& r) {
  if (!r.invalid.empty()) return "no robot";
  const auto l = r.Limit();
  if (!l) {
    for (const auto& in : r.inputs)
      if (!in.error.empty()) return "too short";
    return "";
  }
  std::string s = l->check + " [" + std::to_string(l->index) + "] " + l->type;
  if (plan.inputs.size() > 1 && l->input >= 0)
    s = fs::path(plan.inputs[l->input]).stem().string() + ": " + s;
  return s;
}

struct Point {
  double x, y;
  const design::VariantResult* r;
};

void DrawPlane(const design::Plan& plan, const std::vector<design::VariantResult>& results, int ax,
               int ay, const std::string& path, int W, int H) {
  Canvas cv_(W, H);
  cv::Mat& img = cv_.img;
  const double scale = W / 1000.0;
  const bool grid = plan.samples == 0;
  const design::Axis& A = plan.axes[ax];
  const design::Axis* B = ay >= 0 ? &plan.axes[ay] : nullptr;
  const std::string xname = design::ShortName(A.field),
                    yname = B ? design::ShortName(B->field) : "";
  const std::string title =
      B ? "Feasible region: " + xname + " x " + yname : "Feasible range of " + xname;
  cv_.Text(title, {W / 2, static_cast<int>(30 * scale)}, 22 * scale, cv::Scalar(0, 0, 0), 1);
  const int left = static_cast<int>(100 * scale), right = W - static_cast<int>(30 * scale);
  const int top = static_cast<int>(56 * scale);
  const int bottom = B ? H - static_cast<int>(140 * scale) : top + static_cast<int>(90 * scale);
  // The cells: one per grid value (pair), holding every variant with those two values (the
  // other axes vary within); a hypercube's variants are points.
  const std::vector<double> xs = grid ? A.values : std::vector<double>{};
  const std::vector<double> ys = grid && B ? B->values : std::vector<double>{0.0};
  const double x0 = A.from, x1 = A.to > A.from ? A.to : A.from + 1;
  const double y0 = B ? B->from : 0, y1 = B ? (B->to > B->from ? B->to : B->from + 1) : 1;
  const double half_x = grid && xs.size() > 1 ? 0.5 * (x1 - x0) / (xs.size() - 1) : 0;
  const double half_y = grid && B && ys.size() > 1 ? 0.5 * (y1 - y0) / (ys.size() - 1) : 0;
  // The plot spans the ranges, half a cell beyond each end for a grid.
  const double px0 = x0 - half_x, px1 = x1 + half_x;
  const double py0 = B ? y0 - half_y : 0, py1 = B ? y1 + half_y : 1;
  auto X = [&](double x) { return left + (x - px0) / (px1 - px0) * (right - left); };
  auto Y = [&](double y) { return bottom - (y - py0) / (py1 - py0) * (bottom - top); };
  cv::rectangle(img, {left, top}, {right, bottom}, cv::Scalar(235, 235, 235), cv::FILLED);
  struct Cell {
    std::vector<const design::VariantResult*> rs;
  };
  std::map<std::pair<size_t, size_t>, Cell> cells;
  std::vector<Point> points;
  for (const auto& r : results) {
    if (grid) {
      const auto i = static_cast<size_t>(std::lround((r.values[ax] - A.from) / A.step));
      const auto j = B ? static_cast<size_t>(std::lround((r.values[ay] - B->from) / B->step)) : 0;
      cells[{i, j}].rs.push_back(&r);
    } else {
      points.push_back({r.values[ax], B ? r.values[ay] : 0.5, &r});
    }
  }
  // A cell's representative: its worst variant (the first failing one, else the one with the
  // smallest margin): a cell is feasible only when all its variants are.
  auto worst = [](const Cell& c) {
    const design::VariantResult* w = nullptr;
    for (const auto* r : c.rs) {
      if (!w) w = r;
      const bool rp = r->Pass(), wp = w->Pass();
      if ((wp && !rp) || (rp && wp && r->Margin() < w->Margin()) ||
          (!rp && !wp && r->Passes() < w->Passes()))
        w = r;
    }
    return w;
  };
  std::vector<cv::Rect> placed;
  auto place_label = [&](const std::string& s, cv::Point at) {
    const double size = 13 * scale;
    const int w = cv_.Width(s, size) + 6, h = static_cast<int>(18 * scale);
    cv::Rect box(std::clamp(at.x - w / 2, left, std::max(left, right - w)),
                 std::clamp(at.y - h / 2, top, std::max(top, bottom - h)), w, h);
    for (const auto& p : placed)
      if ((p & box).area() > 0) return;
    placed.push_back(box);
    cv::rectangle(img, box, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(img, box, cv::Scalar(120, 120, 120), 1);
    cv_.Text(s, {box.x + 3, box.y + h - static_cast<int>(5 * scale)}, size, cv::Scalar(20, 20, 20));
  };
  // Where the boundary's failing side is, with what limits it there.
  std::vector<std::pair<cv::Point, std::string>> labels;
  if (grid) {
    auto rect = [&](size_t i, size_t j) {
      const double cx = A.values[i], cy = B ? B->values[j] : 0.5;
      const int a = static_cast<int>(std::floor(X(cx - half_x))),
                b = static_cast<int>(std::ceil(X(cx + half_x)));
      const int c = B ? static_cast<int>(std::floor(Y(cy + half_y))) : top;
      const int d = B ? static_cast<int>(std::ceil(Y(cy - half_y))) : bottom;
      return cv::Rect(cv::Point(a, c), cv::Point(std::max(a + 1, b), std::max(c + 1, d)));
    };
    for (const auto& [ij, cell] : cells)
      cv::rectangle(img, rect(ij.first, ij.second), VariantColor(*worst(cell)), cv::FILLED);
    // The boundary: a black edge between a feasible cell and an infeasible neighbour, and the
    // infeasible cell labelled with what limits it.
    const int thick = std::max(2, static_cast<int>(3 * scale));
    for (const auto& [ij, cell] : cells) {
      const bool pass = worst(cell)->Pass();
      for (const auto& [di, dj] :
           std::vector<std::pair<int, int>>{{1, 0}, {0, 1}, {-1, 0}, {0, -1}}) {
        const long ni = static_cast<long>(ij.first) + di, nj = static_cast<long>(ij.second) + dj;
        if (ni < 0 || nj < 0) continue;
        auto it = cells.find({static_cast<size_t>(ni), static_cast<size_t>(nj)});
        if (it == cells.end()) continue;
        const bool other = worst(it->second)->Pass();
        if (pass == other) continue;
        const cv::Rect r = rect(ij.first, ij.second);
        if (di == 1)
          cv::line(img, {r.x + r.width, r.y}, {r.x + r.width, r.y + r.height}, cv::Scalar(0, 0, 0),
                   thick);
        if (dj == 1) cv::line(img, {r.x, r.y}, {r.x + r.width, r.y}, cv::Scalar(0, 0, 0), thick);
        if (!pass && (di != 0 || dj != 0))
          labels.push_back(
              {{r.x + r.width / 2, r.y + r.height / 2}, ShortLimit(plan, *worst(cell))});
      }
    }
    // One field: every run of failing values with one limit is labelled at its middle.
    if (!B) {
      std::vector<std::pair<size_t, std::string>> run;
      auto flush = [&] {
        if (run.empty() || run.front().second.empty()) return run.clear();
        const cv::Rect a = rect(run.front().first, 0), b = rect(run.back().first, 0);
        labels.insert(labels.begin(),
                      {{(a.x + b.x + b.width) / 2, (top + bottom) / 2}, run.front().second});
        run.clear();
      };
      for (const auto& [ij, cell] : cells) {
        const design::VariantResult* w = worst(cell);
        const std::string t = w->Pass() ? "" : ShortLimit(plan, *w);
        if (!run.empty() && run.back().second != t) flush();
        run.push_back({ij.first, t});
      }
      flush();
    }
  } else {
    for (const auto& p : points)
      cv::circle(img, {static_cast<int>(X(p.x)), static_cast<int>(Y(p.y))},
                 std::max(3, static_cast<int>(5 * scale)), VariantColor(*p.r), cv::FILLED,
                 cv::LINE_AA);
    // A failing sample with a passing one among its four nearest (each axis in its range) is
    // on the boundary.
    for (const auto& p : points) {
      if (p.r->Pass()) continue;
      std::vector<std::pair<double, const Point*>> near;
      for (const auto& q : points) {
        if (&q == &p) continue;
        const double dx = (q.x - p.x) / (x1 - x0), dy = B ? (q.y - p.y) / (y1 - y0) : 0;
        near.push_back({dx * dx + dy * dy, &q});
      }
      const size_t k = std::min<size_t>(4, near.size());
      std::partial_sort(near.begin(), near.begin() + k, near.end(),
                        [](const auto& a, const auto& b) { return a.first < b.first; });
      bool boundary = false;
      for (size_t i = 0; i < k; ++i) boundary |= near[i].second->r->Pass();
      if (boundary)
        labels.push_back(
            {{static_cast<int>(X(p.x)), static_cast<int>(Y(p.y))}, ShortLimit(plan, *p.r)});
    }
  }
  // Each limit labelled where it first meets the boundary, again where the boundary's limit
  // changes, and again where the last label of its kind is far (a third of the plot) away.
  std::vector<std::pair<cv::Point, std::string>> shown;
  const double far = (right - left) / 3.0;
  for (const auto& [at, s] : labels) {
    if (s.empty()) continue;
    bool near_same = false;
    for (const auto& [p, t] : shown)
      near_same |= t == s && std::hypot(p.x - at.x, p.y - at.y) < far;
    if (near_same) continue;
    place_label(s, at);
    shown.push_back({at, s});
  }
  cv::rectangle(img, {left, top}, {right, bottom}, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  // The base robot's values and the most robust variant, ringed.
  const std::vector<double> base = design::BaseValues(plan);
  auto ring = [&](double x, double y, const cv::Scalar& col, const std::string& what) {
    if (x < px0 || x > px1 || y < py0 || y > py1) return;
    const cv::Point c(static_cast<int>(X(x)), static_cast<int>(Y(y)));
    cv::circle(img, c, static_cast<int>(11 * scale), cv::Scalar(255, 255, 255),
               std::max(3, static_cast<int>(4 * scale)), cv::LINE_AA);
    cv::circle(img, c, static_cast<int>(11 * scale), col, std::max(2, static_cast<int>(2 * scale)),
               cv::LINE_AA);
    // Right of the ring, or left of it where the text would leave the image.
    const int w = cv_.Width(what, 13 * scale), off = static_cast<int>(14 * scale);
    const int tx = c.x + off + w <= W ? c.x + off : c.x - off - w;
    cv_.Text(what, {tx, c.y - static_cast<int>(10 * scale)}, 13 * scale, col);
  };
  std::string base_name = "base: " + plan.robot_name.substr(0, plan.robot_name.find(' '));
  if (const auto m = design::Summarise(plan, results).most_robust) {
    const auto& r = results[*m];
    bool same = true;
    for (size_t a = 0; a < base.size(); ++a) same &= std::abs(r.values[a] - base[a]) < 1e-9;
    if (same)
      base_name += " (the most robust)";
    else
      ring(r.values[ax], B ? r.values[ay] : 0.5, cv::Scalar(120, 40, 0), "most robust");
  }
  ring(base[ax], B ? base[ay] : 0.5, cv::Scalar(0, 0, 0), base_name);
  // Axes: ticks, names.
  const double f_tick = 15 * scale;
  const auto xt = NiceTicks(x0, x1, 7);
  for (double v : xt) {
    const int x = static_cast<int>(X(v));
    cv::line(img, {x, bottom}, {x, bottom + static_cast<int>(6 * scale)}, cv::Scalar(40, 40, 40),
             1);
    cv_.Text(format::Sig(v, 6), {x, bottom + static_cast<int>(24 * scale)}, f_tick,
             cv::Scalar(40, 40, 40), 1);
  }
  cv_.Text(A.field, {(left + right) / 2, bottom + static_cast<int>(48 * scale)}, 17 * scale,
           cv::Scalar(0, 0, 0), 1);
  if (B) {
    for (double v : NiceTicks(y0, y1, 6)) {
      const int y = static_cast<int>(Y(v));
      cv::line(img, {left - static_cast<int>(6 * scale), y}, {left, y}, cv::Scalar(40, 40, 40), 1);
      cv_.Text(format::Sig(v, 6),
               {left - static_cast<int>(9 * scale), y + static_cast<int>(5 * scale)}, f_tick,
               cv::Scalar(40, 40, 40), 2);
    }
    cv_.Text(B->field, {left, top - static_cast<int>(8 * scale)}, 17 * scale, cv::Scalar(0, 0, 0),
             0);
  }
  // The key.
  const int ky = H - static_cast<int>(34 * scale), kh = static_cast<int>(14 * scale);
  int kx = left;
  cv_.Text("passes every input: smallest margin / scale", {kx, ky - static_cast<int>(6 * scale)},
           13 * scale, cv::Scalar(40, 40, 40));
  const int k1 = kx + static_cast<int>(200 * scale);
  for (int x = kx; x < k1; ++x)
    cv::line(img, {x, ky}, {x, ky + kh}, Bgr(MarginColor(kStripFull * (x - kx) / double(k1 - kx))),
             1);
  cv::rectangle(img, {kx, ky}, {k1, ky + kh}, cv::Scalar(60, 60, 60), 1);
  cv_.Text("0", {kx, ky + kh + static_cast<int>(15 * scale)}, 12 * scale, cv::Scalar(40, 40, 40),
           1);
  cv_.Text("0.5+", {k1, ky + kh + static_cast<int>(15 * scale)}, 12 * scale, cv::Scalar(40, 40, 40),
           1);
  kx = k1 + static_cast<int>(40 * scale);
  design::VariantResult none, most;
  none.inputs.resize(1);
  most.inputs.resize(plan.inputs.size() > 1 ? 5 : 1);
  for (size_t i = 0; i + 1 < most.inputs.size(); ++i) most.inputs[i].band_deg = 1;
  for (const auto& [r, what] : std::vector<std::pair<const design::VariantResult*, std::string>>{
           {&none, "fails (no input passes)"}, {&most, "fails some inputs (paler: more pass)"}}) {
    if (r == &most && plan.inputs.size() < 2) continue;
    cv::rectangle(img, {kx, ky}, {kx + kh, ky + kh}, VariantColor(*r), cv::FILLED);
    cv_.Text(what, {kx + kh + static_cast<int>(6 * scale), ky + kh}, 13 * scale,
             cv::Scalar(20, 20, 20));
    kx += kh + cv_.Width(what, 13 * scale) + static_cast<int>(26 * scale);
  }
  cv_.Text(
      "black edge: the boundary between passing and failing; a box: what limits the failing side "
      "there",
      {left, ky - static_cast<int>(26 * scale)}, 13 * scale, cv::Scalar(20, 20, 20));
  WritePngFile(img, path);
}

}  // namespace

std::vector<std::string> WriteDesignCharts(const design::Plan& plan,
                                           const std::vector<design::VariantResult>& results,
                                           const std::string& dir) {
  std::vector<std::string> files;
  fs::create_directory(fs::path(dir) / "charts");
  auto draw = [&](int a, int b) {
    const std::string name = "charts/feasible_" + design::ShortName(plan.axes[a].field) +
                             (b >= 0 ? "_" + design::ShortName(plan.axes[b].field) : "") + ".png";
    DrawPlane(plan, results, a, b, (fs::path(dir) / name).string(), 1000, b >= 0 ? 700 : 330);
    files.push_back(name);
  };
  const int n = static_cast<int>(plan.axes.size());
  if (n == 1) draw(0, -1);
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) draw(a, b);
  return files;
}

}  // namespace pipeclimb::render
