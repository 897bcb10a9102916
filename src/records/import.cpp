// The PCF import's overview (`import --list`): pipelines, open ends, junctions, the candidate
// routes and the route chosen.
#include <ostream>

#include "core/format.h"
#include "core/table.h"
#include "records/records.h"

namespace pipeclimb::records {

void WriteImportList(std::ostream& os, const pcf::Import& imp) {
  os << "pipelines:\n";
  for (const auto& [name, line] : imp.pipelines) os << "  line " << line << "  " << name << "\n";
  if (imp.pipelines.empty()) os << "  (none named)\n";
  os << "\nopen ends of pipeline " << imp.pipeline << " (give one to --start):\n";
  TextTable ends({"line", "component", "at line", "point mm", "bore"});
  for (const auto& e : imp.open_ends)
    ends.Add({std::to_string(e.line), e.component, std::to_string(e.component_line),
              format::Vec(e.point_mm, 2), format::Fixed(e.bore, 2)});
  ends.Print(os);
  os << "\njunctions (give one to --branch LINE[:PORT]):\n";
  TextTable j({"line", "component", "ports", "on the route"});
  for (const auto& x : imp.junctions) {
    std::string ports;
    for (const auto& p : x.ports) ports += (ports.empty() ? "" : ", ") + p;
    j.Add({std::to_string(x.line), x.component, ports, x.on_route ? "yes" : "no"});
  }
  j.Print(os);
  os << "\nroutes from each open end (the default: fewest turns at junctions, then the longest):\n";
  TextTable r({"from line", "to line", "components", "turns", "length mm", "ends"});
  for (const auto& x : imp.routes)
    r.Add({std::to_string(x.start_line), std::to_string(x.end_line), std::to_string(x.components),
           std::to_string(x.turns), format::Fixed(x.length_mm, 1), x.ends});
  r.Print(os);
  os << "\nroute: from line " << imp.start_line << " to line " << imp.end_line << ", "
     << imp.route_components << " of " << imp.components << " components, "
     << imp.network.fittings.size() << " fittings; largest distance of a file joint from the "
     << "route " << format::Fixed(imp.max_deviation_mm, 3) << " mm\n";
}

}  // namespace pipeclimb::records
