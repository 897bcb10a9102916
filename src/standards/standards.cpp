#include "standards/standards.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <map>
#include <sstream>

namespace pipeclimb::standards {
namespace embedded {
std::string_view b36_10m_csv();
std::string_view b16_9_csv();
std::string_view SOURCES_md();
}  // namespace embedded

namespace {

// Splits one CSV line (the tables quote nothing; commas never appear inside fields).
std::vector<std::string> SplitCsv(std::string_view line) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    size_t comma = line.find(',', start);
    out.emplace_back(
        line.substr(start, comma == std::string_view::npos ? line.npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

std::vector<std::vector<std::string>> ParseCsv(std::string_view text) {
  std::vector<std::vector<std::string>> rows;
  size_t pos = 0;
  bool header = true;
  while (pos < text.size()) {
    size_t nl = text.find('\n', pos);
    std::string_view line = text.substr(pos, nl == text.npos ? text.npos : nl - pos);
    pos = nl == text.npos ? text.size() : nl + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    if (header) {
      header = false;
      continue;
    }
    rows.push_back(SplitCsv(line));
  }
  return rows;
}

double ToDouble(const std::string& s) {
  if (s.empty()) return 0.0;
  return std::stod(s);
}

Status ParseStatus(const std::string& s) {
  if (s == "agree") return Status::kAgree;
  if (s == "single") return Status::kSingle;
  if (s == "single_unverified") return Status::kSingleUnverified;
  return Status::kConflict;
}

std::string Upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

struct Tables {
  std::vector<PipeSize> pipes;
  std::vector<FittingDim> fittings;
  std::vector<std::string> nps_list;  // pipe table, ascending
};

const Tables& GetTables() {
  static const Tables tables = [] {
    Tables t;
    // nps,od_mm,schedule,wall_mm,od_in,wall_in,od_mm_from_in,wall_mm_from_in,standard,status,sources,note
    for (const auto& r : ParseCsv(embedded::b36_10m_csv())) {
      PipeSize p;
      p.nps = r.at(0);
      p.schedule = r.at(2);
      // Inch values x 25.4 (exact by definition) where the HI table has them, else metric.
      p.od_mm = !r.at(4).empty() ? ToDouble(r.at(4)) * 25.4 : ToDouble(r.at(1));
      p.wall_mm = !r.at(5).empty() ? ToDouble(r.at(5)) * 25.4 : ToDouble(r.at(3));
      p.id_mm = p.od_mm - 2.0 * p.wall_mm;
      p.standard = r.at(8);
      p.status = ParseStatus(r.at(9));
      p.sources = r.at(10);
      p.note = r.size() > 11 ? r.at(11) : "";
      if (std::find(t.nps_list.begin(), t.nps_list.end(), p.nps) == t.nps_list.end())
        t.nps_list.push_back(p.nps);
      t.pipes.push_back(std::move(p));
    }
    std::stable_sort(t.nps_list.begin(), t.nps_list.end(), [](const auto& a, const auto& b) {
      return NominalInches(a) < NominalInches(b);
    });
    // nps,fitting,dimension,mm,status,primary,agreeing,disagreeing,note
    for (const auto& r : ParseCsv(embedded::b16_9_csv())) {
      FittingDim f;
      f.nps = r.at(0);
      f.fitting = r.at(1);
      f.dimension = r.at(2);
      f.mm = ToDouble(r.at(3));
      f.status = ParseStatus(r.at(4));
      f.primary = r.at(5);
      f.agreeing = r.at(6);
      f.disagreeing = r.at(7);
      f.note = r.size() > 8 ? r.at(8) : "";
      t.fittings.push_back(std::move(f));
    }
    return t;
  }();
  return tables;
}

std::string Join(const std::vector<std::string>& v, std::string_view sep) {
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) out += sep;
    out += v[i];
  }
  return out;
}

// "sizes near it: 10, 12" for an NPS missing from `list` (sorted by size).
std::string Neighbours(std::string_view nps, const std::vector<std::string>& list) {
  double x = 0;
  try {
    x = NominalInches(nps);
  } catch (const StandardsError&) {
    return "sizes in the table: " + list.front() + " to " + list.back();
  }
  std::string below, above;
  for (const auto& n : list) {
    double v = NominalInches(n);
    if (v < x) below = n;
    if (v > x && above.empty()) above = n;
  }
  std::vector<std::string> near;
  if (!below.empty()) near.push_back(below);
  if (!above.empty()) near.push_back(above);
  return "nearest sizes in the table: " + Join(near, ", ");
}

}  // namespace

std::string_view ToString(Status s) {
  switch (s) {
    case Status::kAgree:
      return "agree";
    case Status::kSingle:
      return "single";
    case Status::kSingleUnverified:
      return "single_unverified";
    case Status::kConflict:
      return "conflict";
  }
  return "?";
}

double NominalInches(std::string_view nps) {
  auto bad = [&] {
    return StandardsError(
        "NPS \"" + std::string(nps) +
        "\" is not a nominal pipe size (write it as \"10\", \"1/2\" or \"1-1/4\")");
  };
  auto parse_int = [&](std::string_view s) {
    int v = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size() || s.empty() || v < 0) throw bad();
    return v;
  };
  auto parse_frac = [&](std::string_view s) {
    size_t slash = s.find('/');
    if (slash == s.npos) return static_cast<double>(parse_int(s));
    int den = parse_int(s.substr(slash + 1));
    if (den == 0) throw bad();
    return static_cast<double>(parse_int(s.substr(0, slash))) / den;
  };
  if (nps.empty()) throw bad();
  size_t dash = nps.find('-');
  if (dash == nps.npos) return parse_frac(nps);
  double whole = parse_int(nps.substr(0, dash));
  std::string_view frac = nps.substr(dash + 1);
  if (frac.find('/') == frac.npos) throw bad();
  return whole + parse_frac(frac);
}

