// `pipeclimb export NET --mesh F.{ply,stl,off,obj} [--centerline F.csv]`.
#include <cmath>
#include <iostream>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/options.h"
#include "core/limits.h"
#include "geometry/bore.h"

namespace pipeclimb::cli {
namespace {

struct ExportOptions {
  std::string network;
  std::string mesh;
  std::string centerline;
  double tolerance_mm = 0.2;
  double step_mm = 10.0;
};

int SamplesOf(const network::Segment& seg, double step) {
  return std::max(1, static_cast<int>(std::ceil(seg.length / step)));
}

// The centreline streamed into the file: memory does not grow with the route.
void WriteCenterlineCsv(const network::Route& route, double step, std::ostream& os) {
  os.precision(10);
  os << "s_mm,x_mm,y_mm,z_mm,tx,ty,tz,e1x,e1y,e1z,e2x,e2y,e2z,curvature_per_mm,bore_radius_mm,"
        "fitting\n";
  auto row = [&](const network::Pose& p) {
    os << p.s << "," << p.p.x() << "," << p.p.y() << "," << p.p.z() << "," << p.f.t.x() << ","
       << p.f.t.y() << "," << p.f.t.z() << "," << p.f.e1.x() << "," << p.f.e1.y() << ","
       << p.f.e1.z() << "," << p.f.e2.x() << "," << p.f.e2.y() << "," << p.f.e2.z() << ","
       << p.curvature << "," << p.bore_radius << "," << p.fitting << "\n";
  };
  for (const auto& seg : route.segments()) {
    const int n = SamplesOf(seg, step);
    for (int i = 0; i < n; ++i) row(network::SegmentPose(seg, seg.length * i / n));
  }
  const auto& last = route.segments().back();
  row(network::SegmentPose(last, last.length));
}

int RunExport(const ExportOptions& opt) {
  std::string allowed;
  if (opt.mesh.empty() && opt.centerline.empty())
    throw InputError(opt.network, {}, "--mesh/--centerline", "nothing to export: give --mesh F and/or --centerline F.csv");
  if (!opt.mesh.empty() && !geometry::Bore::SupportedMeshPath(opt.mesh, &allowed))
    throw InputError(opt.mesh, {}, "--mesh", "unsupported mesh format (allowed: " + allowed + ")");
  CheckOutputFiles({{"--mesh", opt.mesh}, {"--centerline", opt.centerline}}, {opt.network});
  network::Route route = LoadRoute(opt.network);
  if (!opt.centerline.empty()) {
    double samples = 1;
    for (const auto& seg : route.segments()) samples += SamplesOf(seg, opt.step_mm);
    CheckLimit(samples, limits::kMaxCenterlineSamples, "--step-mm", "centreline samples",
               "use a larger --step-mm");
  }
  if (!opt.mesh.empty()) {
    geometry::Bore bore(route, {opt.tolerance_mm});
    bore.Write(opt.mesh);
    geometry::MeshStats st = bore.RouteStats();
    std::cerr << "pipeclimb: wrote " << opt.mesh << ": " << st.vertices << " vertices, "
              << st.faces << " faces, " << (st.closed ? "closed" : "NOT closed") << ", "
              << (st.manifold ? "manifold" : "NOT manifold") << ", tolerance "
              << opt.tolerance_mm << " mm\n";
  }
  if (!opt.centerline.empty()) {
    files::AtomicFile file(opt.centerline);
    WriteCenterlineCsv(route, opt.step_mm, file.out());
    file.Commit();
    std::cerr << "pipeclimb: wrote " << opt.centerline << "\n";
  }
  return kOk;
}

}  // namespace

void SetupExport(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<ExportOptions>();
  CLI::App* sub = app.add_subcommand(
      "export", "Write the bore surface mesh (PLY, STL, OFF, OBJ) and the sampled centreline with frames (CSV)");
  sub->add_option("network", opt->network, "Network file")->required();
  sub->add_option("--mesh", opt->mesh, "Mesh file; the format follows the extension (.ply .stl .off .obj)");
  sub->add_option("--centerline", opt->centerline, "CSV of the centreline: s, point, frame, curvature, bore radius, fitting");
  sub->add_option("--tolerance-mm", opt->tolerance_mm, "Tessellation tolerance (largest distance from the true bore), mm")
      ->check(Decimal(0.001, 50, End::kClosed, End::kClosed, "mm"));
  sub->add_option("--step-mm", opt->step_mm, "Centreline sample spacing, mm")
      ->check(Decimal(0.01, 1e5, End::kClosed, End::kClosed, "mm"));
  sub->callback([opt, run] { *run = [opt] { return RunExport(*opt); }; });
}

}  // namespace pipeclimb::cli
