// PCF (ISOGEN Piping Component File) import: plant-design exports -> a pipeclimb-network/1 route.
//
// The reader takes the file's text (CRLF or LF, UTF-8 or ISO-8859-1), collects its components
// into a graph by shared end points (within a tolerance), picks a route through it and writes that
// route as a network document, which is then validated by the ordinary network reader. Units:
// millimetres (INCH co-ordinates are converted once, here). See ../shared/docs/PCF.md and the
// README's "PCF import" section for every choice made.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "network/network.h"

namespace pipeclimb::network {

struct PcfOptions {
  std::string pipeline;             ///< "" = the first pipeline; "all" = every pipeline as one
  std::string start;                ///< "" = automatic; a line number, or "x,y,z" in file units
  std::vector<std::string> branch;  ///< "LINE" or "LINE:end1|end2|branch1|branch2"
  std::string schedule = "40";      ///< for bores the file gives no wall for
  double tolerance_mm = 1.0;        ///< end points closer than this are one joint
};

/// An open end of the chosen pipeline(s).
struct PcfEnd {
  int line = 0;            ///< line of the END-POINT (or BRANCH-POINT) at the end
  int component_line = 0;  ///< line of its component record
  std::string component;   ///< PIPE, FLANGE, ...
  Vec3 point_mm = Vec3::Zero();
  double bore = 0;         ///< nominal bore as written (file units)
};

/// A tee or other junction the route can be told to turn at.
struct PcfJunction {
  int line = 0;
  std::string component;
  std::vector<std::string> ports;  ///< "end1", "end2", "branch1", ...
  bool on_route = false;
};

/// One candidate route: the walk from an open end.
struct PcfRoute {
  int start_line = 0, end_line = 0;
  int components = 0;
  int turns = 0;  ///< junctions it turns at (the default prefers none)
  double length_mm = 0;
  std::string ends;  ///< how it ends
};

struct PcfImport {
  nlohmann::ordered_json document;            ///< the route as a pipeclimb-network/1 document
  Network network;                     ///< the same, validated, with PCF line numbers as locations
  std::vector<std::pair<std::string, int>> pipelines;  ///< name and line of each PIPELINE-REFERENCE
  std::string pipeline;                ///< the pipeline imported ("all" for every one)
  int components = 0;                  ///< piping components in it (supports etc. excluded)
  int route_components = 0;            ///< components the route passes through
  std::vector<PcfEnd> open_ends;
  std::vector<PcfJunction> junctions;
  std::vector<PcfRoute> routes;        ///< the walk from every open end (or the --start one)
  int start_line = 0, end_line = 0;    ///< component lines at the route's two ends
  double route_length_estimate_mm = 0;
  double max_deviation_mm = 0;         ///< largest distance of a file joint from the route
  int max_deviation_line = 0;
};

/// True when `text` is a piping PCF (ISOGEN-FILES, UNITS-BORE, UNITS-CO-ORDS or
/// PIPELINE-REFERENCE in column 1), not a `.pcf` of another kind.
bool LooksLikePcf(std::string_view text);

/// Imports a PCF file's text (named `file` in messages). Throws InputError (file, line, column,
/// record or attribute, value, what is allowed) when the file cannot be read or forms no route;
/// inconsistencies are warnings in `network.warnings`, each with its line.
PcfImport ImportPcf(const std::string& text, const std::string& file, const PcfOptions& options);

}  // namespace pipeclimb::network
