// The only translation unit that includes CGAL (docs/design.md): bore meshes, AABB tree, mesh IO.
#include "geometry/bore.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>

#include "core/errors.h"
#include "core/files.h"
#include "core/limits.h"
#include "core/text.h"

namespace pipeclimb::geometry {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using VI = Mesh::Vertex_index;
using FI = Mesh::Face_index;
using network::FittingType;
using network::Frame;
using network::Route;

Point P(const Vec3& v) { return Point(v.x(), v.y(), v.z()); }
Vec3 V(const Point& p) { return Vec3(p.x(), p.y(), p.z()); }

std::vector<Vec3> RingPoints(const Vec3& c, const Frame& f, double r, int n) {
  std::vector<Vec3> pts(n);
  for (int k = 0; k < n; ++k) {
    double th = 2 * M_PI * k / n;
    pts[k] = c + r * (std::cos(th) * f.e1 + std::sin(th) * f.e2);
  }
  return pts;
}

// Collects faces into a triangle soup with per-face fitting index and port flag. Joint rings
// are created once and shared by the fittings on both sides of the joint, so the soup is one
// connected surface. (A Surface_mesh is built from it only when needed: it is several times
// slower to fill.)
class Sink {
 public:
  Sink(const Route& route, int n) : route_(route), n_(n) {}

  TriangleMesh mesh;

  void Reserve(size_t vertices, size_t faces) {
    mesh.vertices.reserve(vertices);
    mesh.faces.reserve(faces);
    mesh.face_fitting.reserve(faces);
    mesh.face_port.reserve(faces);
  }
  int Vertex(const Vec3& p) {
    mesh.vertices.push_back(p);
    return static_cast<int>(mesh.vertices.size()) - 1;
  }
  void Face(int a, int b, int c, int fit, bool is_port) {
    mesh.faces.push_back({a, b, c});
    mesh.face_fitting.push_back(fit);
    mesh.face_port.push_back(is_port);
  }
  std::vector<int> Ring(const std::vector<Vec3>& pts) {
    std::vector<int> ring;
    ring.reserve(pts.size());
    for (const auto& p : pts) ring.push_back(Vertex(p));
    return ring;
  }
  const std::vector<int>& JointRing(int j) {
    auto it = rings_.find(j);
    if (it != rings_.end()) return it->second;
    return rings_[j] = Ring(JointRingPoints(j));
  }
  std::vector<Vec3> JointRingPoints(int j) const {
    const network::Joint& jt = route_.joints()[j];
    return RingPoints(jt.p, jt.f, jt.bore_radius, n_);
  }
  // Wall between ring a and the ring b after it along the route; normals point outwards.
  void Strip(const std::vector<int>& a, const std::vector<int>& b, int fit) {
    for (int k = 0; k < n_; ++k) {
      int k1 = (k + 1) % n_;
      Face(a[k], a[k1], b[k1], fit, false);
      Face(a[k], b[k1], b[k], fit, false);
    }
  }
  // Planar disc over a ring; `at_end` means the outward normal is along the route direction.
  void Disc(const std::vector<int>& ring, const Vec3& center, bool at_end, int fit, bool is_port) {
    int c = Vertex(center);
    for (int k = 0; k < n_; ++k) {
      int k1 = (k + 1) % n_;
      if (at_end)
        Face(c, ring[k], ring[k1], fit, is_port);
      else
        Face(c, ring[k1], ring[k], fit, is_port);
    }
  }
  void Fan(const std::vector<int>& ring, int apex, int fit) {
    for (int k = 0; k < n_; ++k) Face(apex, ring[k], ring[(k + 1) % n_], fit, false);
  }
  void CopyFace(const Mesh& src, FI f, std::map<VI, int>& vmap,
                const std::map<std::array<double, 3>, int>& shared, int fit, bool is_port) {
    // The face's vertices from its smallest (by co-ordinates), orientation kept: the copy does
    // not depend on which half-edge the face happens to start at.
    std::array<VI, 3> fv;
    int n = 0;
    for (VI v : CGAL::vertices_around_face(src.halfedge(f), src)) fv[n++] = v;
    auto coords = [&](VI v) {
      const Point& p = src.point(v);
      return std::array<double, 3>{p.x(), p.y(), p.z()};
    };
    int first = 0;
    for (int k = 1; k < 3; ++k)
      if (coords(fv[k]) < coords(fv[first])) first = k;
    std::rotate(fv.begin(), fv.begin() + first, fv.end());
    std::array<int, 3> vs;
    int i = 0;
    for (VI v : fv) {
      auto it = vmap.find(v);
      if (it == vmap.end()) {
        const Point& p = src.point(v);
        auto sh = shared.find({p.x(), p.y(), p.z()});
        int nv = sh != shared.end() ? sh->second : Vertex(V(p));
        it = vmap.emplace(v, nv).first;
      }
      vs[i++] = it->second;
    }
    Face(vs[0], vs[1], vs[2], fit, is_port);
  }

