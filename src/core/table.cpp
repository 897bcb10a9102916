#include "core/table.h"

#include <algorithm>
#include <ostream>

namespace pipeclimb {
namespace {
const char kSpaces[] =
    "                                                                                              "
    "  "
    "                                ";
size_t Columns(const std::string& s) {
  size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}
}  // namespace

void TextTable::Print(std::ostream& os) const {
  std::vector<size_t> width(header_.size(), 0);
  auto measure = [&](const std::vector<std::string>& row) {
    for (size_t i = 0; i < row.size() && i < width.size(); ++i)
      width[i] = std::max(width[i], Columns(row[i]));
  };
  measure(header_);
  for (const auto& r : rows_) measure(r);
  auto print = [&](const std::vector<std::string>& row) {
    for (size_t i = 0; i < row.size(); ++i) {
      os << row[i];
      if (i + 1 < row.size())
        for (size_t pad = width[i] - Columns(row[i]) + 2; pad > 0;) {
          const size_t k = std::min(pad, sizeof kSpaces - 1);
          os.write(kSpaces, static_cast<std::streamsize>(k));
          pad -= k;
        }
    }
    os << "\n";
  };
  print(header_);
  size_t total = 0;
  for (size_t w : width) total += w + 2;
  os << std::string(total > 2 ? total - 2 : 0, '-') << "\n";
  for (const auto& r : rows_) print(r);
}

std::string CsvQuoted(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace pipeclimb
