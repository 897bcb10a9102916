// PCF import: geometry read back two ways (the importer vs the file's own END/CENTRE-POINTs read
// here), round trips through the network file, dialects, and located errors.
#include "pcf/pcf.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/files.h"
#include "core/limits.h"
#include "network/route.h"
#include "support/test_networks.h"

using namespace pipeclimb;
using namespace pipeclimb::network;
using namespace pipeclimb::pcf;
using pipeclimb::pcf::Import;
using PcfImport = pipeclimb::pcf::Import;
using PcfOptions = pipeclimb::pcf::Options;
using pipeclimb::testing::SourcePath;

namespace {

std::string Slurp(const std::string& path) {
  return files::ReadInputFile(path, "PCF file", limits::kMaxNetworkBytes);
}

PcfImport ImportFile(const std::string& rel, PcfOptions opt = {}) {
  return ImportPcf(Slurp(SourcePath(rel)), rel, opt);
}

// The file's corners, read independently of the importer: record line -> (turn deg, R mm).
struct Corner {
  double deg = 0, radius = 0;
  Vec3 ep1, ep2, cp;
};
std::map<int, Corner> CornersOf(const std::string& text, double scale) {
  std::map<int, Corner> out;
  std::istringstream in(text);
  std::string line, kw;
  int no = 0, rec = 0;
  std::vector<Vec3> eps;
  std::optional<Vec3> cp;
  auto close = [&] {
    if ((kw == "ELBOW" || kw == "BEND") && eps.size() == 2 && cp) {
      Vec3 a = eps[0] - *cp, b = eps[1] - *cp;
      double inner = std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
      double theta = M_PI - inner;
      out[rec] = {theta * 180 / M_PI, 0.5 * (a.norm() + b.norm()) / std::tan(theta / 2), eps[0],
                  eps[1], *cp};
    }
    eps.clear();
    cp.reset();
  };
  while (std::getline(in, line)) {
    ++no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string tok;
    if (!(ls >> tok)) continue;
    if (line[0] != ' ' && line[0] != '\t') {
      close();
      kw = tok;
      rec = no;
      continue;
    }
    if (tok == "END-POINT" || tok == "CENTRE-POINT") {
      Vec3 p;
      ls >> p.x() >> p.y() >> p.z();
      p *= scale;
      if (tok == "END-POINT")
        eps.push_back(p);
      else
        cp = p;
    }
  }
  close();
  return out;
}

// Largest distance between the joints of two routes.
double MaxJointGap(const Route& a, const Route& b) {
  REQUIRE(a.joints().size() == b.joints().size());
  double m = 0;
  for (size_t i = 0; i < a.joints().size(); ++i)
    m = std::max(m, (a.joints()[i].p - b.joints()[i].p).norm());
  return m;
}

void CheckBendsMatchGeometry(const PcfImport& imp, const std::map<int, Corner>& corners,
                             int* checked) {
  for (const auto& f : imp.network.fittings) {
    if (f.type() != FittingType::kBend) continue;
    if (f.source.find("kink") != std::string::npos || f.source.find("raised") != std::string::npos)
      continue;
    auto it = corners.find(f.loc.line);
    if (it == corners.end()) continue;  // a junction or angle valve read as a bend
    INFO("bend from line " << f.loc.line << ": " << f.source);
    CHECK(f.arc()->angle_deg == Approx(it->second.deg).margin(0.05));
    CHECK(f.arc()->radius_mm == Approx(it->second.radius).margin(0.05 + 1e-4 * it->second.radius));
    ++*checked;
  }
}

}  // namespace

TEST_CASE("PCF elbows in every plane orientation have the angle and radius of their corner",
          "[pcf]") {
  PcfImport imp = ImportFile("tests/pcf/elbow-planes.pcf");
  const Network& net = imp.network;
  REQUIRE(net.fittings.size() == 15);
  auto corners = CornersOf(Slurp(SourcePath("tests/pcf/elbow-planes.pcf")), 1.0);
  int checked = 0;
  CheckBendsMatchGeometry(imp, corners, &checked);
  CHECK(checked == 7);
  // The hand-made file: six 90° LR elbows (R 381) and a 30° 5D bend (R 1270), no warnings.
  int n90 = 0;
  for (const auto& f : net.fittings)
    if (f.type() == FittingType::kBend && std::abs(f.arc()->angle_deg - 90) < 1e-3) {
      ++n90;
      CHECK(f.arc()->radius_mm == Approx(381).margin(1e-3));
    }
  CHECK(n90 == 5);
  CHECK(net.warnings.empty());
  // Each elbow's plane: the normal a x b of the corner legs, against the route's arc binormal.
  Route route(net);
  int arcs = 0;
  for (const auto& seg : route.segments()) {
    if (seg.kind != Segment::Kind::kArc) continue;
    const Corner& c = corners.at(net.fittings[seg.fitting].loc.line);
    Vec3 normal = (c.ep1 - c.cp).cross(c.ep2 - c.cp).normalized();
    CHECK(std::abs(std::abs(seg.binormal.dot(normal)) - 1) < 1e-9);
    ++arcs;
  }
  CHECK(arcs == 7);
  // The centreline passes through every elbow's end points (read here from the file).
  for (const auto& [line, c] : corners)
    for (const Vec3& ep : {c.ep1, c.ep2}) {
      double best = 1e300;
      for (const auto& j : route.joints()) best = std::min(best, (j.p - ep).norm());
      INFO("elbow at line " << line);
      CHECK(best < 0.01);
    }
  CHECK(imp.max_deviation_mm < 0.01);
}

