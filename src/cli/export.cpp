// `pipeclimb export NET --mesh F.{ply,stl,off,obj,glb} [--mu DEG] [--centerline F.csv]`.
#include <iostream>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/options.h"
#include "core/limits.h"
#include "core/text.h"
#include "records/records.h"
#include "scene3d/scene3d.h"

namespace pipeclimb::cli {
namespace {

struct ExportOptions {
  std::string network;
  std::string mesh;
  std::string centerline;
  double tolerance_mm = 0.2;
  double step_mm = 10.0;
  double mu_deg = 30;
};

bool IsGlb(const std::string& path) { return text::LowerExtension(path) == ".glb"; }

int RunExport(const ExportOptions& opt) {
  std::string allowed;
  if (opt.mesh.empty() && opt.centerline.empty())
    throw InputError(opt.network, {}, "--mesh/--centerline",
                     "nothing to export: give --mesh F and/or --centerline F.csv");
  if (!opt.mesh.empty() && !IsGlb(opt.mesh) &&
      !geometry::Bore::SupportedMeshPath(opt.mesh, &allowed))
    throw InputError(opt.mesh, {}, "--mesh",
                     "unsupported mesh format (allowed: " + allowed + ", .glb)");
  CheckOutputFiles({{"--mesh", opt.mesh}, {"--centerline", opt.centerline}}, {opt.network});
  study::Options so;
  so.tolerance_mm = opt.tolerance_mm;
  study::Study study(opt.network, robot::DefaultRobot(), so);
  NoteInput(study);
  if (!opt.centerline.empty())
    CheckLimit(records::CenterlineSamples(study.route(), opt.step_mm),
               limits::kMaxCenterlineSamples, "--step-mm", "centreline samples",
               "use a larger --step-mm");
  if (!opt.mesh.empty()) {
    const geometry::Bore& bore = study.bore();
    if (IsGlb(opt.mesh)) {
      // A scene, not just a mesh: each fitting a node coloured by its verdict at --mu, the body
      // path and the first failure (docs/formats.md, "GLB").
      const scene3d::View view = scene3d::GatherView(study, opt.mu_deg);
      scene3d::WriteGlb(study.route(), bore, view, opt.mesh);
      std::cerr << "pipeclimb: wrote " << opt.mesh << ": " << study.network().fittings.size()
                << " fittings, " << bore.face_count() << " faces, tolerance " << opt.tolerance_mm
                << " mm; verdicts at mu " << opt.mu_deg
                << " deg: " << verdicts::ToString(view.orientation.verdict) << "\n";
    } else {
      bore.Write(opt.mesh);
      const geometry::MeshStats st = bore.RouteStats();
      std::cerr << "pipeclimb: wrote " << opt.mesh << ": " << st.vertices << " vertices, "
                << st.faces << " faces, " << (st.closed ? "closed" : "NOT closed") << ", "
                << (st.manifold ? "manifold" : "NOT manifold") << ", tolerance " << opt.tolerance_mm
                << " mm\n";
    }
  }
  if (!opt.centerline.empty()) {
    files::AtomicFile file(opt.centerline);
    records::WriteCenterlineCsv(file.out(), study.route(), opt.step_mm);
    file.Commit();
    std::cerr << "pipeclimb: wrote " << opt.centerline << "\n";
  }
  return kOk;
}

}  // namespace

void SetupExport(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<ExportOptions>();
  CLI::App* sub =
      app.add_subcommand("export",
                         "Write the bore surface mesh (PLY, STL, OFF, OBJ; GLB with the "
                         "verdicts) and the "
                         "sampled centreline with frames (CSV)");
  sub->add_option("network", opt->network, "Network file")->required();
  sub->add_option("--mesh", opt->mesh,
                  "Mesh file; the format follows the extension (.ply .stl .off .obj .glb)");
  sub->add_option("--mu", opt->mu_deg,
                  "GLB: the insertion roll whose verdicts colour the fittings, deg (default 30)")
      ->check(Decimal(-360, 360, End::kClosed, End::kClosed, "deg"));
  sub->add_option("--centerline", opt->centerline,
                  "CSV of the centreline: s, point, frame, curvature, bore radius, fitting");
  sub->add_option("--tolerance-mm", opt->tolerance_mm,
                  "Tessellation tolerance (largest distance from the true bore), mm")
      ->check(Decimal(0.001, 50, End::kClosed, End::kClosed, "mm"));
  sub->add_option("--step-mm", opt->step_mm, "Centreline sample spacing, mm")
      ->check(Decimal(0.01, 1e5, End::kClosed, End::kClosed, "mm"));
  sub->callback([opt, run] { *run = [opt] { return RunExport(*opt); }; });
}

}  // namespace pipeclimb::cli
