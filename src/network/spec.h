// What a network file says, before validation: the user's values with where each was written.
//
// Two readers fill a NetworkSpec (the pipeclimb-network/1 JSON reader below, and the PCF importer,
// whose locations are PCF lines); BuildNetwork validates it into a Network the same way for both:
// ranges, B16.9/B36.10M look-ups, fittings that need what they lack, a cap that is not last. So a
// PCF route is checked exactly as a JSON one, with no JSON text in between, and every message
// names the file, line and column, the field, the value and what is allowed.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "network/network.h"

namespace pipeclimb::network {

/// Where a value was written: its position, and its field as messages name it
/// ("route[3].angle_deg"); for a PCF import the field is still the route's, the line the PCF's.
struct Field {
  SourceLoc loc;
  std::string name;
};

template <class T>
struct Given {
  T value{};
  Field at;
};

struct PipeSpec {
  Field at;  ///< the pipe object itself
  std::optional<Given<std::string>> nps, schedule;
  std::optional<Given<double>> od_mm, wall_mm, id_mm;
  std::string label;
};

struct PipeFittingSpec {
  Given<double> length_mm;
};
struct ElbowSpec {
  Given<double> angle_deg;
  std::optional<Given<std::string>> radius;  ///< "long" or "short" (default long)
  std::optional<Given<double>> radius_mm;
  Given<Vec3> toward;
};
struct BendSpec {
  Given<double> angle_deg;
  std::optional<Given<double>> radius_d, radius_mm;  ///< exactly one
  Given<Vec3> toward;
};
struct ReducerSpec {
  bool eccentric = false;
  PipeSpec to;
  std::optional<Given<double>> length_mm;
  std::optional<Given<Vec3>> flat;  ///< eccentric only
  std::optional<Given<double>> offset_mm;
};
struct TeeSpec {
  Given<Vec3> branch_toward;
  std::optional<PipeSpec> branch;
  bool follow_branch = false;
  std::optional<Given<double>> center_to_end_mm, outlet_mm;
};
struct CapSpec {
  std::optional<Given<double>> length_mm;
};

struct FittingSpec {
  using Kind = std::variant<PipeFittingSpec, ElbowSpec, BendSpec, ReducerSpec, TeeSpec, CapSpec>;
  Field at;                      ///< the fitting object ("route[3]")
  std::optional<PipeSpec> pipe;  ///< its own pipe, else the running one
  std::string source;
  Kind kind;
};

struct NetworkSpec {
  std::string file;
  std::string format = "pipeclimb-network/1";
  std::string name, description;
  PipeSpec pipe;
  Field start_at;
  Given<Vec3> start_point, start_direction;
  std::optional<Given<Vec3>> start_up;
  std::vector<FittingSpec> route;
  /// Appended to every validation message (e.g. " (in the route imported from this PCF)").
  std::string note;
};

/// Validates and resolves a spec. Throws InputError (file, line, column, field, value, allowed).
Network BuildNetwork(const NetworkSpec& spec);

/// Reads a pipeclimb-network/1 document (`text`, named `file` in messages): JSON syntax, types,
/// unknown and missing fields. Throws InputError.
NetworkSpec ReadNetworkSpec(const std::string& text, const std::string& file);
/// ReadNetworkSpec then BuildNetwork.
Network ReadNetwork(const std::string& text, const std::string& file);

/// Writes a spec as a pipeclimb-network/1 file (keys in the order the format documents them).
void WriteNetworkJson(std::ostream& os, const NetworkSpec& spec);

}  // namespace pipeclimb::network
