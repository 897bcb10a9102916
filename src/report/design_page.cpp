// The page of a design sweep (`design --out DIR`): its summary, the inputs, the feasible-region
// charts and every variant, in the report's style; its data files are the command's outputs.
#include <cmath>
#include <filesystem>

#include "core/files.h"
#include "core/format.h"
#include "design/design.h"
#include "render/render.h"
#include "report/internal.h"
#include "report/report.h"

namespace pipeclimb::report {

void WriteDesignPage(const design::Plan& plan, const std::vector<design::VariantResult>& results,
                     const std::string& dir, const std::string& version) {
  using detail::F;
  using kainjow::mustache::data;
  using kainjow::mustache::list;
  namespace fs = std::filesystem;
  const design::Summary s = design::Summarise(plan, results);
  data page;
  std::string axes;
  list fields;
  for (const auto& a : plan.axes) {
    axes += (axes.empty() ? "" : " × ") + design::ShortName(a.field) + " " +
            format::Sig(a.from, 10) + "–" + format::Sig(a.to, 10);
    fields.push_back(a.field);
  }
  page.set("axes", axes);
  page.set("fields", fields);
  page.set("variants", std::to_string(s.variants));
  page.set("kind",
           plan.samples ? "a Latin hypercube, seed " + std::to_string(plan.seed) : "a grid");
  page.set("robot", plan.robot_name);
  page.set("input_count", std::to_string(plan.inputs.size()));
  page.set("rolls", std::to_string(plan.mus.size()) + " rolls (" +
                        format::Sig(plan.mus.front(), 6) + "° to " +
                        format::Sig(plan.mus.back(), 6) + "°)");
  page.set("step", format::Sig(plan.step_mm, 6));
  page.set("version", version);
  page.set("banner_class", s.feasible ? "pass" : "fail");
  page.set(
      "banner",
      std::to_string(s.feasible) + " of " + std::to_string(s.variants) + " variants (" +
          F(100 * s.fraction, 1) + " %) pass every input at some roll" +
          (s.variants > s.valid ? "; " + std::to_string(s.variants - s.valid) + " make no robot"
                                : ""));
  std::string robust = "No variant passes every input.";
  if (s.most_robust) {
    const design::VariantResult& r = results[*s.most_robust];
    robust = "Most robust: variant " + std::to_string(r.index) + " (";
    for (size_t a = 0; a < plan.axes.size(); ++a)
      robust += (a ? ", " : "") + design::ShortName(plan.axes[a].field) + " " +
                format::Sig(r.values[a], 10);
    robust += "), smallest margin " + F(r.Margin(), 3) + " of its scale";
    if (const auto l = r.Limit()) robust += " (" + design::Describe(plan, *l) + ")";
    robust += ".";
  }
  page.set("robust", robust);
  list inputs;
  for (size_t i = 0; i < plan.inputs.size(); ++i) {
    int passing = 0;
    for (const auto& r : results) passing += i < r.inputs.size() && r.inputs[i].passes();
    data d;
    d.set("file", plan.inputs[i]);
    d.set("sha", plan.sha256[i]);
    d.set("passing", std::to_string(passing));
    inputs.push_back(d);
  }
  page.set("inputs", inputs);
  list charts;
  for (const auto& f : render::WriteDesignCharts(plan, results, dir)) charts.push_back(f);
  page.set("charts", charts);
  list rows;
  for (const auto& r : results) {
    data d;
    d.set("index", std::to_string(r.index));
    list values;
    for (double v : r.values) values.push_back(format::Sig(v, 6));
    d.set("values", values);
    d.set("verdict", r.Pass() ? "PASS" : r.invalid.empty() ? "FAIL" : "NO ROBOT");
    d.set("class", r.Pass() ? "pass" : r.invalid.empty() ? "fail" : "error");
    d.set("passes", std::to_string(r.Passes()) + "/" + std::to_string(plan.inputs.size()));
    d.set("band", r.invalid.empty() ? F(r.BandDeg(), 1) : "-");
    d.set("margin", r.Pass() ? F(r.Margin(), 3) : "-");
    d.set("limit", design::LimitText(plan, r));
    rows.push_back(d);
  }
  page.set("rows", rows);
  files::WriteFileAtomic((fs::path(dir) / "style.css").string(), embedded::style_css());
  files::WriteFileAtomic((fs::path(dir) / "index.html").string(),
                         detail::Render(embedded::design_mustache(), page));
}

}  // namespace pipeclimb::report
