// `pipeclimb import F.pcf [-o net.json] [--pipeline NAME] [--start END] [--branch LINE[:PORT]]
// [--schedule S] [--tolerance-mm X] [--list]`: a PCF route as a pipeclimb-network/1 file.
#include <iostream>
#include <regex>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/options.h"
#include "core/format.h"
#include "core/limits.h"
#include "core/text.h"
#include "records/records.h"

namespace pipeclimb::cli {
namespace {

struct ImportOptions {
  std::string input;
  std::string output;
  std::string pipeline;
  std::string start;
  std::vector<std::string> branch;
  std::string schedule = "40";
  double tolerance_mm = 1.0;
  bool list = false;
};

// --start and --branch as typed options (their fit with the file is the importer's to check).
pcf::Options ParsePcfOptions(const ImportOptions& opt) {
  pcf::Options o;
  o.pipeline = opt.pipeline;
  o.schedule = opt.schedule;
  o.tolerance_mm = opt.tolerance_mm;
  if (!opt.start.empty()) {
    pcf::Start st;
    static const std::regex line_re(R"(^[0-9]{1,9}$)");
    static const std::regex xyz_re(R"(^\s*([^,\s]+)\s*,\s*([^,\s]+)\s*,\s*([^,\s]+)\s*$)");
    std::smatch m;
    if (std::regex_match(opt.start, line_re)) {
      st.line = std::stoi(opt.start);
    } else if (std::regex_match(opt.start, m, xyz_re)) {
      pcf::Vec3 q;
      for (int k = 0; k < 3; ++k) {
        const auto v = text::ParseDecimal(m[k + 1].str());
        if (!v || std::abs(*v) > limits::kMaxCoordinateMm)
          throw InputError("command line", {}, "--start",
                           "\"" + text::Shown(opt.start) +
                               "\" is neither a line number nor x,y,z (\"" +
                               text::Shown(m[k + 1].str()) + "\" is not a co-ordinate)");
        q[k] = *v;
      }
      st.point = q;
    } else {
      throw InputError(
          "command line", {}, "--start",
          "\"" + text::Shown(opt.start) +
              "\" is neither a line number nor x,y,z (allowed: the line of an open end's "
              "END-POINT or component, or its point in file units; see --list)");
    }
    o.start = st;
  }
  static const std::regex branch_re(
      R"(^([0-9]{1,9})(?::(end1|end2|branch1|branch2|branch3|branch))?$)");
  for (const auto& b : opt.branch) {
    std::smatch m;
    if (!std::regex_match(b, m, branch_re))
      throw InputError("command line", {}, "--branch",
                       "\"" + text::Shown(b) +
                           "\" is not LINE or LINE:PORT (PORT: end1, end2, branch1, "
                           "branch2, branch; LINE is the line of the TEE record)");
    o.branches.push_back({std::stoi(m[1].str()), m[2].matched ? m[2].str() : ""});
  }
  return o;
}

int RunImport(const ImportOptions& opt) {
  const pcf::Options pcf_opt = ParsePcfOptions(opt);
  CheckOutputFiles({{"-o", opt.output}}, {opt.input});
  const std::string text =
      files::ReadInputFile(opt.input, "network file", limits::kMaxNetworkBytes);
  const pcf::Import imp = pcf::ImportPcf(text, opt.input, pcf_opt);
  for (auto w : imp.network.warnings) {
    if (w.file == "import options") {  // a PCF option, by its flag
      w.file = "command line";
      w.field = PcfFlag(w.field);
    }
    std::cerr << "pipeclimb: warning: " << w.ToString() << "\n";
  }
  if (opt.list) {
    records::WriteImportList(std::cout, imp);
    return kOk;
  }
  if (opt.output.empty()) {
    network::WriteNetworkJson(std::cout, imp.spec);
    std::cout << "\n";
  } else {
    files::AtomicFile file(opt.output);
    network::WriteNetworkJson(file.out(), imp.spec);
    file.out() << "\n";
    file.Commit();
  }
  std::cerr << "pipeclimb: " << opt.input << ": pipeline " << imp.pipeline << ", route from line "
            << imp.start_line << " to line " << imp.end_line << " (" << imp.route_components
            << " of " << imp.components << " components) as " << imp.network.fittings.size()
            << " fittings" << (opt.output.empty() ? "" : " in " + opt.output) << "; "
            << imp.network.warnings.size()
            << " warning(s); largest distance of a file joint from the route "
            << format::Fixed(imp.max_deviation_mm, 3) << " mm\n";
  return kOk;
}

}  // namespace

void SetupImport(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<ImportOptions>();
  CLI::App* sub = app.add_subcommand("import",
                                     "Read a PCF (ISOGEN piping component file) and write its "
                                     "route as a pipeclimb-network/1 file");
  sub->add_option("pcf", opt->input, "PCF file (detected by content)")->required();
  sub->add_option("-o,--output", opt->output, "Network file to write (default: standard output)");
  sub->add_option(
      "--pipeline", opt->pipeline,
      "PIPELINE-REFERENCE to import (default: the first; \"all\": every pipeline as one)");
  sub->add_option(
      "--start", opt->start,
      "Open end to start from: the line of its END-POINT or component, or x,y,z in file units "
      "(default: the walk with the fewest turns at junctions, then the longest)");
  sub->add_option(
         "--branch", opt->branch,
         "At the junction whose record is on LINE, leave through its branch (or PORT: end1, end2, "
         "branch1, branch2); repeatable")
      ->delimiter(',');
  sub->add_option("--schedule", opt->schedule,
                  "ASME B36.10M schedule for bores the file gives no wall for")
      ->capture_default_str();
  sub->add_option("--tolerance-mm", opt->tolerance_mm,
                  "End points closer than this are one joint, mm")
      ->capture_default_str()
      ->check(Decimal(0.001, 100, End::kClosed, End::kClosed, "mm"));
  sub->add_flag("--list", opt->list,
                "List pipelines, open ends and junctions, and the route chosen; write nothing");
  sub->callback([opt, run] { *run = [opt] { return RunImport(*opt); }; });
}

}  // namespace pipeclimb::cli
