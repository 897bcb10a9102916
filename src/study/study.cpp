#include "study/study.h"

#include <cmath>
#include <cstdio>

namespace pipeclimb::study {
namespace {

// Exact keys for cached results: every double in hexadecimal, so no two requests share a result
// unless they are the same request.
std::string Key(const std::vector<double>& xs) {
  std::string k;
  char buf[40];
  for (double x : xs) {
    std::snprintf(buf, sizeof buf, "%a,", x);
    k += buf;
  }
  return k;
}

std::string SimKey(double mu, const dynamics::SimOptions& o) {
  return Key({mu, static_cast<double>(o.layout), static_cast<double>(o.cascade_z), o.design_mu_deg,
              o.dt_s, o.station_step_mm, o.time_limit_factor, o.dc_motor ? 1.0 : 0.0,
              std::isfinite(o.stop_s_mm) ? o.stop_s_mm : -1.0});
}

}  // namespace

Study::Study(const std::string& path, const robot::Robot& robot, const Options& options)
    : path_(path), robot_(robot), options_(options) {
  network::Network net = pcf::LoadNetworkFile(path, options.pcf, &import_);
  route_ = std::make_unique<network::Route>(std::move(net));
}

Study::Study(const std::string& path, pcf::Import import, const robot::Robot& robot,
             const Options& options)
    : path_(path), robot_(robot), options_(options) {
  network::Network net = import.network;
  import_ = std::move(import);
  route_ = std::make_unique<network::Route>(std::move(net));
}

Study::~Study() = default;

const kinematics::Timeline& Study::timeline() {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (!timeline_) timeline_ = kinematics::MakeTimeline(*route_, robot_);
  return *timeline_;
}

const geometry::Bore& Study::bore() {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (!bore_)
    bore_ = std::make_unique<geometry::Bore>(*route_, geometry::MeshOptions{options_.tolerance_mm});
  return *bore_;
}

const mechanics::WallModel& Study::wall() {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (!wall_) {
    const geometry::Bore* mesh =
        mechanics::WallModel::NeedsMesh(options_.wall) ? &bore() : bore_.get();
    wall_ = std::make_unique<mechanics::WallModel>(*route_, mesh, options_.wall);
  }
  return *wall_;
}

const mechanics::PoseSolver& Study::solver() {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (!solver_) solver_ = std::make_unique<mechanics::PoseSolver>(*route_, robot_, wall());
  return *solver_;
}

const records::Paths& Study::Paths(const std::vector<double>& mus) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  auto& slot = paths_[Key(mus)];
  if (!slot) {
    timeline();  // the route fits the robot
    slot = std::make_unique<records::Paths>(records::MakePaths(*route_, robot_, mus));
  }
  return *slot;
}

const verdicts::CheckResult& Study::Check(const std::vector<double>& mus, double step_mm,
                                          int threads) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  std::vector<double> key = mus;
  key.push_back(step_mm);
  auto& slot = checks_[Key(key)];
  if (!slot) {
    timeline();
    slot = std::make_unique<verdicts::CheckResult>(
        verdicts::Check(*route_, robot_, wall(), mus, step_mm, threads));
  }
  return *slot;
}

const verdicts::Traversal& Study::Traverse(double mu_deg) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  auto& slot = traversals_[Key({mu_deg})];
  if (!slot) {
    timeline();
    slot = std::make_unique<verdicts::Traversal>(
        verdicts::Traverse(*route_, robot_, solver(), mu_deg, verdicts::kDefaultStepMm));
  }
  return *slot;
}

const mechanics::OrientationEnvelope& Study::Envelope(double mu_deg, double step_mm) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  auto& slot = envelopes_[Key({mu_deg, step_mm})];
  if (!slot) {
    timeline();
    const std::vector<double> stations =
        verdicts::ReachedStations(Traverse(mu_deg), mechanics::Stations(*route_, robot_, step_mm));
    slot = std::make_unique<mechanics::OrientationEnvelope>(
        mechanics::ComputeEnvelope(solver(), stations, mu_deg));
  }
  return *slot;
}

mechanics::OrientationEnvelope Study::Poses(double mu_deg, const std::vector<double>& stations) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  return mechanics::ComputeEnvelope(solver(), stations, mu_deg);
}

dynamics::SimOptions Study::StoppedAtReach(double mu_deg, const dynamics::SimOptions& o) {
  // The robot stops where its verdicts stop it: the simulation ends at the reach (or where the
  // caller asked, when that comes first).
  dynamics::SimOptions so = o;
  const verdicts::Traversal& t = Traverse(mu_deg);
  if (!t.complete && t.reach_s < so.stop_s_mm) {
    so.stop_s_mm = t.reach_s;
    so.stop_reason = std::string(verdicts::ToString(t.failure));
  }
  return so;
}

const dynamics::SimResult& Study::Simulate(double mu_deg, const dynamics::SimOptions& o) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  const std::string key = SimKey(mu_deg, o);
  auto& slot = simulations_[key];
  if (!slot || (o.record && slot->series.empty())) {
    timeline();
    slot = std::make_unique<dynamics::SimResult>(
        dynamics::Simulate(*route_, robot_, wall(), mu_deg, StoppedAtReach(mu_deg, o)));
  }
  return *slot;
}

const dynamics::SimResult& Study::SimulateMultibody(double mu_deg, const dynamics::SimOptions& o,
                                                    const multibody::EngineOptions& e) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  const std::string key =
      SimKey(mu_deg, o) + "|" +
      Key({e.step_s, e.contact_stiffness_n_m, e.contact_damping_ratio, e.mesh_tolerance_mm,
           e.stop_stiffness_factor, e.linkage_damping_ratio, e.lateral_friction ? 1.0 : 0.0,
           e.constraint_cfm, static_cast<double>(e.solver_iterations)});
  auto& slot = multibody_[key];
  if (!slot || (o.record && slot->series.empty())) {
    if (!multibody_bore_ || multibody_bore_->tolerance_mm() != e.mesh_tolerance_mm)
      multibody_bore_ =
          std::make_unique<geometry::Bore>(*route_, geometry::MeshOptions{e.mesh_tolerance_mm});
    slot = std::make_unique<dynamics::SimResult>(multibody::Simulate(
        *route_, robot_, multibody_bore_->RouteMesh(), mu_deg, StoppedAtReach(mu_deg, o), e));
  }
  return *slot;
}

bool Study::IsPaperNetwork() const {
  const auto& f = route_->network().fittings;
  const network::Network& net = route_->network();
  auto near = [](double a, double b) { return std::abs(a - b) < 0.5; };
  auto pipe = [&](int i, double len) {
    const auto* p = f[i].get<network::PipeFitting>();
    return p && near(p->length_mm, len);
  };
  auto arc = [&](int i, double deg) {
    const network::Arc* a = f[i].arc();
    return a && near(a->angle_deg, deg) && near(a->radius_mm, 419.0);
  };
  if (f.size() != 5 || !near(net.pipe.id_mm, 276.0)) return false;
  for (const auto& x : f)
    if (!near(x.pipe.id_mm, 276.0)) return false;
  return net.start_direction.z() > 0.999 && pipe(0, 550) && arc(1, 90) && pipe(2, 350) &&
         arc(3, 180) && pipe(4, 150);
}

}  // namespace pipeclimb::study
