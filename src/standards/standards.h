// ASME B36.10M / B36.19M pipe sizes and ASME B16.9 fitting dimensions.
//
// The tables are data files (data/standards/*.csv, with their sources in SOURCES.md) compiled into
// the binary. Units: millimetres. NPS is written as in the tables: "1/2", "1-1/4", "10".
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pipeclimb::standards {

/// How well the sources agree on a row (SOURCES.md, column `status`).
enum class Status { kAgree, kSingle, kSingleUnverified, kConflict };
std::string_view ToString(Status s);

/// A size or dimension the tables do not have (user input, reported with a location upstream).
class StandardsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One pipe row: NPS, schedule, outside diameter and wall.
struct PipeSize {
  std::string nps;
  std::string schedule;
  std::string standard;  ///< "B36.10M" or "B36.19M"
  double od_mm = 0;      ///< inch value x 25.4 where the HI table has it, else the metric value
  double wall_mm = 0;
  double id_mm = 0;  ///< od_mm - 2 wall_mm
  Status status = Status::kAgree;
  std::string sources;
  std::string note;
};

/// One B16.9 dimension: e.g. fitting "elbow90_lr", dimension "A".
struct FittingDim {
  std::string nps;
  std::string fitting;
  std::string dimension;
  double mm = 0;
  Status status = Status::kAgree;
  std::string primary;
  std::string agreeing;
  std::string disagreeing;
  std::string note;
};

/// Nominal size in inches ("1-1/4" -> 1.25). Throws StandardsError for a malformed NPS string.
double NominalInches(std::string_view nps);

/// Every NPS in the pipe table, smallest first.
const std::vector<std::string>& PipeNpsList();

/// Schedules the pipe table lists for an NPS (empty if the NPS is unknown).
std::vector<std::string> SchedulesFor(std::string_view nps);

/// Pipe row by NPS and schedule ("40", "STD", "40S", ...; case-insensitive).
/// Throws StandardsError naming the neighbouring sizes or the schedules that exist.
PipeSize LookupPipe(std::string_view nps, std::string_view schedule);

/// Fitting dimension, or nullopt when the table has no such row.
std::optional<FittingDim> FindFitting(std::string_view nps, std::string_view fitting,
                                      std::string_view dimension);

/// Fitting dimension; throws StandardsError (saying which sizes the table has) when missing.
FittingDim LookupFitting(std::string_view nps, std::string_view fitting,
                         std::string_view dimension);

/// The sources document (SOURCES.md) as compiled in.
std::string_view SourcesText();

}  // namespace pipeclimb::standards
