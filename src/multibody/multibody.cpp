#include "multibody/multibody.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "core/errors.h"
#include "core/units.h"
#include "dynamics/bends.h"
#include "dynamics/drive.h"
#include "kinematics/paths.h"

#ifdef PIPECLIMB_HAVE_BULLET
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletDynamics/Featherstone/btMultiBodyMLCPConstraintSolver.h>
#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>
#include <btBulletDynamicsCommon.h>
#endif

namespace pipeclimb::multibody {

void CheckSupported(const dynamics::SimOptions& opt) {
  if (!Available())
    throw InputError("command line", {}, "--engine",
                     "multibody: this pipeclimb was built without the multibody engine "
                     "(install libbullet-dev and rebuild; scripts/setup.sh does)");
  if (opt.layout == dynamics::Layout::kScheduled)
    throw InputError("command line", {}, "--drive",
                     "scheduled is the reduced model's only (--engine reduced)");
  if (opt.dc_motor)
    throw InputError("command line", {}, "--motor",
                     "dc is the reduced model's only (the multibody engine's motor is a speed "
                     "source)");
}

#ifndef PIPECLIMB_HAVE_BULLET

bool Available() { return false; }
std::string EngineName() { return "none (built without libbullet-dev)"; }
dynamics::SimResult Simulate(const network::Route&, const robot::Robot&,
                             const geometry::TriangleMesh&, double, const dynamics::SimOptions& opt,
                             const EngineOptions&) {
  CheckSupported(opt);  // throws: not built
  return {};
}

#else

bool Available() { return true; }
std::string EngineName() {
  return "Bullet " + std::to_string(BT_BULLET_VERSION / 100) + "." +
         std::to_string(BT_BULLET_VERSION % 100) + " (double precision), Featherstone multibody";
}

namespace {

constexpr double kG = units::kGravity;
constexpr int kStatic = 1, kRobot = 2;  // collision groups

btVector3 Bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d Ei(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

// A velocity coupling of revolute joints, sum_k c_k qdot_k = b: one bilateral row of the solver
// with no position term (the drive constrains speeds, not angles). Used for the drive layout's
// rows over one roller of each track, and to make a track's rollers turn together. (Bullet's own
// btMultiBodyGearConstraint, tried first, did not hold two rollers of one body together when
// other rows act on them; this row, with its whole Jacobian on one side, does.)
class CouplingRow : public btMultiBodyConstraint {
 public:
  CouplingRow(btMultiBody* mb, std::vector<int> links, std::vector<double> coef, double rhs)
      : btMultiBodyConstraint(mb, mb, links[0], links[0], 1, false, MULTIBODY_CONSTRAINT_GEAR),
        links_(std::move(links)),
        coef_(std::move(coef)),
        rhs_(rhs) {
    m_maxAppliedImpulse = 1e3;
  }
  void finalizeMultiDof() override {
    allocateJacobiansMultiDof();
    m_numDofsFinalized = m_jacSizeBoth;
  }
  int getIslandIdA() const override { return Island(); }
  int getIslandIdB() const override { return Island(); }
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override {
    if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
    for (size_t k = 0; k < links_.size(); ++k)
      jacobianA(0)[6 + m_bodyA->getLink(links_[k]).m_dofOffset] = coef_[k];
    btMultiBodySolverConstraint& row = rows.expandNonInitializing();
    const btVector3 zero(0, 0, 0);
    fillMultiBodyConstraint(row, data, jacobianA(0), jacobianB(0), zero, zero, zero, zero, 0, info,
                            -m_maxAppliedImpulse, m_maxAppliedImpulse, false, 1, false, rhs_);
    row.m_orgConstraint = this;
    row.m_orgDofIndex = 0;
    row.m_contactNormal1.setZero();
    row.m_contactNormal2.setZero();
    row.m_relpos1CrossNormal.setZero();
    row.m_relpos2CrossNormal.setZero();
  }
  void debugDraw(btIDebugDraw*) override {}

 private:
  int Island() const {
    const btMultiBodyLinkCollider* c = m_bodyA->getLink(links_[0]).m_collider;
    return c ? c->getIslandTag() : -1;
  }
  std::vector<int> links_;
  std::vector<double> coef_;
  double rhs_;
};

// Assumed split of the robot's mass (docs/model.md §9): the reduced model has one rigid body.
constexpr double kSliderKg = 0.02, kBarKg = 0.23, kRollerKg = 0.05;
// The hub of an omni roller's roll across (lateral friction off): light, not part of the split.
constexpr double kAcrossKg = 1e-3, kAcrossI = 1e-8;

struct Module {
  int slide = 0, bar = 0;
  std::vector<int> rollers;
  std::vector<int> across;  ///< each roller's roll across its track (lateral friction off)
  Eigen::Vector3d u, w;     // stroke direction and roller axis, body frame
};

// The robot's nearest centreline arc length, by Newton from a guess.
double Project(const network::Route& route, const Eigen::Vector3d& p, double s) {
  for (int it = 0; it < 8; ++it) {
    network::Pose q = route.At(s);
    const Eigen::Vector3d d = p - q.p;
    const double f = d.dot(q.f.t);
    const double df = 1 - q.curvature * d.dot(q.normal);  // d/ds of -(p - c(s)).t
    const double ds = f / std::max(df, 0.1);
    s = std::clamp(s + ds, 0.0, route.length());
    if (std::abs(ds) < 1e-9) break;
  }
  return s;
}

}  // namespace

dynamics::SimResult Simulate(const network::Route& route, const robot::Robot& robot,
                             const geometry::TriangleMesh& bore, double mu_deg,
                             const dynamics::SimOptions& opt, const EngineOptions& eng) {
  CheckSupported(opt);
  const kinematics::Timeline tl = kinematics::MakeTimeline(route, robot);
  const double Rs = 0.5e-3 * robot.sprocket_diameter_mm;  // roller radius = sprocket's, m
  const double w_out = robot.OutputRadPerS();
  const double wu = units::RadPerS(robot.input_rpm);
  const double k = 1e3 * robot.spring_rate_n_per_mm;  // N/m per linkage
  const double ks = eng.stop_stiffness_factor * k;
  const double stroke = 1e-3 * robot.stroke_mm;
  const double crr = robot.rolling_resistance_coefficient;
  const double vc = 1e-3 * robot.creep_speed_mm_s;
  const int nr = static_cast<int>(robot.roller_offsets_mm.size());
  const bool across = !eng.lateral_friction;  // omni rollers: no friction across the tracks
  const double m_module = kSliderKg + kBarKg + nr * (kRollerKg + (across ? kAcrossKg : 0));
  const double m_chassis = robot.mass_kg - 3 * m_module;
  PC_DEMAND(m_chassis > 0.1 * robot.mass_kg, "the robot's mass leaves the chassis too little");
  // A module's radial mode: two springs on the module's mass; its damper is a share of critical.
  const double d_link = eng.linkage_damping_ratio * 2 * std::sqrt(2 * k * m_module) / 2;
  const double d_stop = 2 * std::sqrt(ks * m_module) * 0.5;
  const double dt = eng.step_s;

  // ---- the world
  auto config = std::make_unique<btDefaultCollisionConfiguration>();
  auto dispatcher = std::make_unique<btCollisionDispatcher>(config.get());
  auto broadphase = std::make_unique<btDbvtBroadphase>();
  auto lcp = std::make_unique<btDantzigSolver>();
  auto solver = std::make_unique<btMultiBodyMLCPConstraintSolver>(lcp.get());
  auto world = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher.get(), broadphase.get(),
                                                          solver.get(), config.get());
  world->setGravity(btVector3(0, 0, -kG));
  btContactSolverInfo& si = world->getSolverInfo();
  si.m_numIterations = eng.solver_iterations;
  si.m_solverMode = SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_USE_WARMSTARTING |
                    SOLVER_DISABLE_VELOCITY_DEPENDENT_FRICTION_DIRECTION;
  si.m_leastSquaresResidualThreshold = 0;
  // A little constraint force mixing: the rows of a roller's several mesh contacts are nearly
  // dependent, and the exact (Dantzig) solver fails on a singular system without it.
  si.m_globalCfm = eng.constraint_cfm;
  gContactBreakingThreshold = 2e-3;