TEST_CASE("PCF in INCH with CRLF gives the same route as the MM file", "[pcf]") {
  PcfImport mm = ImportFile("tests/pcf/elbow-planes.pcf");
  PcfImport in = ImportFile("tests/pcf/elbow-planes-inch-crlf.pcf");
  Route a(mm.network), b(in.network);
  CHECK(MaxJointGap(a, b) < 0.01);
  CHECK(a.length() == Approx(b.length()).margin(0.01));
  // Bore 10 in and DN 250 are both NPS 10; the default schedule is 40.
  CHECK(in.network.pipe.nps == "10");
  CHECK(in.network.pipe.schedule == "40");
  CHECK(in.network.pipe.id_mm == Approx(254.508).margin(1e-3));
  auto corners = CornersOf(Slurp(SourcePath("tests/pcf/elbow-planes-inch-crlf.pcf")), 25.4);
  int checked = 0;
  CheckBendsMatchGeometry(in, corners, &checked);
  CHECK(checked == 7);
}

TEST_CASE("PCF round trip: import -> network JSON -> the same centreline within 0.01 mm", "[pcf]") {
  for (const char* rel :
       {"tests/pcf/elbow-planes.pcf", "tests/pcf/tee-reducer.pcf",
        "tests/pcf/latin1-two-pipelines.pcf", "tests/pcf/elbow-planes-inch-crlf.pcf"}) {
    INFO(rel);
    PcfImport imp = ImportFile(rel);
    Route direct(imp.network);
    // Written out and read back as an ordinary network file.
    const std::string path =
        (std::filesystem::temp_directory_path() / "pipeclimb-pcf-roundtrip.json").string();
    {
      std::ofstream out(path);
      WriteNetworkJson(out, imp.spec);
    }
    Route back(pcf::LoadNetworkFile(path));
    std::filesystem::remove(path);
    CHECK(MaxJointGap(direct, back) < 0.01);
    CHECK(direct.length() == Approx(back.length()).margin(0.01));
    // Sampled along the centreline too (arcs included), not only at the joints.
    for (int i = 0; i <= 200; ++i) {
      double s = direct.length() * i / 200;
      CHECK((direct.At(s).p - back.At(s).p).norm() < 0.01);
    }
  }
}

