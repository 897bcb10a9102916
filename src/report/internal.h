// Private to the report: the page of one network (page.cpp), the paper's comparison (paper.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <kainjow/mustache.hpp>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "report/report.h"
#include "study/study.h"

namespace pipeclimb::report::embedded {
std::string_view index_mustache();
std::string_view network_mustache();
std::string_view cover_mustache();   ///< report --pdf's first page
std::string_view design_mustache();  ///< design --out's page
std::string_view style_css();
std::string_view view3d_js();          ///< web/src/view3d.js bundled with three.js
std::string_view three_license_txt();  ///< three.js's MIT licence
}  // namespace pipeclimb::report::embedded

namespace pipeclimb::report::detail {

/// One row of the index.
struct Row {
  std::string slug, name, file, pipe, fittings, length, traverse, verdict, verdict_class, worst;
  bool thumb = false;
  bool failed = false, invalid = false, internal = false;
  // The answer in numbers, for index.json and index.csv (docs/formats.md, "Report index").
  std::string overall;  ///< check's pass / partial / fail, or invalid / error
  std::vector<std::array<double, 2>> pass_band_deg;
  std::optional<double> recommended_mu_deg;
  /// The shortest reach over the orientations, the roll it is at, and the traverse's end.
  double reach_mm = kNaN, reach_mu_deg = kNaN, end_mm = kNaN;
  /// The smallest margin over its scale among the checks' worst places, and where.
  std::string worst_check, worst_unit, worst_type;
  double worst_margin = kNaN, worst_normalised = kNaN, worst_mu_deg = kNaN, worst_s_mm = kNaN;
  int worst_index = -1;
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
};

/// Everything for one network into `dir` (which it creates); returns its index row. Throws
/// OutputError when a file cannot be written; any other failure becomes the row's error.
Row BuildNetwork(const std::string& path, const std::string& slug, const robot::Robot& robot,
                 const ReportOptions& opt, const std::filesystem::path& dir,
                 const std::function<void(const std::string&)>& say);

/// The paper's published numbers beside ours (for the paper's network).
kainjow::mustache::data PaperComparison(study::Study& study);

/// `report --pdf`'s programs (pdf.cpp): Chromium ($PIPECLIMB_CHROMIUM, else `chromium` on PATH)
/// and poppler's pdfunite; empty when not found.
struct PdfTools {
  std::string chromium, pdfunite;
};
PdfTools FindPdfTools();
/// The cover page's facts.
struct PdfCover {
  std::string version, robot, summary;
  std::vector<std::tuple<std::string, std::uintmax_t, std::string>> inputs;  ///< file, bytes, sha
};
/// Prints the cover and `pages` (paths relative to `dir`) with Chromium and joins them into
/// dir/report.pdf. Throws OutputError when a page cannot be printed.
void PrintPdf(const std::filesystem::path& dir, const std::vector<std::string>& pages,
              const PdfCover& cover, const PdfTools& tools);

/// Renders a compiled-in template.
std::string Render(std::string_view tmpl, const kainjow::mustache::data& d);

/// Fixed decimals, "-" when not finite.
std::string F(double v, int decimals);

}  // namespace pipeclimb::report::detail
