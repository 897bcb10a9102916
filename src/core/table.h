// Text output: a fixed-width table with a header row (columns measured in UTF-8 code points, so
// "°" takes one column), and CSV fields.
#pragma once

#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace pipeclimb {

class TextTable {
 public:
  explicit TextTable(std::vector<std::string> header) : header_(std::move(header)) {}
  void Add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  void Print(std::ostream& os) const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

/// A CSV field in double quotes, inner quotes doubled (RFC 4180).
std::string CsvQuoted(std::string_view s);

}  // namespace pipeclimb