TEST_CASE("PCF tee, olet, reducers and caps", "[pcf]") {
  PcfImport imp = ImportFile("tests/pcf/tee-reducer.pcf");
  const Network& net = imp.network;
  std::vector<std::string> types;
  for (const auto& f : net.fittings) types.push_back(std::string(ToString(f.type())));
  // Flange + pipe + zero-length weld are one straight; the valve joins the next straight.
  CHECK(types == std::vector<std::string>{"pipe", "tee", "pipe", "tee", "pipe", "reducer", "pipe",
                                          "reducer", "pipe", "cap"});
  const Fitting& tee_fitting = net.fittings[1];
  const Tee& tee = *tee_fitting.get<Tee>();
  CHECK(!tee.follow_branch);
  CHECK(tee.center_to_end_mm == Approx(254));  // C from the file's geometry (= B16.9 NPS 10)
  CHECK(tee.outlet_mm == Approx(254));
  CHECK(tee.branch_toward.normalized().isApprox(Vec3::UnitX(), 1e-9));
  const Tee& olet = *net.fittings[3].get<Tee>();
  CHECK(olet.branch.nps == "2");
  CHECK(olet.branch_toward.normalized().isApprox(Vec3::UnitZ(), 1e-9));
  CHECK(net.fittings[5].pipe_out.nps == "8");
  CHECK(!net.fittings[5].get<Reducer>()->eccentric);
  const Reducer& ecc = *net.fittings[7].get<Reducer>();
  CHECK(ecc.eccentric);
  CHECK(ecc.flat.normalized().isApprox(-Vec3::UnitZ(), 1e-9));  // FLAT-DIRECTION DOWN
  REQUIRE(ecc.offset_mm.has_value());
  CHECK(*ecc.offset_mm == Approx((273.05 - 219.075) / 2).margin(1e-4));
  CHECK(net.fittings.back().type() == FittingType::kCap);
  Route route(net);
  // The olet's opening is centred on its CENTRE-POINT; the route ends at the cap's far end.
  CHECK(route.fittings()[3].tee_center.isApprox(Vec3(0, 2200, 0), 1e-9));
  CHECK((route.joints().back().p - Vec3(0, 6165, (273.05 - 219.075) / 2)).norm() < 0.01);
  CHECK(imp.max_deviation_mm < 0.01);
  // The 0.3 mm gap before the valve is reported with its line.
  bool gap = false;
  for (const auto& w : net.warnings)
    gap = gap || (w.message.find("gap of 0.300 mm") != std::string::npos && w.loc.line == 42);
  CHECK(gap);

  SECTION("--branch at the tee turns into its branch") {
    PcfOptions opt;
    opt.branches = {{tee_fitting.loc.line, ""}};
    PcfImport b = ImportFile("tests/pcf/tee-reducer.pcf", opt);
    REQUIRE(b.network.fittings.size() >= 3);
    CHECK(b.network.fittings[1].type() == FittingType::kTee);
    CHECK(b.network.fittings[1].IntoBranch());
    CHECK(b.network.fittings.back().type() == FittingType::kCap);
    Route r(b.network);
    CHECK((r.joints().back().p - Vec3(1652, 1254, 0)).norm() < 0.01);
  }
}

TEST_CASE("PCF in ISO-8859-1 with two pipelines", "[pcf]") {
  PcfImport a = ImportFile("tests/pcf/latin1-two-pipelines.pcf");
  CHECK(a.pipeline == "LINE-A");
  REQUIRE(a.pipelines.size() == 2);
  bool said = false;
  for (const auto& w : a.network.warnings)
    said = said || w.message.find("2 pipelines") != std::string::npos;
  CHECK(said);
  // Components out of order, a CENTRE-POINT with a 4th value, <SKEY>: riser, 90° elbow, run.
  REQUIRE(a.network.fittings.size() == 3);
  CHECK(a.network.fittings[1].arc()->angle_deg == Approx(90));
  CHECK(Route(a.network).length() == Approx(2000 + 0.5 * M_PI * 381 + 1500).margin(1e-3));

  PcfOptions opt;
  opt.pipeline = "LINE-B";
  PcfImport b = ImportFile("tests/pcf/latin1-two-pipelines.pcf", opt);
  REQUIRE(b.network.fittings.size() == 3);  // the zero-length WELD is no fitting
  CHECK(b.network.fittings[1].arc()->angle_deg == Approx(45).margin(1e-6));
  CHECK(b.network.fittings[1].arc()->radius_mm == Approx(1270).margin(1e-3));
  opt.pipeline = "all";
  CHECK(ImportFile("tests/pcf/latin1-two-pipelines.pcf", opt).pipeline == "all");
  opt.pipeline = "LINE-C";
  CHECK_THROWS_WITH(ImportFile("tests/pcf/latin1-two-pipelines.pcf", opt),
                    Catch::Contains("pipeline") && Catch::Contains("\"LINE-A\", \"LINE-B\""));
}