 private:
  const Route& route_;
  int n_;
  std::map<int, std::vector<int>> rings_;
};

// A Surface_mesh of a soup (with f:fitting and f:port). Throws if a face cannot be added, which
// only a non-manifold soup causes.
Mesh ToSurfaceMesh(const TriangleMesh& t) {
  Mesh m;
  m.reserve(t.vertices.size(), 3 * t.faces.size() / 2, t.faces.size());
  auto fit = m.add_property_map<FI, int>("f:fitting", -1).first;
  auto port = m.add_property_map<FI, bool>("f:port", false).first;
  for (const auto& v : t.vertices) m.add_vertex(P(v));
  for (size_t i = 0; i < t.faces.size(); ++i) {
    const auto& f = t.faces[i];
    FI face = m.add_face(VI(f[0]), VI(f[1]), VI(f[2]));
    if (face == Mesh::null_face())
      throw InternalError("bore mesh: face " + std::to_string(i) + " of route[" +
                          std::to_string(t.face_fitting[i]) + "] makes the mesh non-manifold");
    fit[face] = t.face_fitting[i];
    port[face] = t.face_port[i];
  }
  return m;
}

// A closed straight cylinder between two rings of the same frame (for the tee's corefinement).
Mesh ClosedTube(const std::vector<Vec3>& a, const Vec3& ca, const std::vector<Vec3>& b,
                const Vec3& cb) {
  Mesh m;
  const int n = static_cast<int>(a.size());
  std::vector<VI> ra, rb;
  for (const auto& p : a) ra.push_back(m.add_vertex(P(p)));
  for (const auto& p : b) rb.push_back(m.add_vertex(P(p)));
  VI va = m.add_vertex(P(ca)), vb = m.add_vertex(P(cb));
  for (int k = 0; k < n; ++k) {
    int k1 = (k + 1) % n;
    m.add_face(ra[k], ra[k1], rb[k1]);
    m.add_face(ra[k], rb[k1], rb[k]);
    m.add_face(va, ra[k1], ra[k]);
    m.add_face(vb, rb[k], rb[k1]);
  }
  return m;
}

struct PortPlane {
  Vec3 c, n;
  double r;
  bool keep;  // kept as a port face (open end) rather than replaced by a joint
};

}  // namespace

struct Bore::Impl {
  const Route* route = nullptr;
  MeshOptions options;
  int n = 0;
  TriangleMesh route_mesh;
  mutable Mesh route_surface;  // built with the query structures
  // Query structures, built on first use.
  using Tri = K::Triangle_3;
  using TriIt = std::vector<Tri>::const_iterator;
  using Prim = CGAL::AABB_triangle_primitive<K, TriIt>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Prim>>;
  mutable std::once_flag tree_once;
  mutable std::vector<Tri> wall;
  mutable std::vector<int> wall_fitting;
  mutable std::unique_ptr<Tree> tree;
  mutable std::unique_ptr<CGAL::Side_of_triangle_mesh<Mesh, K>> inside;
  // One tree per fitting over its wall faces, for the neighbourhood queries.
  struct FittingTree {
    std::once_flag once;
    std::vector<Tri> tris;
    std::unique_ptr<Tree> tree;
  };
  mutable std::vector<std::unique_ptr<FittingTree>> fitting_trees;

