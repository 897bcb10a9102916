// Shared pieces of the subcommands: exit codes, loading networks, error reporting, output files.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/files.h"
#include "network/route.h"
#include "robot/robot.h"

namespace pipeclimb::cli {

/// Exit codes for every command (SPEC.md §3).
enum ExitCode : int { kOk = 0, kCheckFailed = 1, kInvalidInput = 2, kInternal = 3 };

using pipeclimb::OutputError;

/// Runs `body`, mapping InputError to exit 2, OutputError to 3 and any other exception (running
/// out of memory included) to exit 3 as an internal error, with the message on stderr; then checks
/// that everything written to standard output got there (else exit 3).
int Guarded(const std::function<int()>& body);

/// Loads, validates and builds the route of a network file (throws InputError).
network::Route LoadRoute(const std::string& path);

/// The built-in MPC-III, or the robot file given with --robot (throws InputError).
robot::Robot LoadRobotOption(const std::string& path);

/// Throws InputError (naming the file) when the route is shorter than the robot.
void CheckRouteFitsRobot(const network::Route& route, const robot::Robot& robot);

/// Orientations from --mu ("0,30,60", "all") and --sweep STEP_DEG (0 = not given).
std::vector<double> ParseMuOption(const std::string& mu, double sweep_deg);

/// Checks single-file outputs and folders before any work (files::CheckOutputFiles).
using files::CheckOutputFiles;
using files::WriteFileAtomic;

/// Throws OutputError (with the reason) when a write to standard output has failed: long outputs
/// call it as they go, so a full disk or a closed pipe stops the run early.
void CheckStdout();

/// Writes JSON to standard output (invalid UTF-8 in strings replaced, never an error).
void PrintJson(const nlohmann::json& j);

/// Throws InputError when `count` exceeds `limit`: `what` says what was counted, `fix` what to
/// change ("a larger --step-mm").
void CheckLimit(double count, double limit, const std::string& option, const std::string& what,
                const std::string& fix);

/// Fixed-width text table with a header row.
class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void Add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  void Print(std::ostream& os) const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

std::string Fixed(double v, int decimals);
std::string VecStr(const network::Vec3& v, int decimals);
nlohmann::json VecJson(const network::Vec3& v, int decimals);
/// Rounds to `decimals` places (for stable JSON output).
double Round(double v, int decimals);

}  // namespace pipeclimb::cli
