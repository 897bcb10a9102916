// The independent dynamics check (docs/model.md §9): the same network, robot, drive and
// orientation simulated by a general multibody engine, Bullet's Featherstone articulated bodies
// (libbullet-dev, double precision). The chassis is a free body; each module is a slider along
// its stroke direction and a bar pitching on it, with the two linkage springs, their extension
// and compression stops and a damper as joint forces; each track is its rollers (spheres of the
// sprocket radius on revolute joints, coupled to turn together) in frictional contact with the
// project's own bore mesh; the drive layout's constraint C omega = b couples the three tracks'
// rollers exactly. The engine stays inside multibody.cpp; this header exposes the shared types.
#pragma once

#include <string>

#include "dynamics/simulate.h"
#include "geometry/bore.h"
#include "network/route.h"
#include "robot/robot.h"

namespace pipeclimb::multibody {

/// The engine's own parameters (the robot's are the robot file's), docs/model.md §9.
struct EngineOptions {
  double step_s = 1e-3;                ///< fixed time step
  double contact_stiffness_n_m = 3e5;  ///< roller on wall, per contact
  double contact_damping_ratio = 1.0;  ///< of the contact's critical damping (roller mass)
  int solver_iterations =
      60;  ///< Bullet's iterative solver's, where it stands in for the exact one
  double mesh_tolerance_mm = 0.05;     ///< the bore mesh's largest distance from the true wall
  double stop_stiffness_factor = 20;   ///< linkage stops: this many times the spring rate
  double linkage_damping_ratio = 0.3;  ///< of a module's critical radial damping
  /// Friction across the tracks as well as along them reaches the body (isotropic Coulomb at the
  /// rollers, rigid bars: on, the default). Off: each roller also rolls freely across its track
  /// (an ideal omni roller: a second revolute joint about the bar's axis), so no friction force
  /// acts across the tracks and the bars stay in their modules' planes, as the reduced model's
  /// poses assume (docs/model.md §9).
  bool lateral_friction = true;
  double constraint_cfm = 1e-8;  ///< the solver's regularisation (see multibody.cpp)
};

/// Was pipeclimb built with the engine (the optional component, CMake PIPECLIMB_MULTIBODY)?
bool Available();
/// What is used: "Bullet 3.24 (double precision), Featherstone multibody".
std::string EngineName();

/// Throws InputError (naming the option) when the engine is not built in or cannot run these
/// options: the scheduled drive and the DC motor line are the reduced model's only.
void CheckSupported(const dynamics::SimOptions& options);

/// Simulates the traverse (CheckSupported first). `bore` is the route's bore mesh (its port faces
/// are ignored). The options' layout, cascade track, record, time limit and stop are honoured as in
/// the reduced model.
dynamics::SimResult Simulate(const network::Route& route, const robot::Robot& robot,
                             const geometry::TriangleMesh& bore, double mu_deg,
                             const dynamics::SimOptions& options, const EngineOptions& engine);

}  // namespace pipeclimb::multibody