  // The bore: the project's own mesh (wall faces; the ports are not walls), in metres.
  std::vector<btScalar> verts;
  std::vector<int> tris;
  verts.reserve(3 * bore.vertices.size());
  for (const auto& v : bore.vertices)
    for (int c = 0; c < 3; ++c) verts.push_back(1e-3 * v[c]);
  for (size_t f = 0; f < bore.faces.size(); ++f) {
    if (f < bore.face_port.size() && bore.face_port[f]) continue;
    for (int c = 0; c < 3; ++c) tris.push_back(bore.faces[f][static_cast<size_t>(c)]);
  }
  PC_DEMAND(!tris.empty(), "the bore mesh has no wall faces");
  btIndexedMesh part;
  part.m_numTriangles = static_cast<int>(tris.size() / 3);
  part.m_triangleIndexBase = reinterpret_cast<const unsigned char*>(tris.data());
  part.m_triangleIndexStride = 3 * sizeof(int);
  part.m_numVertices = static_cast<int>(bore.vertices.size());
  part.m_vertexBase = reinterpret_cast<const unsigned char*>(verts.data());
  part.m_vertexStride = 3 * sizeof(btScalar);
  part.m_vertexType = PHY_DOUBLE;
  part.m_indexType = PHY_INTEGER;
  auto mesh_if = std::make_unique<btTriangleIndexVertexArray>();
  mesh_if->addIndexedMesh(part, PHY_INTEGER);
  auto wall_shape = std::make_unique<btBvhTriangleMeshShape>(mesh_if.get(), true);
  wall_shape->setMargin(0);
  auto wall = std::make_unique<btCollisionObject>();
  wall->setCollisionShape(wall_shape.get());
  wall->setFriction(1.0);  // combined with the roller's: the product, mu_f
  wall->setRestitution(0);
  world->addCollisionObject(wall.get(), kStatic, kRobot);