const std::vector<std::string>& PipeNpsList() { return GetTables().nps_list; }

std::vector<std::string> SchedulesFor(std::string_view nps) {
  std::vector<std::string> out;
  for (const auto& p : GetTables().pipes)
    if (p.nps == nps) out.push_back(p.schedule);
  return out;
}

PipeSize LookupPipe(std::string_view nps, std::string_view schedule) {
  const Tables& t = GetTables();
  const std::string sched = Upper(schedule);
  bool nps_known = false;
  for (const auto& p : t.pipes) {
    if (p.nps != nps) continue;
    nps_known = true;
    if (Upper(p.schedule) == sched) return p;
  }
  if (!nps_known) {
    NominalInches(nps);  // a malformed NPS string gets its own message
    throw StandardsError("NPS " + std::string(nps) + " is not in ASME B36.10M/B36.19M (" +
                         Neighbours(nps, t.nps_list) +
                         "); for another size give the dimensions explicitly, as "
                         "{\"od_mm\": ..., \"wall_mm\": ...} or {\"id_mm\": ...}");
  }
  throw StandardsError("schedule \"" + std::string(schedule) + "\" is not listed for NPS " +
                       std::string(nps) + " (listed: " + Join(SchedulesFor(nps), ", ") +
                       "); or give {\"od_mm\": ..., \"wall_mm\": ...}");
}

std::optional<FittingDim> FindFitting(std::string_view nps, std::string_view fitting,
                                      std::string_view dimension) {
  for (const auto& f : GetTables().fittings)
    if (f.nps == nps && f.fitting == fitting && f.dimension == dimension) return f;
  return std::nullopt;
}

FittingDim LookupFitting(std::string_view nps, std::string_view fitting,
                         std::string_view dimension) {
  if (auto f = FindFitting(nps, fitting, dimension)) return *f;
  std::vector<std::string> have;
  for (const auto& f : GetTables().fittings)
    if (f.fitting == fitting && f.dimension == dimension) have.push_back(f.nps);
  std::ostringstream os;
  os << "ASME B16.9 " << fitting << " " << dimension << " has no entry for NPS " << nps;
  if (!have.empty())
    os << " (the table covers NPS " << have.front() << " to " << have.back() << ")";
  os << "; give the dimension explicitly";
  throw StandardsError(os.str());
}

std::string_view SourcesText() { return embedded::SOURCES_md(); }

}  // namespace pipeclimb::standards