TEST_CASE("PCF is detected by content, and bad PCF is a located error", "[pcf]") {
  CHECK(LooksLikePcf("ISOGEN-FILES ISOGEN.FLS\r\nUNITS-BORE MM\r\n"));
  CHECK(LooksLikePcf("\xEF\xBB\xBFUNITS-CO-ORDS MM\n"));
  CHECK(!LooksLikePcf("set_io led1 12\nset_io led2 13\n"));  // an iCE40 pin file
  CHECK(!LooksLikePcf("{\"format\": \"pipeclimb-network/1\"}"));
  const std::string head =
      "ISOGEN-FILES ISOGEN.FLS\nUNITS-BORE MM\nUNITS-CO-ORDS MM\nPIPELINE-REFERENCE X\n";
  auto err = [&](const std::string& body) {
    try {
      ImportPcf(head + body, "t.pcf", {});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // Truncated in the middle of an elbow.
  CHECK_THAT(err("PIPE\n    END-POINT 0 0 0 250\n    END-POINT 1000 0 0 250\nELBOW\n    END-POINT "
                 "1000 0 0 250\n"),
             Catch::StartsWith("t.pcf:8:1: ELBOW:") && Catch::Contains("truncated"));
  CHECK_THAT(
      err("PIPE\n    END-POINT 0 0 0 250\n    END-POINT 1000 0\n"),
      Catch::StartsWith("t.pcf:7:22: END-POINT:") && Catch::Contains("missing co-ordinate z"));
  CHECK_THAT(
      err("PIPE\n    END-POINT 0 0 0 250\n    END-POINT 1000 0,5 0 250\n"),
      Catch::StartsWith("t.pcf:7:20: END-POINT:") && Catch::Contains("\"0,5\" is not a number"));
  CHECK_THAT(err(std::string("PIPE\n    END-POINT 0 0 0 250\n    END-\x01POINT 1 2 3\n")),
             Catch::StartsWith("t.pcf:7:9:") && Catch::Contains("control character 0x1"));
  CHECK_THAT(err("PIPE\n    END-POINT 0 0 0 0\n    END-POINT 1000 0 0 0\n"),
             Catch::StartsWith("t.pcf:6:") && Catch::Contains("bore 0.000 is outside"));
  CHECK_THAT(err("PIPE\n    END-POINT 0 0 0 250\n    END-POINT 1e12 0 0 250\n"),
             Catch::Contains("t.pcf:7:15") && Catch::Contains("outside the allowed range"));
  CHECK_THAT(err(""), Catch::Contains("no piping components"));
  CHECK_THAT(err("CAP\n    END-POINT 0 0 0 250\n    END-POINT 100 0 0 250\nPIPE\n    END-POINT 100 "
                 "0 0 250\n    END-POINT 1000 0 0 250\nCAP\n    END-POINT 1000 0 0 250\n    "
                 "END-POINT 1100 0 0 250\n"),
             Catch::Contains("no open end"));
  CHECK_THAT(err("PIPE\n    END-POINT 0 0 0 250\n    END-POINT 1000 0 0 250\nELBOW\n    END-POINT "
                 "1000 0 0 250\n    END-POINT 1000 500 0 250\n    CENTRE-POINT 1000 -500 0\n"),
             Catch::Contains("t.pcf:11:5: CENTRE-POINT:") &&
                 Catch::Contains("180° turn cannot be written"));
  try {
    ImportPcf("UNITS-BORE FURLONG\n", "u.pcf", {});
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) ==
          "u.pcf:1:12: UNITS-BORE: \"FURLONG\" is not a unit pipeclimb reads (allowed: MM, INCH)");
  }
  CHECK_THROWS_WITH(ImportPcf("set_io led1 12\n", "pins.pcf", {}),
                    Catch::Contains("is not a piping PCF file"));
  PcfOptions bad;
  bad.schedule = "41";
  // Options that do not fit the file are OptionErrors naming the option (the CLI adds its flag).
  try {
    ImportPcf(head, "t.pcf", bad);
    FAIL("no error");
  } catch (const OptionError& e) {
    CHECK(e.option() == "schedule");
    CHECK_THAT(e.message(), Catch::Contains("\"41\"") && Catch::Contains("STD"));
  }
  bad = {};
  bad.tolerance_mm = 0;
  try {
    ImportPcf(head, "t.pcf", bad);
    FAIL("no error");
  } catch (const OptionError& e) {
    CHECK(e.option() == "tolerance_mm");
  }
}

TEST_CASE("Real plant PCF files import with their bends' geometry", "[pcf][real]") {
  const std::filesystem::path dir = SourcePath("../shared/data/pcf");
  if (!std::filesystem::is_directory(dir)) {
    WARN("skipped: " << dir << " is absent");
    return;
  }
  int files = 0, bends = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".pcf") continue;
    ++files;
    const std::string text = Slurp(entry.path().string());
    INFO(entry.path().filename().string());
    PcfImport imp = ImportPcf(text, entry.path().string(), {});
    auto corners = CornersOf(text, 1.0);  // all five are MM files
    CheckBendsMatchGeometry(imp, corners, &bends);
    // Every open end's route imports too (the --start choices a user has).
    for (const auto& end : imp.open_ends) {
      PcfOptions opt;
      opt.start = Start{end.line, std::nullopt, std::nullopt};
      INFO("--start " << end.line);
      PcfImport alt = ImportPcf(text, entry.path().string(), opt);
      CheckBendsMatchGeometry(alt, corners, &bends);
      CHECK(alt.max_deviation_mm < 50);
    }
    if (entry.path().filename() == "stress-export_opps_teste2.pcf") {
      bool reported = false;
      for (const auto& w : imp.network.warnings)
        reported = reported || (w.loc.line == 264 && w.field == "ANGLE" &&
                                w.message.find("BEND at line 259") != std::string::npos &&
                                w.message.find("135.00° turn") != std::string::npos);
      CHECK(reported);
    }
  }
  CHECK(files == 5);
  CHECK(bends > 30);
}
