// PCF (ISOGEN Piping Component File) import: plant-design exports -> a pipeclimb route.
//
// The importer decodes the file (CRLF or LF, UTF-8 or ISO-8859-1, MM or INCH), reads its records
// into components, joins them into a graph by shared end points (within a tolerance), chooses a
// route through it and emits that route as a NetworkSpec whose locations are PCF lines; the
// ordinary network builder then validates it exactly as a JSON file's. Units: millimetres (INCH
// co-ordinates are converted once, here). docs/formats.md, "PCF import", says every choice made.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "network/network.h"
#include "network/spec.h"

namespace pipeclimb::pcf {

using network::Vec3;

/// Where the route starts: an open end by its END-POINT (or component) line, or by a point.
struct Start {
  std::optional<int> line;
  std::optional<Vec3> point;       ///< in the file's co-ordinate units
  std::optional<size_t> open_end;  ///< by its index in Import::open_ends (a plant's launch point)
};

/// Leave the junction whose record is on `line` through `port` ("end1", "end2", "branch1", ...;
/// empty: the way that is not straight on).
struct BranchChoice {
  int line = 0;
  std::string port;
};

/// A component taken out of the line: the line of its record, in `file` (empty: the first file).
struct Opening {
  std::string file;
  int line = 0;
};

struct Options {
  std::string pipeline;  ///< "" = the first pipeline; "all" = every pipeline as one
  std::optional<Start> start;
  std::vector<BranchChoice> branches;
  std::string schedule = "40";  ///< for bores the file gives no wall for
  double tolerance_mm = 1.0;    ///< end points closer than this are one joint
  /// The route driven back: the walk from the start, reversed (it ends at the start's open end;
  /// a cap or blind that ends the walk is left out: the robot comes back from the joint before
  /// it). For retrieval (docs/formats.md, "survey").
  bool reverse = false;
  /// Every route of the plant is wanted (a survey): components off this route are no warning.
  bool plant = false;
  /// Components taken out of the line (a spool, valve or flange pair removed to insert the robot
  /// there): the ends they joined become open ends, and they are no part of the plant.
  std::vector<Opening> opened;
};

/// An option value that does not fit the file (a --start that is no open end, ...): the CLI
/// names the command-line flag of `option` ("pipeline", "start", "branch", "schedule",
/// "tolerance_mm").
class OptionError : public InputError {
 public:
  OptionError(std::string option, const std::string& message)
      : InputError("import options", {}, option, message), option_(std::move(option)) {}
  const std::string& option() const { return option_; }

 private:
  std::string option_;
};

/// An open end of the chosen pipeline(s).
struct End {
  std::string file;        ///< the file it is in (a plant of several files)
  int line = 0;            ///< line of the END-POINT (or BRANCH-POINT) at the end
  int component_line = 0;  ///< line of its component record
  std::string component;   ///< PIPE, FLANGE, ...
  Vec3 point_mm = Vec3::Zero();
  double bore = 0;  ///< nominal bore as written (file units)
};

/// A tee or other junction the route can be told to turn at.
struct Junction {
  int line = 0;
  std::string component;
  std::vector<std::string> ports;  ///< "end1", "end2", "branch1", ...
  bool on_route = false;
};

/// One candidate route: the walk from an open end.
struct Candidate {
  int start_line = 0, end_line = 0;
  int components = 0;
  int turns = 0;  ///< junctions it turns at (the default prefers none)
  double length_mm = 0;
  std::string ends;  ///< how it ends
};

/// A piping component of the imported pipeline(s) (zero-length straights and olets, which are
/// openings in a pipe, left out), for coverage.
struct PlantComponent {
  std::string file;
  int line = 0;
  std::string keyword;
  double length_mm = 0;  ///< along its centre line (through its CENTRE-POINT for a corner or tee)
  double bore_mm = 0;    ///< nominal bore of its first end, mm (0: the file gives none)
  /// Its centre line, mm, for pictures: the run (a corner as the quadratic Bézier arc whose
  /// control point is its CENTRE-POINT), then each branch from the CENTRE-POINT.
  std::vector<std::vector<Vec3>> lines_mm;
};

/// A component the route passes through and where, in route arc length (the walk's lengths scaled
/// to the route's: the emitted route merges straights and may round corners).
struct RouteComponent {
  int component = 0;  ///< index in Import::plant
  double s0_mm = 0, s1_mm = 0;
};

struct Import {
  network::NetworkSpec spec;  ///< the route as a pipeclimb-network/1 file says it
  network::Network network;   ///< the same, validated, with PCF lines as locations
  std::vector<std::pair<std::string, int>> pipelines;  ///< name and line of each PIPELINE-REFERENCE
  std::string pipeline;      ///< the pipeline imported ("all" for every one)
  int components = 0;        ///< piping components in it (supports etc. excluded)
  int route_components = 0;  ///< components the route passes through
  std::vector<End> open_ends;
  std::vector<Junction> junctions;
  std::vector<Candidate> routes;     ///< the walk from every open end (or the --start one)
  int start_line = 0, end_line = 0;  ///< component lines at the route's two ends
  double route_length_estimate_mm = 0;
  double max_deviation_mm = 0;  ///< largest distance of a file joint from the route
  int max_deviation_line = 0;
  std::vector<PlantComponent> plant;       ///< every component of the pipeline(s)
  std::vector<RouteComponent> route_path;  ///< those on the route, in route order
  std::vector<std::string> files;          ///< the input files, in order
};

/// One input file: its name (for messages) and its text.
struct Source {
  std::string file;
  std::string text;
};

/// True when `text` is a piping PCF (ISOGEN-FILES, UNITS-BORE, UNITS-CO-ORDS or
/// PIPELINE-REFERENCE in column 1), not a `.pcf` of another kind.
bool LooksLikePcf(std::string_view text);

/// Imports a PCF file's text (named `file` in messages). Throws InputError (file, line, column,
/// record or attribute, value, what is allowed) when the file cannot be read or forms no route,
/// and OptionError when an option does not fit the file; inconsistencies are warnings in
/// `network.warnings`, each with its line.
Import ImportPcf(const std::string& text, const std::string& file, const Options& options);
/// Several files as one plant: their records joined into one graph by shared end points within
/// the tolerance (a plant's isometrics meet at their continuation points), lines and messages in
/// each file's own numbering. Bores in another unit than the first file's are converted.
Import ImportPcf(const std::vector<Source>& sources, const Options& options);

/// Reads a network file (limits::kMaxNetworkBytes, a regular file): pipeclimb-network/1 JSON, or
/// a PCF file (detected by its content, or named .pcf) imported with `options`.
network::Network LoadNetworkFile(const std::string& path, const Options& options = {});
/// The same, also returning the import when the file was a PCF.
network::Network LoadNetworkFile(const std::string& path, const Options& options,
                                 std::optional<Import>* import);

}  // namespace pipeclimb::pcf
