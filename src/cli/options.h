// Command-line values checked as input (README, "Input limits"): numbers are decimal (no hex, no
// nan/inf, nothing after them), finite and in range, and every message gives the allowed range.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace pipeclimb::cli {

/// How an end of a range is meant: included ([lo) or excluded ((lo).
enum class End { kClosed, kOpen };

/// A decimal number in the range; `unit` ("mm", "deg") is shown in the message.
CLI::Validator Decimal(double lo, double hi, End lo_end = End::kClosed, End hi_end = End::kClosed,
                       const std::string& unit = "");
/// A whole number in [lo, hi].
CLI::Validator Whole(long long lo, long long hi);

}  // namespace pipeclimb::cli
