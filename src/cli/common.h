// Shared pieces of the subcommands: exit codes, error mapping, loading studies, option values.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/files.h"
#include "core/json_write.h"
#include "robot/robot.h"
#include "study/study.h"

namespace pipeclimb::cli {

/// Exit codes for every command (docs/formats.md, "Exit codes").
enum ExitCode : int { kOk = 0, kCheckFailed = 1, kInvalidInput = 2, kInternal = 3 };

/// Runs `body`, mapping InputError to exit 2, OutputError to 3 and any other exception (running
/// out of memory included) to exit 3 as an internal error, with the message on stderr; then checks
/// that everything written to standard output got there (else exit 3). A PCF option that does not
/// fit the file is reported under its command-line flag.
int Guarded(const std::function<int()>& body);

/// The command-line flag of a PCF import option ("start" -> "--start").
std::string PcfFlag(const std::string& option);

/// The built-in MPC-III, or the robot file given with --robot (throws InputError).
robot::Robot LoadRobotOption(const std::string& path);

/// The options of commands that judge many orientations of many routes (survey, design): --mu
/// (`mu_help` says its default), --sweep, --step-mm, --jobs, --json and --csv.
struct SweepOptions {
  std::string mu;
  double sweep_deg = 0;
  double step_mm = 5;
  int jobs = 0;
  bool json = false, csv = false;
};
void AddSweepOptions(CLI::App* sub, SweepOptions* opt, const std::string& mu_help,
                     const std::string& json_help, const std::string& csv_help);

/// A record in its three encodings (`encode(0)` JSON, 1 CSV, 2 text): prints the one the options
/// ask for; with `out`, also writes STEM.json, STEM.csv and STEM.txt (the same bytes) and what
/// `draw(folder)` adds into the folder, swapped in whole. --json with --csv is an InputError.
void PrintRecord(const SweepOptions& opt, const std::function<std::string(int)>& encode,
                 const files::OutputDir* out, const std::string& stem,
                 const std::function<void(const std::string&)>& draw);

/// --wall and --tolerance-mm: how a study measures the wall.
struct WallOptions {
  std::string wall = "auto";  ///< auto | mesh
  double tolerance_mm = 0.2;
  study::Options ToStudy() const;
};
void AddWallOptions(CLI::App* sub, WallOptions* opt);

/// On stderr, before any result: for a PCF input which route of how many components is analysed
/// and how to choose another; then the input's warnings (each with its file and line).
void NoteInput(const study::Study& study);

/// A study of each network file (all loaded and validated before any work), with the robot; each
/// one's NoteInput printed.
std::vector<std::unique_ptr<study::Study>> LoadStudies(const std::vector<std::string>& paths,
                                                       const robot::Robot& robot,
                                                       const study::Options& options = {});

/// Orientations from --mu ("0,30,60", "all") and --sweep STEP_DEG (0 = not given).
std::vector<double> ParseMuOption(const std::string& mu, double sweep_deg);

/// Throws InputError when `count` exceeds `limit`: `what` says what was counted, `fix` what to
/// change ("a larger --step-mm").
void CheckLimit(double count, double limit, const std::string& option, const std::string& what,
                const std::string& fix);
/// Throws InputError when `orientations` x the body-centre stations at `step_mm` exceed
/// limits::kMaxPoseSolves (counted before any station is made).
void CheckPoseWork(study::Study& study, size_t orientations, double step_mm);

/// Throws OutputError (with the reason) when a write to standard output has failed: long outputs
/// call it as they go, so a full disk or a closed pipe stops the run early.
void CheckStdout();

/// One JSON document per study on standard output (an array for several), and a newline.
void PrintJsonDocs(size_t count, const std::function<void(JsonWriter&, size_t)>& write);

using files::CheckOutputFiles;

}  // namespace pipeclimb::cli
