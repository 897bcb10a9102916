#include "scene3d/scene3d.h"

#include <openssl/evp.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>

#include "core/errors.h"
#include "core/files.h"
#include "core/format.h"
#include "core/json_write.h"
#include "core/palette.h"
#include "core/text.h"
#include "study/study.h"
#include "verdicts/traverse.h"

namespace pipeclimb::scene3d {
namespace {

using tinygltf::Value;

constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;
constexpr int kUint = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;

// Appends raw bytes to buffer 0 (4-byte aligned) and a view of them; returns the view's index.
int AddView(tinygltf::Model& m, const void* data, size_t bytes, int target) {
  auto& buf = m.buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = buf.size();
  v.byteLength = bytes;
  v.target = target;
  const auto* p = static_cast<const unsigned char*>(data);
  buf.insert(buf.end(), p, p + bytes);
  m.bufferViews.push_back(v);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

// Positions (mm, relative to `origin`) as a float VEC3 accessor with its bounds.
int AddPositions(tinygltf::Model& m, const std::vector<Vec3>& points, const Vec3& origin) {
  std::vector<float> xyz;
  xyz.reserve(points.size() * 3);
  std::vector<double> lo(3, 1e300), hi(3, -1e300);
  for (const Vec3& p : points)
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(p[k] - origin[k]);
      xyz.push_back(f);
      lo[k] = std::min(lo[k], static_cast<double>(f));
      hi[k] = std::max(hi[k], static_cast<double>(f));
    }
  tinygltf::Accessor a;
  a.bufferView = AddView(m, xyz.data(), xyz.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
  a.componentType = kFloat;
  a.type = TINYGLTF_TYPE_VEC3;
  a.count = points.size();
  a.minValues = lo;
  a.maxValues = hi;
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

int AddIndices(tinygltf::Model& m, const std::vector<uint32_t>& idx) {
  tinygltf::Accessor a;
  a.bufferView =
      AddView(m, idx.data(), idx.size() * sizeof(uint32_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  a.componentType = kUint;
  a.type = TINYGLTF_TYPE_SCALAR;
  a.count = idx.size();
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

int AddMaterial(tinygltf::Model& m, const std::string& name, const std::array<double, 3>& rgb,
                double alpha) {
  tinygltf::Material mat;
  mat.name = name;
  mat.pbrMetallicRoughness.baseColorFactor = {rgb[0], rgb[1], rgb[2], alpha};
  mat.pbrMetallicRoughness.metallicFactor = 0;
  mat.pbrMetallicRoughness.roughnessFactor = 0.8;
  mat.alphaMode = alpha < 1 ? "BLEND" : "OPAQUE";
  mat.doubleSided = true;  // the bore is seen from inside as well
  m.materials.push_back(mat);
  return static_cast<int>(m.materials.size()) - 1;
}

int AddMesh(tinygltf::Model& m, const std::string& name, int positions, int indices, int material,
            int mode) {
  tinygltf::Primitive p;
  p.attributes["POSITION"] = positions;
  p.indices = indices;
  p.material = material;
  p.mode = mode;
  tinygltf::Mesh mesh;
  mesh.name = name;
  mesh.primitives.push_back(p);
  m.meshes.push_back(mesh);
  return static_cast<int>(m.meshes.size()) - 1;
}

// A number for the extras, or nothing when it is not finite (JSON has no inf).
void Put(Value::Object& o, const std::string& key, double v) {
  if (std::isfinite(v)) o[key] = Value(v);
}

std::string Str(std::string_view s) { return std::string(s); }

// A string for the glTF JSON, which must be UTF-8 (a file name need not be).
Value Text(const std::string& s) { return Value(text::ValidUtf8(s)); }

}  // namespace

std::array<double, 3> VerdictColor(verdicts::Status s) {
  // The report's colours (core/palette.h) as linear RGB, which glTF's baseColorFactor is.
  auto lin = [](int c) {
    const double v = c / 255.0;
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  };
  const palette::Rgb c = palette::VerdictColor(verdicts::ToString(s));
  return {lin(c[0]), lin(c[1]), lin(c[2])};
}

View GatherView(study::Study& study, double mu_deg, double step_mm) {
  View v;
  v.mu_deg = mu_deg;
  const verdicts::Traversal& t = study.Traverse(mu_deg);
  v.orientation = verdicts::Summarise(study.route(), study.robot(), t);
  const mechanics::OrientationEnvelope& env = study.Envelope(mu_deg, step_mm);
  v.fittings = verdicts::PerFitting(study.route(), study.robot(), t, env.poses);
  v.end_s_mm = t.end_s;
  v.poses = env.poses;
  if (t.failure_pose) v.poses.push_back(*t.failure_pose);
  return v;
}

Vec3 SceneOrigin(const geometry::Bore& bore) {
  const geometry::TriangleMesh& mesh = bore.RouteMesh();
  if (mesh.vertices.empty()) return Vec3::Zero();
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& p : mesh.vertices) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return 0.5 * (lo + hi);
}

std::string Base64(std::string_view in) {
  // OpenSSL's encoder (RFC 4648, padded, no line breaks).
  std::string out(4 * ((in.size() + 2) / 3) + 1, '\0');
  const int n = EVP_EncodeBlock(reinterpret_cast<unsigned char*>(out.data()),
                                reinterpret_cast<const unsigned char*>(in.data()),
                                static_cast<int>(in.size()));
  PC_DEMAND(n >= 0, "OpenSSL encodes base64");
  out.resize(static_cast<size_t>(n));
  return out;
}

namespace {
// Decimals of a picture's numbers: 0.01 mm, 1e-5 for unit vectors and ratios.
double Round(double v, double unit) {
  return std::isfinite(v) ? format::Round(v, static_cast<int>(std::lround(-std::log10(unit)))) : v;
}
void Point(JsonWriter& w, const Vec3& p, double unit) {
  w.BeginArray().Value(Round(p.x(), unit)).Value(Round(p.y(), unit)).Value(Round(p.z(), unit));
  w.EndArray();
}
std::string Hex(const palette::Rgb& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}
}  // namespace

void WriteViewJson(std::ostream& os, const network::Route& route, const robot::Robot& robot,
                   const geometry::Bore& bore, const std::vector<View>& views,
                   const std::vector<std::string>& labels, std::string_view glb) {
  PC_DEMAND(labels.size() == views.size(), "a label for every view");
  const Vec3 origin = SceneOrigin(bore);
  constexpr double kMm = 0.01, kUnit = 1e-5;
  JsonWriter w(os);
  w.BeginObject(true);
  w.Field("format", "pipeclimb-view3d/1");
  w.Key("origin_mm");
  Point(w, origin, 1e-9);
  w.Key("robot").BeginObject(true);
  w.Field("chassis_circumradius_mm", robot.chassis_circumradius_mm);
  w.Field("chassis_length_mm", robot.chassis_length_mm);
  w.Field("chassis_sides", robot.chassis_sides);
  w.Field("module_length_mm", robot.module_length_mm);
  w.Field("free_radius_mm", robot.free_radius_mm);
  w.Field("stroke_mm", robot.stroke_mm);
  w.EndObject();
  w.Key("track_colors").BeginArray();
  for (int i = 0; i < 3; ++i) w.Value(Hex(palette::TrackColor(i)));
  w.EndArray();
  w.Key("orientations").BeginArray();
  const double half = 0.5 * robot.module_length_mm;
  for (size_t v = 0; v < views.size(); ++v) {
    const View& view = views[v];
    const verdicts::Orientation& o = view.orientation;
    w.BeginObject(true);
    w.Field("label", labels[v]);
    w.Field("mu_deg", view.mu_deg);
    w.Field("verdict", std::string(verdicts::ToString(o.verdict)));
    w.Field("reach_mm", Round(o.reach_mm, kMm));
    w.Field("end_s_mm", Round(view.end_s_mm, kMm));
    w.Key("failure");
    if (const mechanics::PoseState* stop = view.stop()) {
      const verdicts::Verdict& f = *o.first_failure;
      w.BeginObject(true);
      w.Field("check", std::string(f.name()));
      w.Field("s_mm", Round(f.s_mm, kMm));
      w.Field("index", f.index);
      w.Field("message", text::ValidUtf8(f.message));
      w.Key("point_mm");
      Point(w, stop->center_W - origin, kMm);
      w.Field("bore_radius_mm", Round(route.At(f.s_mm).bore_radius, kMm));
      w.EndObject();
    } else {
      w.Null();
    }
    w.Key("fittings").BeginArray();
    for (const verdicts::FittingVerdict& f : view.fittings) {
      w.BeginObject(true);
      w.Field("verdict", std::string(verdicts::ToString(f.status)));
      if (f.poses > 0 && std::isfinite(f.worst_normalised)) {
        w.Field("worst_check", std::string(verdicts::ToString(f.worst_check)));
        w.Field("worst_margin", Round(f.worst_margin, kUnit));
        w.Field("worst_unit", std::string(verdicts::UnitOf(f.worst_check)));
        w.Field("worst_normalised", Round(f.worst_normalised, kUnit));
      }
      if (f.failure) w.Field("failure", text::ValidUtf8(f.failure_message));
      w.EndObject();
    }
    w.EndArray();
    w.Key("poses").BeginObject(true);
    w.Key("s").BeginArray();
    for (const auto& p : view.poses) w.Value(Round(p.s, kMm));
    w.EndArray();
    w.Key("c").BeginArray();
    for (const auto& p : view.poses) Point(w, p.center_W - origin, kMm);
    w.EndArray();
    w.Key("t").BeginArray();
    for (const auto& p : view.poses) Point(w, p.body_W.t, kUnit);
    w.EndArray();
    w.Key("u").BeginArray();
    for (const auto& p : view.poses) {
      w.BeginArray();
      for (int i = 0; i < 3; ++i) Point(w, p.u_W[i], kUnit);
      w.EndArray();
    }
    w.EndArray();
    // The track surface's radius at each module's rear and front end (the bar is straight
    // between its linkages), as the frames draw it.
    w.Key("rho").BeginArray();
    for (const auto& p : view.poses) {
      w.BeginArray();
      for (int i = 0; i < 3; ++i) {
        auto rho = [&](double x) {
          return robot.free_radius_mm - mechanics::BarCompression(robot, p.modules[i], x);
        };
        w.BeginArray().Value(Round(rho(-half), kMm)).Value(Round(rho(half), kMm)).EndArray();
      }
      w.EndArray();
    }
    w.EndArray();
    w.EndObject();
    w.EndObject();
  }
  w.EndArray();
  w.Field("glb_base64", Base64(glb));
  w.EndObject();
}

namespace {
void WriteGlbTo(std::ostream& out, const network::Route& route, const geometry::Bore& bore,
                const View& view) {
  const geometry::TriangleMesh& mesh = bore.RouteMesh();
  const auto& fittings = route.network().fittings;
  PC_DEMAND(view.fittings.size() == fittings.size(), "a verdict for every fitting of the route");
  const Vec3 origin = SceneOrigin(bore);

  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "pipeclimb (tinygltf)";
  m.buffers.resize(1);
  // Positions (12 bytes a vertex, a few shared between fittings) and indices (12 a face).
  m.buffers[0].data.reserve(mesh.vertices.size() * 13 + mesh.faces.size() * 12 + 4096);

  // Materials as they are first used (an unused one is a validator notice): one per verdict.
  int material[4] = {-1, -1, -1, -1};
  auto bore_material = [&](verdicts::Status st) {
    int& k = material[static_cast<int>(st)];
    if (k < 0) k = AddMaterial(m, "bore " + Str(verdicts::ToString(st)), VerdictColor(st), 0.45);
    return k;
  };

  // Root: mm relative to `origin` -> metres with +Y up: (x, y, z) -> (x, z, -y) / 1000.
  tinygltf::Node root;
  root.name = "network";
  const double s = 1e-3;
  // Column-major: columns are the images of x, y, z and the translation.
  root.matrix = {
      s, 0, 0, 0, 0, 0, -s, 0, 0, s, 0, 0, s * origin.x(), s * origin.z(), -s * origin.y(), 1};
  {
    Value::Object ex;
    ex["name"] = Text(route.network().name);
    ex["file"] = Text(route.network().file);
    ex["units"] = Value(std::string("mm (children), metres with +Y up (scene)"));
    ex["mu_deg"] = Value(view.mu_deg);
    ex["mu_zero"] = Text(route.mu_reference());
    ex["verdict"] = Value(Str(verdicts::ToString(view.orientation.verdict)));
    Put(ex, "reach_mm", view.orientation.reach_mm);
    ex["complete"] = Value(view.orientation.complete);
    Value::Array o;
    for (int k = 0; k < 3; ++k) o.push_back(Value(origin[k]));
    ex["origin_mm"] = Value(o);
    root.extras = Value(ex);
  }
  std::vector<int> children;

  // One node per fitting: its faces of the route mesh, re-indexed.
  std::vector<std::vector<uint32_t>> faces_of(fittings.size());
  {
    std::vector<size_t> count(fittings.size(), 0);
    for (int fit : mesh.face_fitting)
      if (fit >= 0 && fit < static_cast<int>(count.size())) ++count[fit];
    for (size_t i = 0; i < count.size(); ++i) faces_of[i].reserve(3 * count[i]);
  }
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const int fit = mesh.face_fitting[f];
    PC_DEMAND(fit >= 0 && fit < static_cast<int>(fittings.size()), "face of a route fitting");
    for (int k = 0; k < 3; ++k) faces_of[fit].push_back(static_cast<uint32_t>(mesh.faces[f][k]));
  }
  std::vector<int> local(mesh.vertices.size(), -1);
  for (size_t i = 0; i < fittings.size(); ++i) {
    const network::Fitting& fit = fittings[i];
    const verdicts::FittingVerdict& fv = view.fittings[i];
    std::vector<Vec3> pts;
    std::vector<uint32_t> idx;
    idx.reserve(faces_of[i].size());
    for (uint32_t g : faces_of[i]) {
      if (local[g] < 0) {
        local[g] = static_cast<int>(pts.size());
        pts.push_back(mesh.vertices[g]);
      }
      idx.push_back(static_cast<uint32_t>(local[g]));
    }
    for (uint32_t g : faces_of[i]) local[g] = -1;
    const std::string name =
        "route[" + std::to_string(i) + "] " + Str(network::ToString(fit.type()));
    tinygltf::Node node;
    node.name = text::ValidUtf8(name);
    if (!idx.empty())
      node.mesh = AddMesh(m, name, AddPositions(m, pts, origin), AddIndices(m, idx),
                          bore_material(fv.status), TINYGLTF_MODE_TRIANGLES);
    Value::Object ex;
    ex["index"] = Value(static_cast<int>(i));
    ex["type"] = Value(Str(network::ToString(fit.type())));
    ex["description"] = Text(fit.Describe());
    const auto& g = route.fittings()[i];
    ex["s_from_mm"] = Value(g.s0);
    ex["s_to_mm"] = Value(g.s1);
    ex["bore_mm"] = Value(fit.pipe.id_mm);
    Value::Object dims;
    for (const auto& d : fit.dims) dims[d.name + "_mm"] = Value(d.mm);
    ex["dimensions"] = Value(dims);
    if (!fit.source.empty()) ex["source"] = Text(fit.source);
    ex["verdict"] = Value(Str(verdicts::ToString(fv.status)));
    ex["poses"] = Value(fv.poses);
    if (fv.poses > 0 && std::isfinite(fv.worst_normalised)) {
      ex["worst_check"] = Value(Str(verdicts::ToString(fv.worst_check)));
      Put(ex, "worst_margin", fv.worst_margin);
      ex["worst_unit"] = Value(Str(verdicts::UnitOf(fv.worst_check)));
      Put(ex, "worst_normalised", fv.worst_normalised);
      Put(ex, "worst_s_mm", fv.worst_s_mm);
    }
    if (fv.failure) ex["failure"] = Text(fv.failure_message);
    node.extras = Value(ex);
    m.nodes.push_back(node);
    children.push_back(static_cast<int>(m.nodes.size()) - 1);
  }

  // The body centre's path within the reach.
  if (view.poses.size() >= 2) {
    std::vector<Vec3> path;
    for (const mechanics::PoseState& p : view.poses) path.push_back(p.center_W);
    std::vector<uint32_t> idx(path.size());
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<uint32_t>(i);
    tinygltf::Node node;
    node.name = "body path";
    node.mesh =
        AddMesh(m, "body path", AddPositions(m, path, origin), AddIndices(m, idx),
                AddMaterial(m, "body path", {0.0, 0.05, 0.2}, 1.0), TINYGLTF_MODE_LINE_STRIP);
    Value::Object ex;
    ex["mu_deg"] = Value(view.mu_deg);
    ex["from_s_mm"] = Value(view.poses.front().s);
    ex["to_s_mm"] = Value(view.poses.back().s);
    ex["points"] = Value(static_cast<int>(path.size()));
    node.extras = Value(ex);
    m.nodes.push_back(node);
    children.push_back(static_cast<int>(m.nodes.size()) - 1);
  }

  // The first failure: an octahedron at the body centre where the robot stops.
  if (const mechanics::PoseState* stop = view.stop()) {
    const verdicts::Verdict& f = *view.orientation.first_failure;
    const double r = 0.3 * route.At(f.s_mm).bore_radius;
    const std::vector<Vec3> pts = {Vec3(r, 0, 0),  Vec3(-r, 0, 0), Vec3(0, r, 0),
                                   Vec3(0, -r, 0), Vec3(0, 0, r),  Vec3(0, 0, -r)};
    const std::vector<uint32_t> idx = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4,
                                       2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
    tinygltf::Node node;
    node.name = "first failure";
    node.mesh = AddMesh(m, "first failure", AddPositions(m, pts, Vec3::Zero()), AddIndices(m, idx),
                        AddMaterial(m, "first failure", VerdictColor(verdicts::Status::kFail), 1.0),
                        TINYGLTF_MODE_TRIANGLES);
    const Vec3 at = stop->center_W - origin;
    node.translation = {at.x(), at.y(), at.z()};
    Value::Object ex;
    ex["check"] = Value(Str(f.name()));
    Put(ex, "margin", f.margin);
    ex["unit"] = Text(f.unit);
    ex["s_mm"] = Value(f.s_mm);
    ex["index"] = Value(f.index);
    ex["message"] = Text(f.message);
    ex["mu_deg"] = Value(view.mu_deg);
    node.extras = Value(ex);
    m.nodes.push_back(node);
    children.push_back(static_cast<int>(m.nodes.size()) - 1);
  }

  root.children = children;
  m.nodes.push_back(root);
  tinygltf::Scene scene;
  scene.name = text::ValidUtf8(route.network().name);
  scene.nodes = {static_cast<int>(m.nodes.size()) - 1};
  m.scenes.push_back(scene);
  m.defaultScene = 0;

  tinygltf::TinyGLTF writer;
  PC_DEMAND(writer.WriteGltfSceneToStream(&m, out, false, true), "tinygltf writes the GLB");
}
}  // namespace

std::string GlbBytes(const network::Route& route, const geometry::Bore& bore, const View& view) {
  std::ostringstream os;
  WriteGlbTo(os, route, bore, view);
  return os.str();
}

void WriteGlb(const network::Route& route, const geometry::Bore& bore, const View& view,
              const std::string& path) {
  // Streamed into the file: a 1,000-fitting route's GLB is ~70 MB.
  files::AtomicFile file(path);
  WriteGlbTo(file.out(), route, bore, view);
  file.Commit();
}

}  // namespace pipeclimb::scene3d
