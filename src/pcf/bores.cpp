// PCF bores: a nominal size (DN, NPS x 25.4, a B36.10M outside diameter, or INCH) -> NPS -> pipe,
// with the wall from the file (ROHR2's R2_OUTER_DIAM/R2_WALL_THK) or the B36.10M schedule.
#include <algorithm>
#include <cmath>

#include "network/network.h"
#include "pcf/detail.h"
#include "standards/standards.h"

namespace pipeclimb::pcf::detail {
namespace {

using network::kMaxDiameterMm;

// DN -> NPS (ISO 6708 / ASME B36.10M size designations).
const std::vector<std::pair<double, std::string>>& DnTable() {
  static const std::vector<std::pair<double, std::string>> t = {
      {6, "1/8"},    {8, "1/4"},    {10, "3/8"},  {15, "1/2"},   {20, "3/4"},  {25, "1"},
      {32, "1-1/4"}, {40, "1-1/2"}, {50, "2"},    {65, "2-1/2"}, {80, "3"},    {90, "3-1/2"},
      {100, "4"},    {125, "5"},    {150, "6"},   {200, "8"},    {250, "10"},  {300, "12"},
      {350, "14"},   {400, "16"},   {450, "18"},  {500, "20"},   {550, "22"},  {600, "24"},
      {650, "26"},   {700, "28"},   {750, "30"},  {800, "32"},   {850, "34"},  {900, "36"},
      {950, "38"},   {1000, "40"},  {1050, "42"}, {1100, "44"},  {1150, "46"}, {1200, "48"}};
  return t;
}

template <class T>
bool SameValue(const std::optional<Given<T>>& a, const std::optional<Given<T>>& b) {
  return a.has_value() == b.has_value() && (!a || a->value == b->value);
}

template <class T>
std::optional<Given<T>> Value(T v) {
  return Given<T>{std::move(v), {}};
}

}  // namespace

bool BorePipe::operator==(const BorePipe& o) const {
  return SameValue(spec.nps, o.spec.nps) && SameValue(spec.schedule, o.spec.schedule) &&
         SameValue(spec.od_mm, o.spec.od_mm) && SameValue(spec.wall_mm, o.spec.wall_mm) &&
         SameValue(spec.id_mm, o.spec.id_mm) && spec.label == o.spec.label;
}

PipeSpec Located(const PipeSpec& p, const network::Field& at) {
  PipeSpec out = p;
  out.at = at;
  auto place = [&](auto& v, const char* key) {
    if (v) v->at = {at.loc, at.name + "." + key};
  };
  place(out.nps, "nps");
  place(out.schedule, "schedule");
  place(out.od_mm, "od_mm");
  place(out.wall_mm, "wall_mm");
  place(out.id_mm, "id_mm");
  return out;
}

BorePipe Bores::For(const Component& c, const Port& port) {
  const std::string key =
      Num(port.bore, 4) + (c.od && c.wall ? "|" + Num(*c.od, 4) + "|" + Num(*c.wall, 4) : "");
  auto [nps, how] = Nps(port.bore);
  const bool explicit_dims = c.od && c.wall && *c.wall > 0 && 2 * *c.wall < *c.od &&
                             *c.od <= kMaxDiameterMm && c.ports.size() >= 1 &&
                             std::all_of(c.ports.begin(), c.ports.end(),
                                         [&](const Port& p) { return p.bore == port.bore; });
  BorePipe s;
  s.nps = nps;
  const std::string size =
      (inch_ ? Num(port.bore, 3) + " in"
             : Num(port.bore, port.bore == std::round(port.bore) ? 0 : 2) + " mm");
  if (explicit_dims) {
    s.id_mm = *c.od - 2 * *c.wall;
    s.spec.od_mm = Value(Round6(*c.od));
    s.spec.wall_mm = Value(Round6(*c.wall));
    s.spec.label = (nps.empty() ? "bore " + size : "NPS " + nps) + ", OD " + Num(*c.od, 2) + " x " +
                   Num(*c.wall, 2) + " mm (R2_OUTER_DIAM/R2_WALL_THK)";
    return s;
  }
  if (nps.empty()) {
    if (!warned_.count(key)) {
      warned_.insert(key);
      warnings_->push_back({FileOf(port.line),
                            {LocalLine(port.line), 1},
                            c.keyword,
                            "bore " + size +
                                " is no DN, NPS or B36.10M outside diameter; read as "
                                "an inside diameter of " +
                                Num(BoreMm(port.bore), 2) + " mm"});
    }
    s.id_mm = BoreMm(port.bore);
    s.spec.id_mm = Value(Round6(s.id_mm));
    s.spec.label = "bore " + size + " (unknown size, read as ID)";
    return s;
  }
  if (!how.empty() && !warned_.count(key)) {
    warned_.insert(key);
    warnings_->push_back(
        {FileOf(port.line), {LocalLine(port.line), 1}, c.keyword, "bore " + size + " " + how});
  }
  std::string sched = schedule_;
  standards::PipeSize row;
  try {
    row = standards::LookupPipe(nps, sched);
    if (!(row.wall_mm > 0)) throw standards::StandardsError("no wall");
  } catch (const standards::StandardsError&) {
    sched = "STD";
    row = standards::LookupPipe(nps, sched);
    if (!warned_.count("sched" + nps)) {
      warned_.insert("sched" + nps);
      warnings_->push_back({FileOf(port.line),
                            {LocalLine(port.line), 1},
                            c.keyword,
                            "ASME B36.10M has no Sch " + schedule_ + " for NPS " + nps +
                                " (the file gives no wall); used STD"});
    }
  }
  s.id_mm = row.id_mm;
  s.spec.nps = Value(nps);
  s.spec.schedule = Value(row.schedule);
  return s;
}

// NPS for a nominal bore; `how` is non-empty when the reading needs saying.
std::pair<std::string, std::string> Bores::Nps(double bore) const {
  const auto& list = standards::PipeNpsList();
  if (inch_) {
    for (const auto& n : list)
      if (std::abs(standards::NominalInches(n) - bore) < 0.01) return {n, ""};
    return {"", ""};
  }
  for (const auto& [dn, n] : DnTable())
    if (std::abs(dn - bore) < 0.01) return {n, ""};
  for (const auto& n : list)
    if (std::abs(standards::NominalInches(n) * 25.4 - bore) < 0.05) return {n, ""};
  for (const auto& n : list) {
    auto sch = standards::SchedulesFor(n);
    if (sch.empty()) continue;
    double od = standards::LookupPipe(n, sch.front()).od_mm;
    if (std::abs(od - bore) <= 0.01 * od)
      return {n, "is read as the outside diameter of NPS " + n + " (" + Num(od, 1) + " mm)"};
  }
  return {"", ""};
}

}  // namespace pipeclimb::pcf::detail
