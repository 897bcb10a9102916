// A validated network (docs/formats.md, "Network files"): the start pose and the fittings of the
// route, each a type of its own, with every dimension resolved from ASME B36.10M/B16.9 or given.
//
// Units: millimetres and degrees, as in the file; directions are vectors in the network frame
// (+z up), as written (only their part across the pipe counts). The rest of the code only sees
// valid networks: spec.h says how one is built and checked.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/errors.h"

namespace pipeclimb::network {

using Vec3 = Eigen::Vector3d;

/// A resolved bore: from the B36.10M/B36.19M tables or given explicitly.
struct Pipe {
  std::string nps;       ///< empty when the pipe was given only by dimensions without an NPS
  std::string schedule;  ///< empty unless from the tables
  double od_mm = 0;      ///< 0 when only the inside diameter is known
  double wall_mm = 0;
  double id_mm = 0;
  std::string label;
  std::string source;  ///< e.g. "ASME B36.10M NPS 10 Sch 40 (agree)", "explicit id_mm"
  double bore_radius_mm() const { return 0.5 * id_mm; }
  /// Outside radius where known, else the bore radius.
  double outer_radius_mm() const { return od_mm > 0 ? 0.5 * od_mm : 0.5 * id_mm; }
  std::string Describe() const;
};

/// In the order of the Fitting::Kind alternatives.
enum class FittingType { kPipe, kElbow, kBend, kReducer, kTee, kCap };
std::string_view ToString(FittingType t);

/// A dimension a fitting was built with and where it came from.
struct DimensionUsed {
  std::string name;  ///< "R", "A", "H", "C", "M", "E", "length"
  double mm = 0;
  std::string source;  ///< "B16.9 elbow90_lr A" or "file"
  std::string status;  ///< table status ("agree", "conflict", ...) or "given"
  std::string note;
};

/// What elbows and bends share: a circular arc turning towards `toward`.
struct Arc {
  double angle_deg = 0;
  double radius_mm = 0;
  Vec3 toward = Vec3::Zero();
  SourceLoc toward_loc;
};

struct PipeFitting {
  double length_mm = 0;
};
struct Elbow : Arc {
  enum class Radius { kLong, kShort, kGiven };
  Radius radius = Radius::kLong;  ///< B16.9 long or short radius, or radius_mm given
};
struct Bend : Arc {
  std::optional<double> radius_d;  ///< the multiple of the nominal diameter, when given so
};
struct Reducer {
  double length_mm = 0;  ///< H
  bool eccentric = false;
  Vec3 flat = Vec3::Zero();  ///< eccentric: the side kept in line
  SourceLoc flat_loc;
  /// How far the centre line shifts (towards `flat` when the bore gets smaller); unset: the
  /// difference of the bore radii. PCF imports set it from the file's end points.
  std::optional<double> offset_mm;
};
struct Tee {
  double center_to_end_mm = 0;  ///< C
  double outlet_mm = 0;         ///< M: centre to branch end
  Vec3 branch_toward = Vec3::Zero();
  SourceLoc branch_loc;
  Pipe branch;
  bool follow_branch = false;  ///< the route turns into the branch
};
struct Cap {
  double length_mm = 0;  ///< E
};

/// One validated fitting of the route.
struct Fitting {
  using Kind = std::variant<PipeFitting, Elbow, Bend, Reducer, Tee, Cap>;
  int index = 0;  ///< route[index]
  SourceLoc loc;
  Pipe pipe;      ///< bore at its inlet
  Pipe pipe_out;  ///< bore at its outlet (differs for a reducer and a tee into its branch)
  std::vector<DimensionUsed> dims;
  std::string source;  ///< optional free text: where it came from ("PCF line 259: BEND")
  Kind kind;

  FittingType type() const { return static_cast<FittingType>(kind.index()); }
  template <class T>
  const T* get() const {
    return std::get_if<T>(&kind);
  }
  /// The arc of an elbow or bend, else null.
  const Arc* arc() const;
  /// A tee followed into its branch (a corner no passive robot takes).
  bool IntoBranch() const;
  /// Its length along the run: a pipe's length, a reducer's H, a tee's C, a cap's E; 0 for arcs.
  double run_mm() const;
  /// Short description for tables: "90° LR elbow", "pipe", "concentric reducer to NPS 8", ...
  std::string Describe() const;
};

struct Network {
  std::string file;
  std::string format = "pipeclimb-network/1";  ///< or "pcf" when imported from a PCF file
  std::string name;
  std::string description;
  Pipe pipe;
  Vec3 start_point = Vec3::Zero();
  Vec3 start_direction = Vec3::UnitZ();
  std::optional<Vec3> start_up;
  SourceLoc start_loc;
  std::vector<Fitting> fittings;
  std::vector<Warning> warnings;
};

/// Limits for "absurd" input (docs/formats.md).
inline constexpr double kMaxLengthMm = 1.0e6;     ///< one fitting at most 1 km
inline constexpr double kMaxDiameterMm = 5000.0;  ///< bores up to 5 m
inline constexpr double kMinLengthMm = 0.01;      ///< a fitting's length, at least 10 µm
inline constexpr double kMinDiameterMm = 1.0;     ///< bores and outside diameters
inline constexpr double kMinWallMm = 0.01;
inline constexpr double kMinBendDeg = 0.01;  ///< a bend turns at least this much

}  // namespace pipeclimb::network