  const Tree* FittingTreeOf(int f) const {
    FittingTree& ft = *fitting_trees[f];
    std::call_once(ft.once, [&] {
      const TriangleMesh& t = route_mesh;
      for (size_t i = 0; i < t.faces.size(); ++i) {
        if (t.face_port[i] || t.face_fitting[i] != f) continue;
        const auto& fc = t.faces[i];
        ft.tris.emplace_back(P(t.vertices[fc[0]]), P(t.vertices[fc[1]]), P(t.vertices[fc[2]]));
      }
      if (!ft.tris.empty()) {
        ft.tree = std::make_unique<Tree>(ft.tris.begin(), ft.tris.end());
        ft.tree->accelerate_distance_queries();
      }
    });
    return ft.tree.get();
  }

  // Arc rings: sagitta of the extrados line within half the tolerance.
  int ArcSteps(const network::Segment& seg) const {
    double reach = seg.radius + std::max(seg.r0, seg.r1);
    double half = 0.5 * options.tolerance_mm;
    double dphi = 2 * std::acos(std::max(-1.0, 1 - half / reach));
    return std::max(2, static_cast<int>(std::ceil(seg.angle_rad / dphi)));
  }

  void EmitFitting(Sink& s, int i) const {
    const auto& net = route->network();
    const network::Fitting& f = net.fittings[i];
    const network::FittingGeom& g = route->fittings()[i];
    const auto& segs = route->segments();
    switch (f.type()) {
      case FittingType::kPipe:
      case FittingType::kReducer: {
        std::vector<int> a = s.JointRing(i);
        s.Strip(a, s.JointRing(i + 1), i);
        break;
      }
      case FittingType::kElbow:
      case FittingType::kBend: {
        const network::Segment& seg = segs[g.first_segment];
        const int m = ArcSteps(seg);
        std::vector<int> prev = s.JointRing(i);
        for (int k = 1; k <= m; ++k) {
          std::vector<int> ring;
          if (k == m) {
            ring = s.JointRing(i + 1);
          } else {
            network::Pose pose = network::SegmentPose(seg, seg.length * k / m);
            ring = s.Ring(RingPoints(pose.p, pose.f, pose.bore_radius, n));
          }
          s.Strip(prev, ring, i);
          prev = ring;
        }
        break;
      }
      case FittingType::kCap: {
        // Straight flange, then a 2:1 semi-ellipsoidal head of depth r/2 ending at E.
        const network::Joint& in = route->joints()[i];
        const double r = in.bore_radius, a = 0.5 * r;
        const double flange = f.run_mm() - a;
        std::vector<int> prev = s.JointRing(i);
        const Vec3 head0 = in.p + flange * in.f.t;
        if (flange > 1e-9) {
          std::vector<int> ring = s.Ring(RingPoints(head0, in.f, r, n));
          s.Strip(prev, ring, i);
          prev = ring;
        }
        // Ellipse x = r cos(psi), z = a sin(psi). A step dpsi has sagitta
        // r a dpsi^2 / (8 sqrt(r^2 sin^2 + a^2 cos^2)), largest at the rim (r dpsi^2 / 8): keep
        // that within half the tolerance.
        double dpsi = std::sqrt(4 * options.tolerance_mm / r);
        int q = std::max(3, static_cast<int>(std::ceil(0.5 * M_PI / std::min(dpsi, 0.5))));
        for (int j = 1; j < q; ++j) {
          double psi = 0.5 * M_PI * j / q;
          std::vector<int> ring =
              s.Ring(RingPoints(head0 + a * std::sin(psi) * in.f.t, in.f, r * std::cos(psi), n));
          s.Strip(prev, ring, i);
          prev = ring;
        }
        s.Fan(prev, s.Vertex(head0 + a * in.f.t), i);
        break;
      }
      case FittingType::kTee:
        EmitTee(s, i);
        break;
    }
  }

