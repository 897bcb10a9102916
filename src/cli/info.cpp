// `pipeclimb info NET... [--json]`: the fittings with their standard dimensions, lengths, end
// points, bore radii, totals, bounding box and warnings (pipeclimb-info/1).
#include <iostream>

#include "cli/commands.h"
#include "cli/common.h"
#include "records/records.h"

namespace pipeclimb::cli {
namespace {

struct InfoOptions {
  std::vector<std::string> networks;
  bool json = false;
};

int RunInfo(const InfoOptions& opt) {
  // Every file validated before anything is printed.
  const auto studies = LoadStudies(opt.networks, robot::DefaultRobot());
  if (opt.json) {
    PrintJsonDocs(studies.size(),
                  [&](JsonWriter& w, size_t i) { records::WriteInfoJson(w, studies[i]->route()); });
  } else {
    for (size_t i = 0; i < studies.size(); ++i) {
      if (i) std::cout << "\n";
      records::WriteInfoText(std::cout, studies[i]->route());
    }
  }
  return kOk;
}

}  // namespace

void SetupInfo(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<InfoOptions>();
  CLI::App* sub = app.add_subcommand(
      "info",
      "Fittings with their ASME dimensions, lengths, end points, bore radii, totals, "
      "bounding box and warnings");
  sub->add_option("networks", opt->networks, "Network files (pipeclimb-network/1 JSON or PCF)")
      ->required();
  sub->add_flag("--json", opt->json, "Print one JSON document (an array for several files)");
  sub->callback([opt, run] { *run = [opt] { return RunInfo(*opt); }; });
}

}  // namespace pipeclimb::cli
