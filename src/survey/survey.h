// A survey of a whole plant line (docs/model.md §10, docs/formats.md "survey"): one or more PCF
// files joined into one graph, every open end a launch point, the walk from each into the line
// checked at every orientation (the same study, poses and verdicts as `check`), the robot driven
// back out from where it stops, and the line's coverage from those launches, with a small set of
// launch points (and rolls) that covers the most and what blocks the rest.
#pragma once

#include <array>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/json_write.h"
#include "pcf/pcf.h"
#include "robot/robot.h"
#include "study/study.h"
#include "verdicts/verdicts.h"

namespace pipeclimb::survey {

struct Options {
  std::vector<double> mus;  ///< the orientations, degrees
  double step_mm = verdicts::kDefaultStepMm;
  study::Options study;  ///< wall model and PCF import options (pipeline, tolerance, schedule)
  int threads = 0;       ///< 0: every core
};

using Band = std::vector<std::array<double, 2>>;  ///< intervals of mu, degrees

/// An open end where the robot can be inserted.
struct LaunchPoint {
  pcf::End end;
  std::string what;  ///< "flange", "valve", "open pipe", ... (the component there)
  std::string pipe;  ///< the pipe there, as the route's first fitting has it
  double id_mm = 0;  ///< its inside diameter
  int route = -1;    ///< index in Result::routes (-1: no route from here, see `why`)
  std::string why;   ///< why there is no route (the import's or the timeline's message)
};

/// One orientation of one route: in, and back out.
struct Drive {
  double mu_deg = 0;
  double reach_mm = 0;  ///< body-centre arc length where it stops (the end when complete)
  network::Vec3 stop_mm = network::Vec3::Zero();  ///< the route's centre line there (pictures)
  bool complete = false;
  std::optional<verdicts::Verdict> first_failure;  ///< route index/type of the forward route
  /// Driven back from the reach to the launch point (the reversed route, the robot turned round).
  bool retrievable = false;
  double back_mu_deg = 0;    ///< the same roll in the reversed route's frame
  double back_reach_mm = 0;  ///< forward arc length where the drive back stops (start_s: out)
  std::optional<verdicts::Verdict> back_failure;  ///< s_mm in the forward route's arc length
  /// Inspected there and back: out again through the launch point, or through the far end when
  /// it is open and reached.
  bool returns = false;
};

struct Route {
  int from = 0;      ///< launch point
  int to = -1;       ///< launch point at the far end (-1: closed, or a dead end)
  std::string ends;  ///< how it ends
  double length_mm = 0;
  double start_s_mm = 0, end_s_mm = 0;  ///< the body centre's traverse
  std::vector<pcf::RouteComponent> path;
  std::vector<Drive> drives;                 ///< one per orientation, in Options::mus order
  Band pass_band_deg;                        ///< forward, as check gives it (boundaries located)
  Band round_trip_band_deg;                  ///< orientations asked that reach the end and return
  std::optional<double> recommended_mu_deg;  ///< check's, forward
  int poses = 0;                             ///< poses solved, both ways
};

struct Cover {
  pcf::PlantComponent component;
  bool covered = false;
  struct From {
    int launch = 0;
    Band band_deg;  ///< orientations asked at which it is inspected there and back
  };
  std::vector<From> from;
  std::string blocked_by;  ///< why it is not covered
};

/// One pick of the greedy set cover: insert at this launch point at this roll.
struct Pick {
  int launch = 0;
  double mu_deg = 0;
  double adds_mm = 0;           ///< component length it adds to the coverage
  double covered_fraction = 0;  ///< of the line's length, with the picks before it
};

struct Result {
  std::vector<std::string> files;
  std::string robot_name;
  std::vector<double> mus;
  double step_mm = 0;
  std::vector<LaunchPoint> launch_points;
  std::vector<Route> routes;
  std::vector<Cover> components;
  double total_length_mm = 0, covered_length_mm = 0;
  int components_covered = 0;
  std::vector<Pick> recommended;
  std::vector<Warning> warnings;  ///< the plant import's
  long poses = 0;
  /// Components taken out of the line to insert the robot there (Options::study.pcf.opened), as
  /// named: each a "FILE:LINE KEYWORD".
  std::vector<std::string> opened;
};

/// Surveys the plant in `files` (PCF). Throws InputError (a file, an option) as the commands do.
Result Survey(const std::vector<std::string>& files, const robot::Robot& robot,
              const Options& options);

/// The robot driven backwards: the same robot with its front and rear exchanged (roller and
/// linkage offsets mirrored along the module).
robot::Robot Reversed(const robot::Robot& robot);

/// The drive of a route that gets farthest (the first of the largest reach); null when it has
/// none. The blocking spot of the text summary and the overview picture.
const Drive* Farthest(const Route& route);

/// The intervals of `mus` (as asked, in order) where `on` holds: runs of consecutive ones.
Band Bands(const std::vector<double>& mus, const std::vector<bool>& on);

// ---- records (pipeclimb-survey/1): the CLI and the report write a survey through these.
void WriteSurveyJson(JsonWriter& w, const Result& r);
void WriteSurveyCsv(std::ostream& os, const Result& r);
void WriteSurveyText(std::ostream& os, const Result& r);

}  // namespace pipeclimb::survey
