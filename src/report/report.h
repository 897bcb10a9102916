// The batch HTML report (docs/formats.md, "The report"): index.html with one row per network and
// a page per network, from the Mustache templates in templates/ (compiled in). Every result comes
// from a study and every data file is written by the records' writers with the CLI's defaults, so
// each file equals the output of the command docs/formats.md names for it.
#pragma once

#include <string>
#include <vector>

#include "robot/robot.h"

namespace pipeclimb::design {
struct Plan;
struct VariantResult;
}  // namespace pipeclimb::design

namespace pipeclimb::report {

struct ReportOptions {
  std::vector<std::string> networks;
  std::string out_dir;
  int jobs = 2;
  std::vector<double> mus = {0, 30, 60};  ///< the orientations of the speed tables
  double render_mu_deg = 30;              ///< of the pictures, the simulations and the envelope
  int frames = 12;
  double video_seconds = 10;  ///< the longest video (render::PlanVideo)
  std::string version;
  /// Also report.pdf: the pages printed by headless Chromium after a cover page (date, version,
  /// the inputs' SHA-256), joined by pdfunite (docs/formats.md, "The report").
  bool pdf = false;
};

struct ReportResult {
  int networks = 0;
  int failed_verdicts = 0;  ///< networks whose check failed
  int invalid = 0;          ///< networks whose input was invalid (an error row and page)
  int internal = 0;         ///< networks that failed inside pipeclimb (an error row and page)
};

/// Writes the report into `options.out_dir` under files::OutputDir's rule (checked first: an
/// InputError touches nothing). Progress goes to `progress` (one line per network and stage) when
/// given. A network that cannot be read, or fails inside, gets an error row and page; an output
/// that cannot be written (OutputError) stops the report and leaves the old folder as it was.
ReportResult WriteReport(const robot::Robot& robot, const ReportOptions& options,
                         void (*progress)(const std::string&) = nullptr);

/// A folder name for a network file that cannot leave --out: [a-z0-9_-] only.
std::string Slug(const std::string& path);

/// A design sweep's page into `dir` (docs/formats.md "design"): index.html and style.css, with
/// the feasible-region charts (render::WriteDesignCharts). Throws OutputError.
void WriteDesignPage(const design::Plan& plan, const std::vector<design::VariantResult>& results,
                     const std::string& dir, const std::string& version);

}  // namespace pipeclimb::report
