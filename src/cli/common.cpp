#include "cli/common.h"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <iostream>

#include "cli/options.h"
#include "core/limits.h"
#include "core/text.h"
#include "kinematics/paths.h"
#include "pcf/pcf.h"

namespace pipeclimb::cli {

std::string PcfFlag(const std::string& option) {
  return option == "tolerance_mm" ? "--tolerance-mm" : "--" + option;
}

int Guarded(const std::function<int()>& body) {
  int rc = kInternal;
  try {
    rc = body();
  } catch (const pcf::OptionError& e) {
    std::cerr << "pipeclimb: error: command line: " << PcfFlag(e.option()) << ": " << e.message()
              << "\n";
    rc = kInvalidInput;
  } catch (const InputError& e) {
    std::cerr << "pipeclimb: error: " << e.what() << "\n";
    rc = kInvalidInput;
  } catch (const OutputError& e) {
    std::cerr << "pipeclimb: error: " << e.what() << "\n";
    rc = kInternal;
  } catch (const std::bad_alloc&) {
    std::cerr << "pipeclimb: internal error: out of memory\n";
    rc = kInternal;
  } catch (const std::exception& e) {
    std::cerr << "pipeclimb: internal error: " << e.what() << "\n";
    rc = kInternal;
  }
  if (const int err = files::FinishStdout(); err && rc != kInternal) {
    std::cerr << "pipeclimb: error: cannot write to standard output (" << std::strerror(err)
              << "); when it is a file, what this run wrote to it was removed\n";
    return kInternal;
  } else if (err) {
    return kInternal;
  }
  return rc;
}

robot::Robot LoadRobotOption(const std::string& path) {
  return path.empty() ? robot::DefaultRobot() : robot::LoadRobot(path);
}

study::Options WallOptions::ToStudy() const {
  study::Options o;
  o.wall = wall == "mesh" ? mechanics::WallMode::kMesh : mechanics::WallMode::kAuto;
  o.tolerance_mm = tolerance_mm;
  return o;
}

void AddWallOptions(CLI::App* sub, WallOptions* opt) {
  sub->add_option("--wall", opt->wall,
                  "Wall distances: auto (closed forms for every fitting) or mesh (the CGAL bore "
                  "mesh everywhere, the independent check)")
      ->check(CLI::IsMember({"auto", "mesh"}));
  sub->add_option("--tolerance-mm", opt->tolerance_mm, "Bore mesh tessellation tolerance, mm")
      ->check(Decimal(0.001, 50, End::kClosed, End::kClosed, "mm"));
}

void NoteInput(const study::Study& study) {
  const network::Network& net = study.network();
  if (const auto& imp = study.pcf_import()) {
    // A PCF is a network of pipes; every command but import analyses one route of it: say which,
    // how much of the file that is, and how to take another (issue: "85 % of the line was not
    // looked at" must never be silent).
    const int off = imp->components - imp->route_components;
    std::cerr << "pipeclimb: note: " << net.file << ": one route of the PCF analysed: "
              << (imp->pipeline == "all" ? std::string("every pipeline joined")
                                         : "pipeline \"" + imp->pipeline + "\"")
              << ", " << imp->route_components << " of " << imp->components
              << " components (component lines " << imp->start_line << " to " << imp->end_line
              << ", " << text::ShownNumber(std::round(study.route().length()) / 1000.0) << " m)";
    if (off > 0)
      std::cerr << "; " << off << " component" << (off == 1 ? " is" : "s are") << " not on it";
    std::cerr << ". The routes from its open ends (" << imp->routes.size() << "): pipeclimb import "
              << net.file << " --list; analyse another: pipeclimb import " << net.file
              << " --start LINE [--branch LINE[:PORT]] -o route.json\n";
  }
  for (const auto& w : net.warnings) std::cerr << "pipeclimb: warning: " << w.ToString() << "\n";
}

std::vector<std::unique_ptr<study::Study>> LoadStudies(const std::vector<std::string>& paths,
                                                       const robot::Robot& robot,
                                                       const study::Options& options) {
  std::vector<std::unique_ptr<study::Study>> out;
  for (const auto& p : paths) out.push_back(std::make_unique<study::Study>(p, robot, options));
  for (const auto& s : out) NoteInput(*s);
  return out;
}

void CheckLimit(double count, double limit, const std::string& option, const std::string& what,
                const std::string& fix) {
  if (count <= limit) return;
  throw InputError("command line", {}, option,
                   what + ": " + text::ShownNumber(std::ceil(count)) + " (allowed: at most " +
                       text::ShownNumber(limit) + "; " + fix + ")");
}

void CheckPoseWork(study::Study& study, size_t orientations, double step_mm) {
  const kinematics::Timeline& tl = study.timeline();
  const double stations =
      (tl.end_s_mm - tl.start_s_mm) / step_mm + 2.0 * study.route().fittings().size() + 1;
  CheckLimit(static_cast<double>(orientations) * stations, limits::kMaxPoseSolves, "--step-mm",
             "poses to solve in " + study.network().file + " (orientations x body-centre stations)",
             "use a larger --step-mm or fewer orientations");
}

void CheckStdout() {
  if (std::cout) return;
  const int err = errno ? errno : EIO;
  throw OutputError(std::string("cannot write to standard output (") + std::strerror(err) + ")");
}

void PrintJsonDocs(size_t count, const std::function<void(JsonWriter&, size_t)>& write) {
  {
    JsonWriter w(std::cout);
    if (count != 1) w.BeginArray();
    for (size_t i = 0; i < count; ++i) {
      write(w, i);
      w.Flush();
      CheckStdout();
    }
    if (count != 1) w.EndArray();
  }
  std::cout << "\n";
}

std::vector<double> ParseMuOption(const std::string& mu, double sweep_deg) {
  if (sweep_deg > 0) {
    if (!mu.empty())
      throw InputError("command line", {}, "--sweep", "give --mu or --sweep, not both");
    return kinematics::SweepAngles(sweep_deg);
  }
  if (mu.empty()) return {0, 30, 60};
  if (mu == "all") return kinematics::SweepAngles(1.0);
  std::vector<double> out;
  size_t start = 0;
  while (start <= mu.size()) {
    const size_t comma = mu.find(',', start);
    const std::string tok =
        mu.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto v = text::ParseDecimal(tok);
    if (!v || std::abs(*v) > 360)
      throw InputError(
          "command line", {}, "--mu",
          "\"" + text::Shown(tok) +
              "\" is not an angle (allowed: \"all\" or decimal degrees in [-360, 360], "
              "comma-separated, e.g. 0,30,60)");
    out.push_back(*v);
    if (out.size() > static_cast<size_t>(limits::kMaxOrientations))
      throw InputError("command line", {}, "--mu",
                       "more than " + std::to_string(limits::kMaxOrientations) +
                           " orientations (allowed: at most " +
                           std::to_string(limits::kMaxOrientations) + ")");
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

void AddSweepOptions(CLI::App* sub, SweepOptions* opt, const std::string& mu_help,
                     const std::string& json_help, const std::string& csv_help) {
  sub->add_option("--mu", opt->mu, mu_help);
  sub->add_option("--sweep", opt->sweep_deg, "Sweep one 120° period at this step, degrees")
      ->check(Decimal(0.1, 120, End::kClosed, End::kClosed, "deg"));
  sub->add_option("--step-mm", opt->step_mm,
                  "Initial search spacing along each route, mm (default 5; results do not "
                  "depend on it)")
      ->check(Decimal(0.05, 1e5, End::kClosed, End::kClosed, "mm"));
  sub->add_option("--jobs", opt->jobs, "Threads (default 0: every core; the result is the same)")
      ->check(Whole(0, 256));
  sub->add_flag("--json", opt->json, json_help);
  sub->add_flag("--csv", opt->csv, csv_help);
}

void PrintRecord(const SweepOptions& opt, const std::function<std::string(int)>& encode,
                 const files::OutputDir* out, const std::string& stem,
                 const std::function<void(const std::string&)>& draw) {
  const int shown = opt.json ? 0 : opt.csv ? 1 : 2;
  if (!out) {
    std::cout << encode(shown);
    return;
  }
  const std::array<std::string, 3> text = {encode(0), encode(1), encode(2)};
  out->Build([&](const std::string& tmp) {
    files::WriteFileAtomic(tmp + "/" + stem + ".json", text[0]);
    files::WriteFileAtomic(tmp + "/" + stem + ".csv", text[1]);
    files::WriteFileAtomic(tmp + "/" + stem + ".txt", text[2]);
    PC_DEMAND(static_cast<bool>(draw), "--out runs in pipeclimb-pictures");
    draw(tmp);
  });
  std::cout << text[shown];
}

}  // namespace pipeclimb::cli
