// Private to the PCF importer: what its stages share. text.cpp decodes and tokenises, records.cpp
// reads records into components, bores.cpp turns nominal bores into pipes, graph.cpp joins
// components and chooses the route, emit.cpp turns the route into fittings, import.cpp runs them.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "network/spec.h"
#include "pcf/pcf.h"

namespace pipeclimb::pcf::detail {

using network::Given;
using network::PipeSpec;

// ---- numbers and text (text.cpp) ----------------------------------------------------------------

/// Fixed decimals for messages (absurd magnitudes in 10 significant digits).
std::string Num(double v, int decimals = 2);
/// Rounded to 1e-6 (what the importer writes), -0 as 0.
double Round6(double v);
/// Each component rounded to `decimals` places, -0 as 0.
Vec3 RoundVec(const Vec3& v, int decimals = 6);
std::string Upper(std::string s);
bool ValidUtf8(const std::string& s);
std::string Latin1ToUtf8(const std::string& s);

struct Tok {
  std::string s;
  int col = 1;  // 1-based character column
};

struct Line {
  int no = 0;
  bool indented = false;
  std::vector<Tok> toks;
};

/// Splits the decoded text into lines of tokens. Control characters other than tab are garbage:
/// a located error.
std::vector<Line> Tokenize(const std::string& text, const std::string& file);

// ---- records and components (records.cpp)
// ---------------------------------------------------------

enum class Role { kStraight, kCorner, kJunction, kOlet, kReducer, kCap, kBlind };

struct Port {
  Vec3 p = Vec3::Zero();
  double bore = 0;  // nominal, file units; 0 = not given
  int line = 0;
  std::string name;  // "end1", "end2", "branch1", ...
  int node = -1;
};

struct Component {
  std::string keyword;
  int line = 0;
  int pipeline = 0;
  Role role = Role::kStraight;
  std::vector<Port> ports;  // END-POINTs first, then BRANCHn-POINTs
  int end_count = 0;
  std::optional<Vec3> centre;
  int centre_line = 0;
  std::optional<double> angle;  // hundredths of a degree
  int angle_line = 0;
  std::optional<double> bend_radius;
  int bend_radius_line = 0;
  std::optional<double> od, wall;  // R2_OUTER_DIAM / R2_WALL_THK (mm)
  std::optional<Vec3> flat;
  std::string flat_text;
  int flat_line = 0;
  bool collapsed = false;  // a zero-length straight: ends in one joint
};

struct Pipeline {
  std::string name;
  int line = 0;
};

struct Parsed {
  double coord_scale = 1.0;    // to mm
  std::vector<int> first_col;  // by line number: the column of the line's first token
  bool bore_inch = false;
  std::vector<Pipeline> pipelines;
  std::vector<Component> comps;
  std::vector<Warning> warnings;
};

/// Reads the records of the tokenised file.
Parsed ParseRecords(const std::string& file, std::vector<Line> lines);

// ---- bores (bores.cpp)
// ----------------------------------------------------------------------------

/// A port's pipe: as a network file gives it, with the inside diameter and NPS it resolves to.
struct BorePipe {
  PipeSpec spec;  ///< nps + schedule, od_mm + wall_mm + label, or id_mm + label (no locations)
  double id_mm = 0;
  std::string nps;
  double bore_r() const { return 0.5 * id_mm; }
  bool operator==(const BorePipe& o) const;
  bool operator!=(const BorePipe& o) const { return !(*this == o); }
};

/// `p` with every value located at `at` (fields named `at.name` + ".nps", ...).
PipeSpec Located(const PipeSpec& p, const network::Field& at);

/// Nominal bore (DN, NPS x 25.4, or a B36.10M outside diameter) -> pipe, warning once per size.
class Bores {
 public:
  Bores(const std::string& file, bool inch, std::string schedule, std::vector<Warning>* w)
      : file_(file), inch_(inch), schedule_(std::move(schedule)), warnings_(w) {}
  /// The pipe for a port of component c.
  BorePipe For(const Component& c, const Port& port);
  double BoreMm(double bore) const { return inch_ ? bore * 25.4 : bore; }
  /// Where a line of the merged records is (a plant of several files): its file and line there.
  std::function<std::pair<std::string, int>(int)> locate;

