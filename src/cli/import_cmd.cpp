// `pipeclimb import F.pcf [-o net.json] [--pipeline NAME] [--start END] [--branch LINE[:PORT]]
// [--schedule S] [--tolerance-mm X] [--list]`: a PCF route as a pipeclimb-network/1 file.
#include <iostream>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/options.h"
#include "core/json_dump.h"
#include "network/json_doc.h"
#include "network/pcf.h"

namespace pipeclimb::cli {
namespace {

struct ImportOptions {
  std::string input;
  std::string output;
  network::PcfOptions pcf;
  bool list = false;
};

void PrintList(const network::PcfImport& imp, std::ostream& os) {
  os << "pipelines:\n";
  for (const auto& [name, line] : imp.pipelines) os << "  line " << line << "  " << name << "\n";
  if (imp.pipelines.empty()) os << "  (none named)\n";
  os << "\nopen ends of pipeline " << imp.pipeline << " (give one to --start):\n";
  Table ends({"line", "component", "at line", "point mm", "bore"});
  for (const auto& e : imp.open_ends)
    ends.Add({std::to_string(e.line), e.component, std::to_string(e.component_line),
              VecStr(e.point_mm, 2), Fixed(e.bore, 2)});
  ends.Print(os);
  os << "\njunctions (give one to --branch LINE[:PORT]):\n";
  Table j({"line", "component", "ports", "on the route"});
  for (const auto& x : imp.junctions) {
    std::string ports;
    for (const auto& p : x.ports) ports += (ports.empty() ? "" : ", ") + p;
    j.Add({std::to_string(x.line), x.component, ports, x.on_route ? "yes" : "no"});
  }
  j.Print(os);
  os << "\nroutes from each open end (the default: fewest turns at junctions, then the longest):\n";
  Table r({"from line", "to line", "components", "turns", "length mm", "ends"});
  for (const auto& x : imp.routes)
    r.Add({std::to_string(x.start_line), std::to_string(x.end_line), std::to_string(x.components),
           std::to_string(x.turns), Fixed(x.length_mm, 1), x.ends});
  r.Print(os);
  os << "\nroute: from line " << imp.start_line << " to line " << imp.end_line << ", "
     << imp.route_components << " of " << imp.components << " components, "
     << imp.network.fittings.size() << " fittings; largest distance of a file joint from the "
     << "route " << Fixed(imp.max_deviation_mm, 3) << " mm\n";
}

int RunImport(const ImportOptions& opt) {
  CheckOutputFiles({{"-o", opt.output}}, {opt.input});
  const std::string text = network::ReadTextFile(opt.input);
  network::PcfImport imp = network::ImportPcf(text, opt.input, opt.pcf);
  for (const auto& w : imp.network.warnings) std::cerr << "pipeclimb: warning: " << w.ToString() << "\n";
  if (opt.list) {
    PrintList(imp, std::cout);
    return kOk;
  }
  const std::string doc = DumpJson(imp.document, 2) + "\n";
  if (opt.output.empty()) {
    std::cout << doc;
  } else {
    WriteFileAtomic(opt.output, doc);
  }
  std::cerr << "pipeclimb: " << opt.input << ": pipeline " << imp.pipeline << ", route from line "
            << imp.start_line << " to line " << imp.end_line << " (" << imp.route_components << " of "
            << imp.components << " components) as " << imp.network.fittings.size() << " fittings"
            << (opt.output.empty() ? "" : " in " + opt.output) << "; " << imp.network.warnings.size()
            << " warning(s); largest distance of a file joint from the route "
            << Fixed(imp.max_deviation_mm, 3) << " mm\n";
  return kOk;
}

}  // namespace

void SetupImport(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<ImportOptions>();
  CLI::App* sub = app.add_subcommand(
      "import", "Read a PCF (ISOGEN piping component file) and write its route as a pipeclimb-network/1 file");
  sub->add_option("pcf", opt->input, "PCF file (detected by content)")->required();
  sub->add_option("-o,--output", opt->output, "Network file to write (default: standard output)");
  sub->add_option("--pipeline", opt->pcf.pipeline,
                  "PIPELINE-REFERENCE to import (default: the first; \"all\": every pipeline as one)");
  sub->add_option("--start", opt->pcf.start,
                  "Open end to start from: the line of its END-POINT or component, or x,y,z in file units "
                  "(default: the walk with the fewest turns at junctions, then the longest)");
  sub->add_option("--branch", opt->pcf.branch,
                  "At the junction whose record is on LINE, leave through its branch (or PORT: end1, end2, "
                  "branch1, branch2); repeatable")
      ->delimiter(',');
  sub->add_option("--schedule", opt->pcf.schedule,
                  "ASME B36.10M schedule for bores the file gives no wall for")
      ->capture_default_str();
  sub->add_option("--tolerance-mm", opt->pcf.tolerance_mm,
                  "End points closer than this are one joint, mm")
      ->capture_default_str()
      ->check(Decimal(0.001, 100, End::kClosed, End::kClosed, "mm"));
  sub->add_flag("--list", opt->list, "List pipelines, open ends and junctions, and the route chosen; write nothing");
  sub->callback([opt, run] { *run = [opt] { return RunImport(*opt); }; });
}

}  // namespace pipeclimb::cli
