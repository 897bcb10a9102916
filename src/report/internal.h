// Private to the report: the page of one network (page.cpp), the paper's comparison (paper.cpp).
#pragma once

#include <filesystem>
#include <functional>
#include <kainjow/mustache.hpp>
#include <string>

#include "report/report.h"
#include "study/study.h"

namespace pipeclimb::report::embedded {
std::string_view index_mustache();
std::string_view network_mustache();
std::string_view style_css();
}  // namespace pipeclimb::report::embedded

namespace pipeclimb::report::detail {

/// One row of the index.
struct Row {
  std::string slug, name, file, pipe, fittings, length, traverse, verdict, verdict_class, worst;
  bool thumb = false;
  bool failed = false, invalid = false, internal = false;
};

/// Everything for one network into `dir` (which it creates); returns its index row. Throws
/// OutputError when a file cannot be written; any other failure becomes the row's error.
Row BuildNetwork(const std::string& path, const std::string& slug, const robot::Robot& robot,
                 const ReportOptions& opt, const std::filesystem::path& dir,
                 const std::function<void(const std::string&)>& say);

/// The paper's published numbers beside ours (for the paper's network).
kainjow::mustache::data PaperComparison(study::Study& study);

/// Renders a compiled-in template.
std::string Render(std::string_view tmpl, const kainjow::mustache::data& d);

/// Fixed decimals, "-" when not finite.
std::string F(double v, int decimals);

}  // namespace pipeclimb::report::detail