 private:
  std::string FileOf(int line) const { return locate ? locate(line).first : file_; }
  int LocalLine(int line) const { return locate ? locate(line).second : line; }
  std::pair<std::string, std::string> Nps(double bore) const;
  std::string file_;
  bool inch_;
  std::string schedule_;
  std::vector<Warning>* warnings_;
  std::set<std::string> warned_;
};

// ---- the joint graph and the route (graph.cpp)
// ----------------------------------------------------

struct Node {
  Vec3 p = Vec3::Zero();
  std::vector<std::pair<int, int>> ports;  // (component, port index)
  double gap = 0;
  int gap_line = 0;
};

struct Graph {
  std::vector<Node> nodes;
};

struct Step {
  int comp = 0;
  int in = 0;    // port index entered through
  int out = -1;  // port index left through (-1: the route ends in this component)
};

/// One input file of a plant: its records' lines are numbered from `first_line` on in the
/// merged records (a file's line L is line first_line - 1 + L there).
struct SourceFile {
  std::string file;
  int first_line = 1;
  int lines = 0;
};

/// What the stages share: the parsed file(s), the chosen pipeline, the graph and its open ends.
struct Context {
  std::string file;                 ///< the first file (the plant's name in messages)
  std::vector<SourceFile> sources;  ///< every file, in order (one for a single file)
  Options opt;
  Parsed parsed;
  std::vector<Warning> warnings;
  std::vector<int> selected;  ///< components of the chosen pipeline(s)
  std::string pipeline_name;
  std::optional<Bores> bores;
  Graph graph;
  std::vector<std::pair<int, int>> open_nodes;  ///< (component, port) at each open end
  std::vector<End> ends;                        ///< the same, for the user

  Component& C(int i) { return parsed.comps[i]; }
  const Component& C(int i) const { return parsed.comps[i]; }
  /// A line of the merged records as a location in its own file: its first token's column.
  SourceLoc At(int line) const;
  /// The file a line of the merged records is in.
  const std::string& FileOf(int line) const;
  /// The line's number in its file, for messages ("123", or "45 of b.pcf" in another file than
  /// the first).
  std::string LineName(int line) const;
  /// The line's number in its own file.
  int LocalLine(int line) const;
  bool Closed(int ci) const;
  /// Two ports at one joint connect when their bores match or one of them is a reducer's.
  bool Connectable(int ca, int pa, int cb, int pb) const;
  /// The direction a component is entered in: towards its corner or centre, else along it.
  Vec3 Heading(const Component& c, int in) const;
  double StepLength(const Step& s) const;
};

/// Joins the selected components' end points within the tolerance (zero-length straights
/// collapse into one joint).
Graph BuildGraph(std::vector<Component>& comps, const std::vector<int>& selected, double tol);
/// Open ends: ports with nothing connectable at their joint (not caps or blinds).
void CollectEnds(Context& ctx);

struct RouteChoice {
  std::vector<Step> path;
  std::vector<Candidate> candidates;
  double length_mm = 0;
};
/// The walk from every open end (or the --start one) and the route chosen: fewest turns at
/// junctions, then the longest. Warnings go to ctx.warnings.
RouteChoice ChooseRoute(Context& ctx);
/// Gaps at the route's joints, near misses between open ends, components off the route.
void ReportGraphWarnings(Context& ctx, const std::vector<Step>& path);

// ---- emission (emit.cpp)
// --------------------------------------------------------------------------

/// A file joint the route should pass through (to measure how far it strays).
struct Expected {
  Vec3 file_point = Vec3::Zero();
  int line = 0;
};

struct Emitted {
  std::vector<network::FittingSpec> route;
  std::vector<int> lines;  ///< the PCF line of each fitting
  Vec3 start = Vec3::Zero(), start_dir = Vec3::UnitX();
  BorePipe first_pipe;
  std::vector<Expected> expected;
  std::set<int> olets_on_route;
  bool end_closed = false;
};
/// The route as fittings (straights merged, kinks as gentle bends, olets as openings, corners
/// through their CENTRE-POINTs). Warnings go to ctx.warnings.
Emitted EmitRoute(Context& ctx, const std::vector<Step>& path);

}  // namespace pipeclimb::pcf::detail
