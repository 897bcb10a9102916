// Shared pieces of the subcommands: exit codes, loading networks, error reporting, output files.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "network/route.h"
#include "robot/robot.h"

namespace pipeclimb::cli {

/// Exit codes for every command (SPEC.md §3).
enum ExitCode : int { kOk = 0, kCheckFailed = 1, kInvalidInput = 2, kInternal = 3 };

/// An output that could not be written (exit 3).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws OutputError unless `path`'s folder exists and is writable (checked before any work).
void CheckWritable(const std::string& path, const std::string& option);

/// Runs `body`, mapping InputError to exit 2, OutputError to 3 and any other exception to exit
/// 3 as an internal error, with the message on stderr.
int Guarded(const std::function<int()>& body);

/// Loads, validates and builds the route of a network file (throws InputError).
network::Route LoadRoute(const std::string& path);

/// The built-in MPC-III, or the robot file given with --robot (throws InputError).
robot::Robot LoadRobotOption(const std::string& path);

/// Throws InputError (naming the file) when the route is shorter than the robot.
void CheckRouteFitsRobot(const network::Route& route, const robot::Robot& robot);

/// Orientations from --mu ("0,30,60", "all") and --sweep STEP_DEG (0 = not given).
std::vector<double> ParseMuOption(const std::string& mu, double sweep_deg);

/// Writes `content` to `path` through a fresh temporary file (mkstemp) and a rename: readers see
/// the old file or the whole new one; a symlink at `path` is replaced, never written through.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// Builds a folder with `fill(tmp_dir)` in a fresh sibling (mkdtemp), then swaps it in for
/// `path`: a failure leaves the old folder as it was; a symlink at `path` is replaced.
void ReplaceDirAtomic(const std::string& path, const std::function<void(const std::string&)>& fill);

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