  // The tee's bore: union of the run and branch cylinders (CGAL corefinement).
  void EmitTee(Sink& s, int i) const {
    const network::Fitting& f = route->network().fittings[i];
    const network::FittingGeom& g = route->fittings()[i];
    const network::Joint& in = route->joints()[i];
    const network::Joint& out = route->joints()[i + 1];
    const network::Tee& spec = *f.get<network::Tee>();
    const double r_run = in.bore_radius, r_b = spec.branch.bore_radius_mm();
    const double C = spec.center_to_end_mm, M = spec.outlet_mm;
    const Vec3 run_end = g.tee_center + C * g.run_dir;
    const Vec3 branch_end = g.tee_center + M * g.branch_dir;

    std::vector<Vec3> run_a = s.JointRingPoints(i);
    std::vector<Vec3> run_b =
        spec.follow_branch ? RingPoints(run_end, in.f, r_run, n) : s.JointRingPoints(i + 1);
    Frame bf;
    if (spec.follow_branch) {
      bf = out.f;
    } else {
      bf.t = g.branch_dir;
      bf.e1 = g.run_dir;
      bf.e2 = bf.t.cross(bf.e1);
    }
    std::vector<Vec3> br_b =
        spec.follow_branch ? s.JointRingPoints(i + 1) : RingPoints(branch_end, bf, r_b, n);
    std::vector<Vec3> br_a = RingPoints(g.tee_center, bf, r_b, n);

    Mesh run = ClosedTube(run_a, in.p, run_b, run_end);
    Mesh branch = ClosedTube(br_a, g.tee_center, br_b, branch_end);
    Mesh tee;
    if (!PMP::corefine_and_compute_union(run, branch, tee))
      throw InternalError("bore mesh: the union of the tee's run and branch failed at route[" +
                          std::to_string(i) + "]");
    // Equal run and branch bores are tangent at the sides: rounding the exact intersection
    // there can leave zero-length edges; collapse them.
    PMP::remove_degenerate_faces(tee);
    tee.collect_garbage();

    std::vector<PortPlane> planes = {{in.p, -in.f.t, r_run, false},
                                     {run_end, g.run_dir, r_run, spec.follow_branch},
                                     {branch_end, g.branch_dir, r_b, !spec.follow_branch}};
    std::map<std::array<double, 3>, int> shared;
    auto share = [&](int j) {
      for (int v : s.JointRing(j)) {
        const Vec3& p = s.mesh.vertices[v];
        shared[{p.x(), p.y(), p.z()}] = v;
      }
    };
    share(i);
    share(i + 1);
    // CGAL's corefinement returns its faces in an order that varies from run to run (it hashes
    // addresses): copy them in a canonical order (by their vertices' co-ordinates, each face
    // started at its smallest vertex, orientation kept) so the mesh files are byte-identical.
    std::vector<std::pair<std::array<std::array<double, 3>, 3>, FI>> ordered;
    for (FI face : tee.faces()) {
      std::array<std::array<double, 3>, 3> key;
      int k = 0;
      for (VI v : CGAL::vertices_around_face(tee.halfedge(face), tee)) {
        const Point& p = tee.point(v);
        key[k++] = {p.x(), p.y(), p.z()};
      }
      const int first = static_cast<int>(std::min_element(key.begin(), key.end()) - key.begin());
      std::rotate(key.begin(), key.begin() + first, key.end());
      ordered.push_back({key, face});
    }
    std::sort(ordered.begin(), ordered.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    std::map<VI, int> vmap;
    for (const auto& [key, face] : ordered) {
      int plane = -1;
      for (int k = 0; k < 3 && plane < 0; ++k) {
        bool on = true;
        for (VI v : CGAL::vertices_around_face(tee.halfedge(face), tee)) {
          Vec3 p = V(tee.point(v));
          on = on && std::abs(planes[k].n.dot(p - planes[k].c)) < 1e-7 * (1 + planes[k].r) &&
               (p - planes[k].c).norm() <= planes[k].r * (1 + 1e-9) + 1e-9;
        }
        if (on) plane = k;
      }
      if (plane >= 0 && !planes[plane].keep) continue;  // replaced by the joint
      s.CopyFace(tee, face, vmap, shared, i, plane >= 0);
    }
  }

  TriangleMesh BuildFittingMesh(int i) const {
    Sink s(*route, n);
    EmitFitting(s, i);
    const auto& joints = route->joints();
    s.Disc(s.JointRing(i), joints[i].p, false, i, true);
    if (route->network().fittings[i].type() != FittingType::kCap)
      s.Disc(s.JointRing(i + 1), joints[i + 1].p, true, i, true);
    return std::move(s.mesh);
  }

  TriangleMesh BuildRouteMesh() const {
    Sink s(*route, n);
    const int count = static_cast<int>(route->fittings().size());
    // Reserve what the rings need (tees and caps add a little more).
    size_t rings = route->joints().size();
    for (const auto& seg : route->segments())
      if (seg.kind == network::Segment::Kind::kArc) rings += ArcSteps(seg);
    s.Reserve(rings * n + 1024, 2 * rings * n + 2 * n + 1024);
    for (int i = 0; i < count; ++i) EmitFitting(s, i);
    const auto& joints = route->joints();
    s.Disc(s.JointRing(0), joints[0].p, false, 0, true);
    if (route->network().fittings.back().type() != FittingType::kCap)
      s.Disc(s.JointRing(count), joints[count].p, true, count - 1, true);
    return std::move(s.mesh);
  }

  void BuildQueries() const {
    std::call_once(tree_once, [&] {
      const TriangleMesh& t = route_mesh;
      wall.reserve(t.faces.size());
      for (size_t i = 0; i < t.faces.size(); ++i) {
        if (t.face_port[i]) continue;
        const auto& f = t.faces[i];
        wall.emplace_back(P(t.vertices[f[0]]), P(t.vertices[f[1]]), P(t.vertices[f[2]]));
        wall_fitting.push_back(t.face_fitting[i]);
      }
      tree = std::make_unique<Tree>(wall.begin(), wall.end());
      tree->accelerate_distance_queries();
      route_surface = ToSurfaceMesh(t);
      inside = std::make_unique<CGAL::Side_of_triangle_mesh<Mesh, K>>(route_surface);
    });
  }
};

namespace {

MeshStats StatsOf(const Mesh& m);

MeshStats StatsOf(const TriangleMesh& t) {
  Mesh m;
  try {
    m = ToSurfaceMesh(t);
  } catch (const InternalError&) {
    MeshStats bad;
    bad.vertices = t.vertices.size();
    bad.faces = t.faces.size();
    return bad;  // not manifold, not closed
  }
  return StatsOf(m);
}

MeshStats StatsOf(const Mesh& m) {
  MeshStats st;
  st.vertices = m.number_of_vertices();
  st.faces = m.number_of_faces();
  st.closed = CGAL::is_closed(m);
  // A vertex is manifold when one umbrella (the halfedges around it from its halfedge) reaches
  // every halfedge that points at it. (PMP::is_non_manifold_vertex is linear per call.)
  std::vector<int> into(m.number_of_vertices(), 0);
  for (auto h : m.halfedges()) ++into[m.target(h).idx()];
  st.manifold = true;
  for (VI v : m.vertices()) {
    if (m.halfedge(v) == Mesh::null_halfedge()) continue;
    int umbrella = 0;
    for (auto h : CGAL::halfedges_around_target(m.halfedge(v), m)) {
      (void)h;
      ++umbrella;
    }
    if (umbrella != into[v.idx()]) st.manifold = false;
  }
  if (st.closed && st.faces > 0) {
    st.outward = PMP::is_outward_oriented(m);
    st.volume_mm3 = PMP::volume(m);
  }
  st.area_mm2 = PMP::area(m);
  auto port = m.property_map<FI, bool>("f:port");
  if (port.second)
    for (FI f : m.faces())
      if (port.first[f]) st.port_area_mm2 += PMP::face_area(f, m);
  return st;
}

}  // namespace

Bore::Bore(const Route& route, MeshOptions options) : impl_(std::make_unique<Impl>()) {
  if (!(options.tolerance_mm > 0) || !std::isfinite(options.tolerance_mm))
    PC_DEMAND(false, "a positive tessellation tolerance (the options check it)");
  impl_->route = &route;
  impl_->options = options;
  double r_max = 0;
  for (const auto& j : route.joints()) r_max = std::max(r_max, j.bore_radius);
  for (const auto& f : route.network().fittings)
    if (const network::Tee* t = f.get<network::Tee>())
      r_max = std::max(r_max, t->branch.bore_radius_mm());
  // Ring polygon sagitta within half the tolerance (the other half goes along arcs).
  double half = 0.5 * options.tolerance_mm;
  double dth = 2 * std::acos(std::max(-1.0, 1 - half / r_max));
  impl_->n = std::max(8, static_cast<int>(std::ceil(2 * M_PI / std::min(dth, M_PI / 4))));
  // Bound the work before doing it: two triangles per ring vertex and ring.
  double rings = static_cast<double>(route.joints().size());
  for (const auto& seg : route.segments())
    if (seg.kind == network::Segment::Kind::kArc) rings += impl_->ArcSteps(seg);
  for (const auto& f : route.network().fittings)
    if (f.type() == FittingType::kCap || f.type() == FittingType::kTee)
      rings += 2 + 0.5 * M_PI / std::sqrt(4 * options.tolerance_mm / f.pipe.bore_radius_mm());
  const double faces = 2.0 * impl_->n * rings;
  if (faces > limits::kMaxMeshFaces)
    throw InputError(route.network().file, {}, "",
                     "the bore mesh at a tessellation tolerance of " +
                         text::ShownNumber(options.tolerance_mm) + " mm would have about " +
                         text::ShownNumber(std::round(faces)) + " triangles (allowed: at most " +
                         text::ShownNumber(limits::kMaxMeshFaces) + "; use a larger tolerance)");
  impl_->route_mesh = impl_->BuildRouteMesh();
  for (size_t i = 0; i < route.fittings().size(); ++i)
    impl_->fitting_trees.push_back(std::make_unique<Impl::FittingTree>());
}

Bore::~Bore() = default;
Bore::Bore(Bore&&) noexcept = default;
Bore& Bore::operator=(Bore&&) noexcept = default;

double Bore::tolerance_mm() const { return impl_->options.tolerance_mm; }
int Bore::ring_vertices() const { return impl_->n; }

MeshStats Bore::FittingStats(int fitting) const {
  return StatsOf(impl_->BuildFittingMesh(fitting));
}
TriangleMesh Bore::FittingMesh(int fitting) const { return impl_->BuildFittingMesh(fitting); }
MeshStats Bore::RouteStats() const { return StatsOf(impl_->route_mesh); }
const TriangleMesh& Bore::RouteMesh() const { return impl_->route_mesh; }

void Bore::BuildTree() const { impl_->BuildQueries(); }

std::optional<RayHit> Bore::Ray(const Vec3& origin, const Vec3& dir) const {
  impl_->BuildQueries();
  K::Ray_3 ray(P(origin), K::Vector_3(dir.x(), dir.y(), dir.z()));
  auto hit = impl_->tree->first_intersection(ray);
  if (!hit) return std::nullopt;
  RayHit out;
  if (const Point* p = boost::get<Point>(&hit->first)) {
    out.point = V(*p);
  } else if (const K::Segment_3* sgm = boost::get<K::Segment_3>(&hit->first)) {
    out.point = V(sgm->source());  // ray lying in a face: its nearest point
  }
  out.distance_mm = (out.point - origin).norm();
  out.fitting = impl_->wall_fitting[hit->second - impl_->wall.begin()];
  return out;
}

double Bore::Distance(const Vec3& p) const {
  impl_->BuildQueries();
  return std::sqrt(CGAL::to_double(impl_->tree->squared_distance(P(p))));
}

std::optional<RayHit> Bore::RayNear(const Vec3& origin, const Vec3& dir, int fitting) const {
  K::Ray_3 ray(P(origin), K::Vector_3(dir.x(), dir.y(), dir.z()));
  std::optional<RayHit> best;
  const int n = static_cast<int>(impl_->fitting_trees.size());
  for (int f = std::max(0, fitting - 1); f <= std::min(n - 1, fitting + 1); ++f) {
    const Impl::Tree* tree = impl_->FittingTreeOf(f);
    if (!tree) continue;
    auto hit = tree->first_intersection(ray);
    if (!hit) continue;
    Vec3 pt;
    if (const Point* p = boost::get<Point>(&hit->first))
      pt = V(*p);
    else if (const K::Segment_3* sg = boost::get<K::Segment_3>(&hit->first))
      pt = V(sg->source());
    else
      continue;
    double d = (pt - origin).norm();
    if (!best || d < best->distance_mm) best = RayHit{d, pt, f};
  }
  return best;
}

double Bore::DistanceNear(const Vec3& p, int fitting) const {
  double best = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(impl_->fitting_trees.size());
  for (int f = std::max(0, fitting - 1); f <= std::min(n - 1, fitting + 1); ++f) {
    const Impl::Tree* tree = impl_->FittingTreeOf(f);
    if (tree) best = std::min(best, std::sqrt(CGAL::to_double(tree->squared_distance(P(p)))));
  }
  return best;
}

bool Bore::Inside(const Vec3& p) const {
  impl_->BuildQueries();
  return (*impl_->inside)(P(p)) == CGAL::ON_BOUNDED_SIDE;
}

bool Bore::SupportedMeshPath(const std::string& path, std::string* allowed) {
  if (allowed) *allowed = ".ply, .stl, .off, .obj";
  const std::string ext = text::LowerExtension(path);
  return ext == ".ply" || ext == ".stl" || ext == ".off" || ext == ".obj";
}

void Bore::Write(const std::string& path) const {
  std::string allowed;
  if (!SupportedMeshPath(path, &allowed))
    PC_DEMAND(false,
              path + ": a supported mesh format (the options check it; allowed: " + allowed + ")");
  // A plain copy without the bool property (not every writer handles it).
  Mesh out;
  {
    Mesh full = ToSurfaceMesh(impl_->route_mesh);
    CGAL::copy_face_graph(full, out);
  }
  const std::string ext = text::LowerExtension(path);
  // Binary where the format has it: PLY with doubles, STL with float32 (its format: 50 bytes a
  // triangle, a fifth of the ASCII file; a reader that merges equal points may join a corefined
  // tee's vertices closer than float32 resolves; PLY keeps them apart). OFF and OBJ are text.
  files::AtomicFile file(path);
  std::ostream& os = file.out();
  os.precision(17);
  const auto np = CGAL::parameters::stream_precision(17).use_binary_mode(true);
  if (ext == ".stl") CGAL::IO::set_binary_mode(os);  // CGAL's STL stream writer asks the stream
  bool ok = ext == ".ply"   ? CGAL::IO::write_PLY(os, out, np)
            : ext == ".stl" ? CGAL::IO::write_STL(os, out, np)
            : ext == ".off" ? CGAL::IO::write_OFF(os, out, np)
                            : CGAL::IO::write_OBJ(os, out, np);
  if (!ok) throw OutputError("cannot write the mesh " + path);
  file.Commit();
}

MeshStats Bore::ReadStats(const std::string& path) {
  const std::string ext = text::LowerExtension(path);
  if (ext == ".stl") {
    // STL is a triangle soup (float32 in binary): read as one and measured as one, since points
    // that float32 made equal cannot always be joined into a mesh again.
    std::vector<Point> points;
    std::vector<std::array<std::size_t, 3>> tris;
    if (!CGAL::IO::read_STL(path, points, tris, CGAL::parameters::verbose(false)))
      throw InputError(path, {}, "", "cannot read an STL triangle soup from the file");
    MeshStats st;
    st.vertices = points.size();
    st.faces = tris.size();
    for (const auto& t : tris) {
      const Vec3 a(points[t[0]].x(), points[t[0]].y(), points[t[0]].z());
      const Vec3 b(points[t[1]].x(), points[t[1]].y(), points[t[1]].z());
      const Vec3 c(points[t[2]].x(), points[t[2]].y(), points[t[2]].z());
      st.volume_mm3 += a.dot(b.cross(c)) / 6;
      st.area_mm2 += 0.5 * (b - a).cross(c - a).norm();
    }
    return st;
  }
  Mesh m;
  if (!CGAL::IO::read_polygon_mesh(path, m))
    throw InputError(path, {}, "", "cannot read a mesh from the file");
  return StatsOf(m);
}

}  // namespace pipeclimb::geometry
