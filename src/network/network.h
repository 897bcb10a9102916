// pipeclimb-network/1 files: JSON -> a validated Network (SPEC.md §1).
//
// Units: millimetres and degrees, as in the file; directions are unit vectors in the network
// frame (+z up). Every field is type- and range-checked here; the rest of the code sees valid data.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "core/errors.h"
#include "network/json_doc.h"
#include "standards/standards.h"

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

enum class FittingType { kPipe, kElbow, kBend, kReducer, kTee, kCap };
std::string_view ToString(FittingType t);

/// A dimension a fitting was built with and where it came from.
struct DimensionUsed {
  std::string name;    ///< "R", "A", "H", "C", "M", "E", "length"
  double mm = 0;
  std::string source;  ///< "B16.9 elbow90_lr A" or "file"
  std::string status;  ///< table status ("agree", "conflict", ...) or "given"
  std::string note;
};

/// One validated fitting of the route.
struct Fitting {
  int index = 0;
  FittingType type = FittingType::kPipe;
  SourceLoc loc;
  Pipe pipe;      ///< bore at its inlet
  Pipe pipe_out;  ///< bore at its outlet (differs only for a reducer)
  double length_mm = 0;  ///< pipe: length; reducer: H; tee: C (centre to run end); cap: E
  // elbow / bend
  double angle_deg = 0;
  double radius_mm = 0;
  Vec3 toward = Vec3::Zero();
  SourceLoc toward_loc;
  std::string radius_kind;  ///< "long", "short", "radius_mm", "radius_d"
  // reducer
  bool eccentric = false;
  Vec3 flat = Vec3::Zero();
  SourceLoc flat_loc;
  /// How far the centre line shifts (towards `flat` when the bore gets smaller); unset: the
  /// difference of the bore radii. PCF imports set it from the file's end points.
  std::optional<double> offset_mm;
  // tee
  Vec3 branch_toward = Vec3::Zero();
  SourceLoc branch_loc;
  Pipe branch;
  bool follow_branch = false;
  double outlet_mm = 0;  ///< M: centre to branch end
  std::vector<DimensionUsed> dims;
  std::string source;  ///< optional free text: where the fitting came from (e.g. "PCF line 259: BEND")
  /// Short description for tables: "90° LR elbow", "pipe", "concentric reducer 10 -> 8", ...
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

/// Validates a parsed document. Throws InputError (file, line, column, field, value, allowed).
Network ReadNetwork(const JsonDoc& doc);
/// Loads and validates a network file: pipeclimb-network/1 JSON, or a PCF file (detected by its
/// content) imported with the default PcfOptions.
Network LoadNetwork(const std::string& path);

/// Limits for "absurd" input (documented in the README).
inline constexpr double kMaxLengthMm = 1.0e6;     ///< one fitting at most 1 km
inline constexpr double kMaxDiameterMm = 5000.0;  ///< bores up to 5 m
inline constexpr double kMaxCoordinateMm = 1.0e8;  ///< every point of the route
inline constexpr double kMinLengthMm = 0.01;      ///< a fitting's length, at least 10 µm
inline constexpr double kMinDiameterMm = 1.0;     ///< bores and outside diameters
inline constexpr double kMinWallMm = 0.01;
inline constexpr double kMinBendDeg = 0.01;       ///< a bend turns at least this much

}  // namespace pipeclimb::network
