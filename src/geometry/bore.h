// The bore: the pipe's inner wall as triangle meshes (one per fitting and one for the whole
// route), with an AABB tree for ray, distance and inside queries (docs/model.md §1, §6).
//
// CGAL lives only in bore.cpp; this header exposes plain Eigen types. Units: millimetres.
// Every vertex lies on the true surface and every point of the mesh is within `tolerance_mm` of
// it (inside it along cross-section chords and at an arc's extrados, outside it at an intrados).
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "network/route.h"

namespace pipeclimb::geometry {

using Vec3 = Eigen::Vector3d;

struct MeshOptions {
  /// Largest distance between the mesh and the true bore surface (chord sagitta), mm.
  double tolerance_mm = 0.2;
};

struct MeshStats {
  size_t vertices = 0;
  size_t faces = 0;
  bool closed = false;    ///< no border edges
  bool manifold = false;  ///< no non-manifold vertices
  bool outward = false;   ///< faces oriented with normals out of the bore volume
  double volume_mm3 = 0;  ///< enclosed volume (meaningful when closed)
  double area_mm2 = 0;
  double port_area_mm2 = 0;  ///< area of the planar end faces (ports) of the mesh
};

struct RayHit {
  double distance_mm = 0;
  Vec3 point = Vec3::Zero();
  int fitting = -1;
};

/// A mesh as plain arrays (for rendering and tests).
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> faces;
  std::vector<int> face_fitting;  ///< route index of the fitting each face belongs to
  std::vector<bool> face_port;    ///< true for planar end faces (pipe ends, branch openings)
};

class Bore {
 public:
  /// Meshes every fitting of the route, which must outlive the Bore (it is referred to, not
  /// copied). Throws InputError when the mesh would exceed limits::kMaxMeshFaces, and
  /// InternalError on an internal meshing failure.
  explicit Bore(const network::Route& route, MeshOptions options = {});
  ~Bore();
  Bore(Bore&&) noexcept;
  Bore& operator=(Bore&&) noexcept;

  double tolerance_mm() const;
  /// Vertices per cross-section ring (the same everywhere so that joints match).
  int ring_vertices() const;

  /// The closed mesh of one fitting: its wall plus planar discs over its ends (ports).
  MeshStats FittingStats(int fitting) const;
  TriangleMesh FittingMesh(int fitting) const;
  /// The whole route as one closed mesh: walls joined at every joint, ports only at open ends.
  MeshStats RouteStats() const;
  const TriangleMesh& RouteMesh() const;
  size_t face_count() const { return RouteMesh().faces.size(); }

  /// First wall hit of the ray origin + t dir (t > 0), ignoring ports. Builds the AABB tree on
  /// first use.
  std::optional<RayHit> Ray(const Vec3& origin, const Vec3& dir) const;
  /// Distance from p to the nearest wall face.
  double Distance(const Vec3& p) const;

  /// First wall hit of the ray among fitting `fitting` and its two neighbours, using one small
  /// AABB tree per fitting (built on first use): the fast way to cast the short rays of the
  /// suspension model, which never leave the neighbourhood of the pose.
  std::optional<RayHit> RayNear(const Vec3& origin, const Vec3& dir, int fitting) const;
  /// Distance from p to the nearest wall face of fitting `fitting` and its neighbours.
  double DistanceNear(const Vec3& p, int fitting) const;
  /// Is p inside the route's closed bore mesh?
  bool Inside(const Vec3& p) const;
  /// Builds the query structures now (otherwise built on first query).
  void BuildTree() const;

  /// Writes the route mesh; the format follows the extension (.ply, .stl, .off, .obj).
  /// Writes to a temporary file and renames it, so a failed write leaves nothing behind.
  void Write(const std::string& path) const;

  /// Is the extension a mesh format Write() supports? Fills `allowed` with the list.
  static bool SupportedMeshPath(const std::string& path, std::string* allowed);
  /// Reads a mesh file back (for tests and `export` checks); STL as a triangle soup (its closed
  /// and manifold are then not known: false).
  static MeshStats ReadStats(const std::string& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pipeclimb::geometry
