// PCF text: decoding (BOM, UTF-8 or ISO-8859-1), lines and tokens, detection by content.
#include "core/text.h"

#include <cmath>
#include <sstream>

#include "core/format.h"
#include "pcf/detail.h"

namespace pipeclimb::pcf {
namespace detail {

std::string Num(double v, int decimals) {
  // Absurd magnitudes are shown in 10 significant digits, never as hundreds of them.
  if (!std::isfinite(v) || std::abs(v) >= 1e12) return text::ShownNumber(v);
  return format::Fixed(v, decimals);
}

double Round6(double v) {
  double r = std::round(v * 1e6) / 1e6;
  return r == 0 ? 0.0 : r;  // no "-0"
}

Vec3 RoundVec(const Vec3& v, int decimals) {
  const double k = std::pow(10.0, decimals);
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    const double r = std::round(v[i] * k) / k;
    out[i] = r == 0 ? 0.0 : r;
  }
  return out;
}

bool ValidUtf8(const std::string& s) {
  size_t i = 0;
  const size_t n = s.size();
  while (i < n) {
    const unsigned char c = s[i];
    size_t len = 0;
    if (c < 0x80)
      len = 1;
    else if (c >= 0xC2 && c <= 0xDF)
      len = 2;
    else if (c >= 0xE0 && c <= 0xEF)
      len = 3;
    else if (c >= 0xF0 && c <= 0xF4)
      len = 4;
    else
      return false;
    if (i + len > n) return false;
    for (size_t k = 1; k < len; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return false;
    i += len;
  }
  return true;
}

std::string Latin1ToUtf8(const std::string& s) {
  std::string out;
  out.reserve(s.size() + s.size() / 8);
  for (unsigned char c : s) {
    if (c < 0x80) {
      out.push_back(static_cast<char>(c));
    } else {
      out.push_back(static_cast<char>(0xC0 | (c >> 6)));
      out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
    }
  }
  return out;
}

std::string Upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// Splits the decoded text into lines of tokens. Control characters other than tab are garbage:
// a located error.
std::vector<Line> Tokenize(const std::string& text, const std::string& file) {
  std::vector<Line> lines;
  const bool cr_only = text.find('\n') == std::string::npos && text.find('\r') != std::string::npos;
  const char eol = cr_only ? '\r' : '\n';
  size_t pos = 0;
  int no = 0;
  while (pos <= text.size()) {
    size_t end = text.find(eol, pos);
    if (end == std::string::npos) end = text.size();
    std::string_view l(text.data() + pos, end - pos);
    ++no;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    Line line;
    line.no = no;
    int col = 0;
    std::string cur;
    int cur_col = 0;
    for (size_t i = 0; i < l.size(); ++i) {
      unsigned char c = l[i];
      if ((c & 0xC0) != 0x80) ++col;  // count characters, not UTF-8 continuation bytes
      if (c == ' ' || c == '\t' || c == '\r') {
        if (!cur.empty()) line.toks.push_back({std::move(cur), cur_col});
        cur.clear();
        continue;
      }
      if (c < 0x20 || c == 0x7F) {
        std::ostringstream os;
        os << "control character 0x" << std::hex << std::uppercase << int(c)
           << " (not a text PCF file, or a damaged one)";
        throw InputError(file, {no, col}, "", os.str());
      }
      if (cur.empty()) cur_col = col;
      cur.push_back(static_cast<char>(c));
    }
    if (!cur.empty()) line.toks.push_back({std::move(cur), cur_col});
    line.indented = !l.empty() && (l[0] == ' ' || l[0] == '\t');
    if (!line.toks.empty()) lines.push_back(std::move(line));
    if (end == text.size()) break;
    pos = end + 1;
  }
  return lines;
}

}  // namespace detail

bool LooksLikePcf(std::string_view text) {
  static const std::string_view kKeys[] = {"ISOGEN-FILES", "UNITS-BORE", "UNITS-CO-ORDS",
                                           "PIPELINE-REFERENCE"};
  size_t pos = 0;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") pos = 3;
  while (pos < text.size()) {
    size_t end = text.find_first_of("\r\n", pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    for (auto k : kKeys)
      if (line.substr(0, k.size()) == k &&
          (line.size() == k.size() || line[k.size()] == ' ' || line[k.size()] == '\t'))
        return true;
    pos = end + 1;
  }
  return false;
}

}  // namespace pipeclimb::pcf