  // ---- the robot
  const network::Pose start = route.At(tl.start_s_mm);
  const auto u_world = kinematics::ModuleDirections(start.f, mu_deg);
  Eigen::Matrix3d R0;  // body frame -> world: columns t, e1, e2 at the start
  R0.col(0) = start.f.t, R0.col(1) = start.f.e1, R0.col(2) = start.f.e2;
  const int links = 3 * (2 + nr * (across ? 2 : 1));
  const double rc = robot.chassis_circumradius_mm * 1e-3, Lc = robot.chassis_length_mm * 1e-3;
  const btVector3 I_chassis(0.5 * m_chassis * rc * rc, m_chassis * (3 * rc * rc + Lc * Lc) / 12,
                            m_chassis * (3 * rc * rc + Lc * Lc) / 12);
  auto mb = std::make_unique<btMultiBody>(links, m_chassis, I_chassis, false, false);
  const double Lm = 1e-3 * robot.module_length_mm;
  const double I_roller = robot.output_inertia_kg_m2 / nr;
  // Bar's pivot radius: a roller's outermost point at the free radius when the slider is at 0.
  const double r0 = 1e-3 * robot.free_radius_mm - Rs;
  std::array<Module, 3> mods;
  int link = 0;
  const btQuaternion id(0, 0, 0, 1);
  for (int i = 0; i < 3; ++i) {
    Module& md = mods[static_cast<size_t>(i)];
    md.u = R0.transpose() * u_world[static_cast<size_t>(i)];
    md.w = Eigen::Vector3d::UnitX().cross(md.u);
    md.slide = link++;
    mb->setupPrismatic(md.slide, kSliderKg, btVector3(1e-6, 1e-6, 1e-6), -1, id, Bt(md.u),
                       Bt(r0 * md.u), btVector3(0, 0, 0), true);
    md.bar = link++;
    const double Ib = kBarKg * Lm * Lm / 12;
    mb->setupRevolute(md.bar, kBarKg, btVector3(1e-5, Ib, Ib), md.slide, id, Bt(md.w),
                      btVector3(0, 0, 0), btVector3(0, 0, 0), true);
    for (double x : robot.roller_offsets_mm) {
      int parent_r = md.bar;
      btVector3 at(1e-3 * x, 0, 0);
      if (across) {  // the roll across: about the bar's own axis, through the roller's centre
        const int a = link++;
        md.across.push_back(a);
        mb->setupRevolute(a, kAcrossKg, btVector3(kAcrossI, kAcrossI, kAcrossI), md.bar, id,
                          btVector3(1, 0, 0), at, btVector3(0, 0, 0), true);
        parent_r = a;
        at = btVector3(0, 0, 0);
      }
      const int r = link++;
      md.rollers.push_back(r);
      mb->setupRevolute(r, kRollerKg, btVector3(I_roller, I_roller, I_roller), parent_r, id,
                        Bt(md.w), at, btVector3(0, 0, 0), true);
    }
  }
  mb->finalizeMultiDof();
  mb->setLinearDamping(0);
  mb->setAngularDamping(0);
  mb->setHasSelfCollision(false);
  mb->setUseGyroTerm(true);
  mb->setCanSleep(false);
  Eigen::Quaterniond q0(R0);
  mb->setBaseWorldTransform(
      btTransform(btQuaternion(q0.x(), q0.y(), q0.z(), q0.w()), Bt(start.p * 1e-3)));
  // Start in the straight pipe's pose (every linkage at the preload compression) and moving: the
  // body at the straight's no-slip speed, the tracks at the nominal output speed (as the reduced
  // model's running start).
  const double c0 = 1e-3 * robot.free_radius_mm - 1e-3 * start.bore_radius;
  const double v0 = Rs * w_out;
  mb->setBaseVel(Bt(start.f.t * v0));
  for (const Module& md : mods) {
    mb->setJointPos(md.slide, -c0);
    for (int r : md.rollers) mb->setJointVel(r, w_out);
  }
  world->addMultiBody(mb.get(), kRobot, kStatic);
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  mb->forwardKinematics(scratch_q, scratch_m);
  auto sphere = std::make_unique<btSphereShape>(Rs);
  std::vector<std::unique_ptr<btMultiBodyLinkCollider> > colliders;
  std::vector<int> module_of(static_cast<size_t>(links), -1);  // a roller link's module
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < nr; ++j) {
      const int r = mods[static_cast<size_t>(i)].rollers[static_cast<size_t>(j)];
      auto col = std::make_unique<btMultiBodyLinkCollider>(mb.get(), r);
      col->setCollisionShape(sphere.get());
      col->setFriction(robot.friction_coefficient);
      col->setRestitution(0);
      const double m_eff = kRollerKg + kBarKg / nr + kSliderKg / nr;
      col->setContactStiffnessAndDamping(
          eng.contact_stiffness_n_m,
          eng.contact_damping_ratio * 2 * std::sqrt(eng.contact_stiffness_n_m * m_eff));
      btTransform tr;
      tr.setIdentity();
      col->setWorldTransform(tr);
      world->addCollisionObject(col.get(), kRobot, kStatic);
      mb->getLink(r).m_collider = col.get();
      module_of[static_cast<size_t>(r)] = i;
      colliders.push_back(std::move(col));
    }
  mb->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);

  // ---- couplings: each track's rollers turn together; the drive's rows couple the tracks.
  std::vector<std::unique_ptr<btMultiBodyConstraint> > cons;
  for (const Module& md : mods)
    for (int j = 1; j < nr; ++j) {
      auto g = std::make_unique<CouplingRow>(
          mb.get(), std::vector<int>{md.rollers[0], md.rollers[static_cast<size_t>(j)]},
          std::vector<double>{1, -1}, 0);
      world->addMultiBodyConstraint(g.get());
      cons.push_back(std::move(g));
    }
  const dynamics::DriveMap drive =
      dynamics::MakeDrive(opt.layout, robot, opt.cascade_z, Eigen::Vector3d::Constant(w_out));
  std::vector<CouplingRow*> rows;
  for (int r = 0; r < drive.C.rows(); ++r) {
    auto row = std::make_unique<CouplingRow>(
        mb.get(), std::vector<int>{mods[0].rollers[0], mods[1].rollers[0], mods[2].rollers[0]},
        std::vector<double>{drive.C(r, 0), drive.C(r, 1), drive.C(r, 2)}, drive.b[r]);
    rows.push_back(row.get());
    world->addMultiBodyConstraint(row.get());
    cons.push_back(std::move(row));
  }

  // ---- measurements
  struct Contact {
    std::array<double, 3> normal_n{}, traction_n{}, slip_m_s{};
    std::vector<double> roller_n;
    double slip_power = 0, normal_power = 0;
  };
  btAlignedObjectArray<btVector3> lw, lv;
  lw.resize(links + 1);
  lv.resize(links + 1);
  auto link_vel = [&]() { mb->compTreeLinkVelocities(&lw[0], &lv[0]); };
  auto world_rot = [&](int l) -> btMatrix3x3 {
    return l < 0 ? mb->getBaseWorldTransform().getBasis()
                 : mb->getLink(l).m_cachedWorldTransform.getBasis();
  };
  auto com = [&](int l) -> btVector3 {
    return l < 0 ? mb->getBasePos() : mb->getLink(l).m_cachedWorldTransform.getOrigin();
  };
  auto measure = [&]() {
    Contact c;
    c.roller_n.assign(static_cast<size_t>(links), 0.0);
    link_vel();
    std::array<double, 3> slip_wsum{};
    const int nm = dispatcher->getNumManifolds();
    for (int m = 0; m < nm; ++m) {
      btPersistentManifold* pm = dispatcher->getManifoldByIndexInternal(m);
      const auto* c0 = btMultiBodyLinkCollider::upcast(pm->getBody0());
      const auto* c1 = btMultiBodyLinkCollider::upcast(pm->getBody1());
      const btMultiBodyLinkCollider* rc0 = c0 ? c0 : c1;
      if (!rc0) continue;
      const double sign = c0 ? 1 : -1;  // impulses act on body 0 along +normal
      const int l = rc0->m_link;
      const int i = module_of[static_cast<size_t>(l)];
      if (i < 0) continue;
      const btMatrix3x3 Rl = world_rot(l);
      const btVector3 omega = Rl * lw[l + 1], vel = Rl * lv[l + 1];
      const btVector3 axis = quatRotate(mb->getLink(l).m_cachedWorldTransform.getRotation(),
                                        mb->getLink(l).getAxisTop(0));
      for (int p = 0; p < pm->getNumContacts(); ++p) {
        const btManifoldPoint& pt = pm->getContactPoint(p);
        const btVector3 at = c0 ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB();
        const btVector3 fn = sign * pt.m_normalWorldOnB * pt.getAppliedImpulse() / dt;
        const btVector3 ft = sign *
                             (pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                              pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2) /
                             dt;
        const btVector3 vp = vel + omega.cross(at - com(l));
        // Forward along the wall for this roller: its contact point moves back when it turns on.
        btVector3 radial = at - com(l);
        btVector3 fwd = radial.cross(axis);
        if (fwd.length2() < 1e-20) continue;
        fwd.normalize();
        const double n = fn.length();
        c.normal_n[i] += n;
        c.roller_n[static_cast<size_t>(l)] += n;
        c.traction_n[i] += ft.dot(fwd);
        c.slip_m_s[i] += -vp.dot(fwd) * n;
        slip_wsum[i] += n;
        c.slip_power += -ft.dot(vp);  // >= 0: friction's dissipation
        c.normal_power += -fn.dot(vp);
      }
    }
    for (int i = 0; i < 3; ++i) c.slip_m_s[i] = slip_wsum[i] > 0 ? c.slip_m_s[i] / slip_wsum[i] : 0;
    return c;
  };
  auto spring_energy = [&]() {
    double U = 0;
    for (const Module& md : mods) {
      const double qx = mb->getJointPos(md.slide), th = mb->getJointPos(md.bar);
      for (double a : robot.linkage_offsets_mm) {
        const double c = -(qx + 1e-3 * a * std::sin(th));
        U += 0.5 * k * c * c;
        if (c < 0) U += 0.5 * ks * c * c;
        if (c > stroke) U += 0.5 * ks * (c - stroke) * (c - stroke);
      }
    }
    return U;
  };
  auto potential = [&]() {
    double V = mb->getBaseMass() * mb->getBasePos().z();
    for (int l = 0; l < links; ++l) V += mb->getLinkMass(l) * com(l).z();
    return kG * V;
  };
  auto kinetic = [&]() {
    link_vel();
    double T = 0;
    for (int l = -1; l < links; ++l) {
      const double m = l < 0 ? mb->getBaseMass() : mb->getLinkMass(l);
      const btVector3 I = l < 0 ? mb->getBaseInertia() : mb->getLinkInertia(l);
      const btVector3 w = lw[l + 1], v = lv[l + 1];
      T += 0.5 * m * v.length2() +
           0.5 * (I.x() * w.x() * w.x() + I.y() * w.y() * w.y() + I.z() * w.z() * w.z());
    }
    return T;
  };
  auto track_speed = [&](int i) {
    return Rs * mb->getJointVel(mods[static_cast<size_t>(i)].rollers[0]);
  };

  dynamics::SimResult res;
  dynamics::SimSummary& sum = res.summary;
  sum.kinematic_time_s = tl.traverse_time_s;
  const bool stops = opt.stop_s_mm < tl.end_s_mm;
  const double s_end = stops ? opt.stop_s_mm : tl.end_s_mm;
  const double t_max = opt.time_limit_factor * std::max(tl.traverse_time_s, 1.0);
  dynamics::BendMeter bends(route, robot);
  double s = tl.start_s_mm, t = 0;
  double U = spring_energy(), V = potential(), T = kinetic();
  const double U0 = U, V0 = V, T0 = T;
  std::vector<double> roller_n(static_cast<size_t>(links), 0.0);
  std::array<double, 3> slip2{};
  double check_t = 1.0, check_s = s;
  const double v_nom = 1e3 * v0;  // mm/s
  const int every = std::max(1, static_cast<int>(std::lround(0.01 / dt)));
  long step = 0;
  auto compressions = [&]() {
    std::array<double, 3> c{};
    for (int i = 0; i < 3; ++i) c[i] = -1e3 * mb->getJointPos(mods[static_cast<size_t>(i)].slide);
    return c;
  };
  {
    std::array<double, 3> u{}, n{};
    for (int i = 0; i < 3; ++i) u[i] = 1e3 * track_speed(i);
    bends.Add(0, s, u, compressions(), n);
  }
  while (t < t_max) {
    if (t >= check_t) {
      if (s - check_s < 0.2 * v_nom) break;  // less than a fifth of the nominal progress in 1 s
      check_t = t + 1.0;
      check_s = s;
    }
    // Joint forces: the linkage springs, stops and dampers; rolling resistance at the rollers.
    mb->clearForcesAndTorques();
    double damping_w = 0;
    for (const Module& md : mods) {
      const double qx = mb->getJointPos(md.slide), th = mb->getJointPos(md.bar);
      const double vx = mb->getJointVel(md.slide), vth = mb->getJointVel(md.bar);
      double Qx = 0, Qth = 0;
      for (double am : robot.linkage_offsets_mm) {
        const double a = 1e-3 * am;
        const double c = -(qx + a * std::sin(th)), cd = -(vx + a * std::cos(th) * vth);
        double d = d_link;
        double F = k * c;
        if (c < 0) F += ks * c, d += d_stop;
        if (c > stroke) F += ks * (c - stroke), d += d_stop;
        F += d * cd;
        damping_w += d * cd * cd;
        Qx += F;
        Qth += F * a * std::cos(th);
      }
      mb->addJointTorque(md.slide, Qx);
      mb->addJointTorque(md.bar, Qth);
    }
    // Rolling resistance: at each roller's centre against its motion along the body's axis (a
    // force on the articulated chain; a torque on the light roller's spin would act a step late,
    // after the solver, and swamp it).
    // The link velocities are the last measure()'s (or kinetic()'s before the first step).
    double rolling_w = 0;
    {
      const btVector3 axis = mb->getBaseWorldTransform().getBasis().getColumn(0);
      for (const Module& md : mods)
        for (int r : md.rollers) {
          const btVector3 v = world_rot(r) * lv[r + 1];
          const double va = v.dot(axis);
          const btVector3 F = -crr * roller_n[static_cast<size_t>(r)] * std::tanh(va / vc) * axis;
          mb->addLinkForce(r, F);
          rolling_w += -F.dot(v);
        }
    }
    world->stepSimulation(dt, 0, dt);
    if (across) {
      // An ideal omni roller: its roll across turns the sphere, not its spin axis. A sphere's
      // contacts do not depend on its orientation about its centre (where the hub's mass is), so
      // the roll across is set back to zero every step, its rate kept: the spin axis stays the
      // bar's w_i (else it would turn with the roll, which in a bend runs on for radians).
      for (const Module& md : mods)
        for (int a : md.across) mb->setJointPos(a, 0);
      mb->forwardKinematics(scratch_q, scratch_m);
      mb->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
    }
    ++step;
    t += dt;
    const Contact c = measure();
    roller_n = c.roller_n;
    // The drive's work: each row's impulse lambda turns output k with torque C_k lambda / dt.
    double p_out = 0;
    for (size_t r = 0; r < rows.size(); ++r) {
      const double lam = rows[r]->getAppliedImpulse(0) / dt;
      for (int i = 0; i < 3; ++i)
        p_out += drive.C(static_cast<Eigen::Index>(r), i) * lam * track_speed(i) / Rs;
    }
    sum.energy.output_j += p_out * dt;
    dynamics::AddTrainWork(robot, p_out, dt, &sum.energy);
    sum.energy.slip_j += c.slip_power * dt;
    sum.energy.rolling_j += rolling_w * dt;
    sum.energy.damping_j += damping_w * dt;
    sum.energy.contact_j += c.normal_power * dt;
    const double s_old = s;
    const Eigen::Vector3d P = 1e3 * Ei(mb->getBasePos());
    s = Project(route, P, s);
    const double v_mm_s = (s - s_old) / dt;
    std::array<double, 3> u{};
    for (int i = 0; i < 3; ++i) {
      u[i] = 1e3 * track_speed(i);
      const double sl = 1e3 * c.slip_m_s[i];
      slip2[static_cast<size_t>(i)] += sl * sl * dt;
      sum.max_slip_mm_s[static_cast<size_t>(i)] =
          std::max(sum.max_slip_mm_s[static_cast<size_t>(i)], std::abs(sl));
      sum.lost_mm += sl / 3 * dt;
    }
    bends.Add(dt, s, u, compressions(), c.normal_n);
    if (opt.record && step % every == 0) {
      dynamics::Sample smp;
      smp.t_s = t;
      smp.s_mm = s;
      smp.v_mm_s = v_mm_s;
      smp.compression_mm = compressions();
      for (int i = 0; i < 3; ++i) {
        smp.u_mm_s[i] = u[i];
        smp.slip_mm_s[i] = 1e3 * c.slip_m_s[i];
        smp.g_mm_s[i] = u[i] - smp.slip_mm_s[i];
        smp.force_n[i] = c.traction_n[i];
        smp.normal_n[i] = c.normal_n[i];
      }
      smp.motor_power_w = p_out;
      smp.motor_torque_nm = p_out / wu;
      smp.motor_rpm = robot.input_rpm;
      res.series.push_back(smp);
    }
    if (s >= s_end) {
      sum.traverse_time_s = t - dt + dt * (s_end - s_old) / std::max(s - s_old, 1e-12);
      sum.completed = !stops;
      sum.stopped = stops;
      break;
    }
  }
  dynamics::CloseRun(opt, t, s, tl.start_s_mm, &sum);
  for (int i = 0; i < 3; ++i)
    sum.rms_slip_mm_s[static_cast<size_t>(i)] =
        std::sqrt(slip2[static_cast<size_t>(i)] / std::max(t, 1e-12));
  sum.energy.spring_j = spring_energy() - U0;
  sum.energy.potential_j = potential() - V0;
  sum.energy.kinetic_j = kinetic() - T0;
  sum.bends = bends.Finish();
  sum.climb_margin = std::numeric_limits<double>::quiet_NaN();  // the reduced model's figure
  sum.steps = step;
  sum.solver_fallbacks = solver->getNumFallbacks();

  for (auto& cn : cons) world->removeMultiBodyConstraint(cn.get());
  for (auto& col : colliders) world->removeCollisionObject(col.get());
  world->removeMultiBody(mb.get());
  world->removeCollisionObject(wall.get());
  return res;
}

#endif

}  // namespace pipeclimb::multibody
