// One Setup<Verb> per subcommand (each in its own file). Setup registers the subcommand and
// stores the function that runs it in `*run`.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace pipeclimb::survey {
struct Result;
}
namespace pipeclimb::design {
struct Plan;
struct VariantResult;
}  // namespace pipeclimb::design

namespace pipeclimb::cli {

using Runner = std::function<int()>;

void SetupInfo(CLI::App& app, Runner* run);
void SetupExport(CLI::App& app, Runner* run);
void SetupPaths(CLI::App& app, Runner* run);
void SetupRobot(CLI::App& app, Runner* run);
void SetupCheck(CLI::App& app, Runner* run);
void SetupEnvelope(CLI::App& app, Runner* run);
void SetupSimulate(CLI::App& app, Runner* run);
// The two commands that draw (OpenCV, OSMesa: some 250 shared libraries, a third of a second to
// load) live in the program pipeclimb-pictures; pipeclimb forwards them to it, so every other
// command starts in milliseconds (docs/design.md).
inline constexpr const char* kRenderHelp =
    "3-D overview, frames and a video of the traverse (OSMesa, offscreen), and charts (OpenCV)";
inline constexpr const char* kReportHelp =
    "Batch HTML report over networks: index.html and a page per network";
void SetupRender(CLI::App& app, Runner* run);
void SetupReport(CLI::App& app, Runner* run);
/// In pipeclimb: runs pipeclimb-pictures (next to this program) with the same arguments.
/// Returns only on failure (exit code 3, with the reason on stderr).
int RunPictures(int argc, char** argv);
void SetupImport(CLI::App& app, Runner* run);
/// Draws a survey's pictures into a folder and returns the files written (pipeclimb-pictures
/// passes render's; pipeclimb forwards `survey --out`, which draws, to it).
using SurveyPictures =
    std::function<std::vector<std::string>(const survey::Result&, const std::string& dir)>;
void SetupSurvey(CLI::App& app, Runner* run, SurveyPictures pictures = {});
/// Does this `survey` or `design` command line ask for pictures (--out)?
bool OutGiven(int argc, char** argv);
/// Draws a design's charts and page into a folder (pipeclimb-pictures passes them; pipeclimb
/// forwards `design --out` to it).
using DesignPictures = std::function<void(
    const design::Plan&, const std::vector<design::VariantResult>&, const std::string& dir)>;
void SetupDesign(CLI::App& app, Runner* run, DesignPictures pictures = {});

}  // namespace pipeclimb::cli
