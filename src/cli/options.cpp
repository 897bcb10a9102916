#include "cli/options.h"

#include "core/text.h"

namespace pipeclimb::cli {
namespace {
std::string Range(const std::string& lo, const std::string& hi, End lo_end, End hi_end,
                  const std::string& unit) {
  return std::string(lo_end == End::kOpen ? "(" : "[") + lo + ", " + hi +
         (hi_end == End::kOpen ? ")" : "]") + (unit.empty() ? "" : " " + unit);
}
}  // namespace

CLI::Validator Decimal(double lo, double hi, End lo_end, End hi_end, const std::string& unit) {
  const std::string range =
      Range(text::ShownNumber(lo), text::ShownNumber(hi), lo_end, hi_end, unit);
  return CLI::Validator(
      [=](std::string& value) -> std::string {
        const auto v = text::ParseDecimal(value);
        if (!v)
          return "\"" + text::Shown(value) + "\" is not a decimal number (allowed: " + range + ")";
        const bool low = lo_end == End::kOpen ? *v > lo : *v >= lo;
        const bool high = hi_end == End::kOpen ? *v < hi : *v <= hi;
        if (!low || !high) return text::Shown(value) + " is outside the allowed range " + range;
        return "";
      },
      "NUMBER in " + range, "DECIMAL");
}

CLI::Validator Whole(long long lo, long long hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& value) -> std::string {
        const auto v = text::ParseWhole(value);
        if (!v)
          return "\"" + text::Shown(value) +
                 "\" is not a whole number (allowed: a whole number in " + range + ")";
        if (*v < lo || *v > hi)
          return text::Shown(value) + " is outside the allowed range " + range;
        return "";
      },
      "INTEGER in " + range, "WHOLE");
}

}  // namespace pipeclimb::cli
