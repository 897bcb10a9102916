// A study: one network, one robot, one set of options, and every result computed from them at most
// once, on demand (docs/design.md). The CLI's commands, the report and the pictures all take their
// results from a study, so the same question always gets the same computation.
//
// It owns the chain Network -> Route -> Bore (meshed only when something needs it) -> wall model
// -> pose solver, and caches the timeline, paths, envelopes, verdicts and simulations by the
// parameters they were asked with. Thread-safe for concurrent calls.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "dynamics/simulate.h"
#include "geometry/bore.h"
#include "kinematics/paths.h"
#include "mechanics/poses.h"
#include "mechanics/wall.h"
#include "multibody/multibody.h"
#include "network/route.h"
#include "pcf/pcf.h"
#include "records/records.h"
#include "robot/robot.h"
#include "verdicts/traverse.h"
#include "verdicts/verdicts.h"

namespace pipeclimb::study {

struct Options {
  mechanics::WallMode wall = mechanics::WallMode::kAuto;
  double tolerance_mm = 0.2;  ///< bore mesh tessellation tolerance
  pcf::Options pcf;           ///< for a PCF input
};

class Study {
 public:
  /// Loads and validates the network (pipeclimb-network/1 JSON or a PCF) and builds its route.
  /// Throws InputError.
  Study(const std::string& path, const robot::Robot& robot, const Options& options = {});
  /// A route already imported (one of a plant's: the survey's), named `path` in messages.
  Study(const std::string& path, pcf::Import import, const robot::Robot& robot,
        const Options& options = {});
  ~Study();
  Study(const Study&) = delete;
  Study& operator=(const Study&) = delete;

  const std::string& path() const { return path_; }
  const network::Network& network() const { return route_->network(); }
  const network::Route& route() const { return *route_; }
  const robot::Robot& robot() const { return robot_; }
  const Options& options() const { return options_; }
  /// The import, when the input was a PCF.
  const std::optional<pcf::Import>& pcf_import() const { return import_; }

  /// The body centre's traverse. Throws InputError when the route is shorter than the robot.
  const kinematics::Timeline& timeline();
  /// The bore mesh, meshed on first use.
  const geometry::Bore& bore();
  /// The wall distances: analytic, with the mesh for what has no closed form (or everywhere for
  /// WallMode::kMesh).
  const mechanics::WallModel& wall();
  const mechanics::PoseSolver& solver();

  /// The paths of these orientations, with the widest spread among them.
  const records::Paths& Paths(const std::vector<double>& mus);
  /// The verdicts of these orientations, the search starting at `step_mm` between events.
  const verdicts::CheckResult& Check(const std::vector<double>& mus, double step_mm,
                                     int threads = 0);
  /// One orientation's traverse (reach, first failure, located extremes and contact changes),
  /// searched from verdicts::kDefaultStepMm.
  const verdicts::Traversal& Traverse(double mu_deg);
  /// The poses of one orientation within its reach: at body-centre stations every `step_mm` (and
  /// every fitting boundary), its located changes of contact and extremes.
  const mechanics::OrientationEnvelope& Envelope(double mu_deg, double step_mm);
  /// The poses of one orientation at the given body-centre positions, in order.
  mechanics::OrientationEnvelope Poses(double mu_deg, const std::vector<double>& stations);
  /// One drive's simulation. A result that records its series also serves a request without.
  const dynamics::SimResult& Simulate(double mu_deg, const dynamics::SimOptions& options);
  /// The same drive by the multibody engine (docs/model.md §9), on its own bore mesh (meshed at
  /// the engine's tolerance on first use), stopped where the verdicts stop the robot. Throws
  /// InputError when the engine is not built in.
  const dynamics::SimResult& SimulateMultibody(double mu_deg, const dynamics::SimOptions& options,
                                               const multibody::EngineOptions& engine = {});

  /// Is this the paper's test network (by its route: the riser, 90° elbow, run, 180° return and
  /// run of 276 mm bore and R 419 mm), whatever its file is called?
  bool IsPaperNetwork() const;

 private:
  /// The options with the stop where the verdicts stop the robot at this orientation.
  dynamics::SimOptions StoppedAtReach(double mu_deg, const dynamics::SimOptions& options);

  std::string path_;
  robot::Robot robot_;
  Options options_;
  std::optional<pcf::Import> import_;
  std::unique_ptr<network::Route> route_;
  std::recursive_mutex mutex_;
  std::optional<kinematics::Timeline> timeline_;
  std::unique_ptr<geometry::Bore> bore_;
  std::unique_ptr<mechanics::WallModel> wall_;
  std::unique_ptr<mechanics::PoseSolver> solver_;
  std::map<std::string, std::unique_ptr<records::Paths>> paths_;
  std::map<std::string, std::unique_ptr<verdicts::CheckResult>> checks_;
  std::map<std::string, std::unique_ptr<verdicts::Traversal>> traversals_;
  std::map<std::string, std::unique_ptr<mechanics::OrientationEnvelope>> envelopes_;
  std::map<std::string, std::unique_ptr<dynamics::SimResult>> simulations_;
  std::unique_ptr<geometry::Bore> multibody_bore_;
  std::map<std::string, std::unique_ptr<dynamics::SimResult>> multibody_;
};

}  // namespace pipeclimb::study
