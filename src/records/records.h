// Records: one versioned schema per result, with its JSON, CSV and text writers in one place
// (docs/formats.md, "Records"). The CLI and the report write every result through these, so a
// report file is byte for byte what the command prints for the same network and options.
//
//   pipeclimb-info/1      info          pipeclimb-paths/1     paths
//   pipeclimb-envelope/1  envelope      pipeclimb-check/1     check
//   pipeclimb-simulate/1  simulate      pipeclimb-robot/1     robot show
//
// JSON goes through JsonWriter (a document per network; several networks make an array); CSV
// has one header row; text is for people.
#pragma once

#include <array>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "core/json_write.h"
#include "dynamics/simulate.h"
#include "kinematics/paths.h"
#include "mechanics/poses.h"
#include "network/route.h"
#include "pcf/pcf.h"
#include "robot/robot.h"
#include "verdicts/traverse.h"
#include "verdicts/verdicts.h"

namespace pipeclimb::records {

// ---- info
// -----------------------------------------------------------------------------------------

void WriteInfoJson(JsonWriter& w, const network::Route& route);
void WriteInfoText(std::ostream& os, const network::Route& route);

// ---- paths
// ----------------------------------------------------------------------------------------

struct Paths {
  const network::Route* route = nullptr;
  std::string robot_name;
  kinematics::Timeline timeline;
  std::vector<kinematics::OrientationPaths> orientations;
  int worst = 0;  ///< index into orientations with the widest speed spread
};
/// The paths of every orientation, and the one with the widest spread of track speeds.
Paths MakePaths(const network::Route& route, const robot::Robot& robot,
                const std::vector<double>& mus);
void WritePathsJson(JsonWriter& w, const Paths& p);
void WritePathsCsvHeader(std::ostream& os);
void WritePathsCsv(std::ostream& os, const Paths& p);
void WritePathsText(std::ostream& os, const Paths& p);

// ---- envelope
// -------------------------------------------------------------------------------------

/// The envelope of one route: per orientation, per fitting and over the route, the range of each
/// module's compression, tilt, contacts and normal force, within the robot's reach.
class Envelope {
 public:
  Envelope(const network::Route& route, double step_mm);
  /// Folds one orientation's poses in (call BeginOrientation first), those within the reach of
  /// its traverse `t`.
  void BeginOrientation(double mu_deg, const verdicts::Traversal& t);
  void Add(const mechanics::PoseState& pose);
  void WriteJson(JsonWriter& w) const;
  void WriteText(std::ostream& os) const;

  struct Range {
    double c_min, c_max, tilt_max = 0, n_max = 0;
    int contacts_min;
    Range();
    void Add(const mechanics::ModuleState& m);
    bool empty() const;
  };

 private:
  struct Orientation {
    double mu_deg = 0;
    double reach_mm = 0;
    bool complete = false;
    std::string stops;  ///< the first failure's check ("" when it gets through)
    std::vector<std::array<Range, 3>> fittings;
    std::array<Range, 3> route;
  };
  const network::Route& route_;
  double step_mm_;
  std::vector<Orientation> orientations_;
};
void WriteEnvelopeCsvHeader(std::ostream& os);
/// One row per module of the pose.
void WriteEnvelopeCsvRow(std::ostream& os, const network::Route& route, double mu_deg,
                         const mechanics::PoseState& pose);

// ---- check
// ----------------------------------------------------------------------------------------

struct CheckRun {
  const network::Route* route = nullptr;
  const verdicts::CheckResult* result = nullptr;
  std::string robot_name;
  size_t orientations = 0;
  double step_mm = 0;
  bool strict = false;
  std::string wall;  ///< "auto" or "mesh"
};
void WriteCheckJson(JsonWriter& w, const CheckRun& c);
/// The keys `pass_band_deg` ([from, to] intervals, 0.01°) and `recommended_mu_deg` (null when
/// none passes), as check's record has them (the report's index uses the same).
void WritePassBandJson(JsonWriter& w, const std::vector<std::array<double, 2>>& band_deg,
                       const std::optional<double>& recommended_mu_deg);
void WriteCheckText(std::ostream& os, const CheckRun& c);
/// "PASS", "PARTIAL (2 warnings)", "FAIL": the text's first word.
std::string CheckHeadline(const CheckRun& c);
/// The answer a planner reads first, one line each: the rolls that pass and where to insert,
/// where the others stop and why, what mu = 0 means. The text and the report print these.
std::vector<std::string> CheckSummary(const CheckRun& c);

// ---- simulate
// -------------------------------------------------------------------------------------

struct Simulation {
  dynamics::Layout layout;
  const dynamics::SimResult* result = nullptr;
  std::string engine = "reduced";  ///< "reduced" or "multibody" (docs/model.md §5, §9)
};
struct SimulateRun {
  const network::Route* route = nullptr;
  double mu_deg = 0;
  double dt_ms = 0;
  bool compare = false;  ///< "drives": [...] rather than one "drive"
  std::vector<Simulation> runs;
  /// `--compare-engines`: "engines": [...] (one drive, each engine) rather than one "summary".
  bool compare_engines = false;
  std::string multibody_engine;  ///< the multibody engine's name and version, when one ran
};
void WriteSimulateJson(JsonWriter& w, const SimulateRun& s);
void WriteSimulateText(std::ostream& os, const SimulateRun& s);
/// The time series of one simulation.
void WriteSeriesCsv(std::ostream& os, const dynamics::SimResult& r);

// ---- PCF import
// ----------------------------------------------------------------------------------

/// `import --list`: pipelines, open ends, junctions, the walk from every open end, the route.
void WriteImportList(std::ostream& os, const pcf::Import& imp);

// ---- robot, centreline
// ----------------------------------------------------------------------------

void WriteRobotJson(JsonWriter& w, const robot::Robot& robot);
/// The value of a robot field as the robot file writes it ("15.0", "[-75.0, 0.0, 75.0]").
std::string RobotValueText(const robot::Robot& robot, const std::string& key);
/// The centreline sampled every `step_mm` (and at every segment's end) with its frame.
void WriteCenterlineCsv(std::ostream& os, const network::Route& route, double step_mm);
/// Centreline samples WriteCenterlineCsv writes at `step_mm`.
double CenterlineSamples(const network::Route& route, double step_mm);

}  // namespace pipeclimb::records
