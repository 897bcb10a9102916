#include "network/network.h"

#include <sstream>

#include "core/format.h"

namespace pipeclimb::network {
namespace {
std::string Fmt(double v) { return format::Sig(v, 10); }
}  // namespace

std::string Pipe::Describe() const {
  std::ostringstream os;
  if (!label.empty()) return label;
  if (!nps.empty() && !schedule.empty()) {
    os << "NPS " << nps << " Sch " << schedule;
  } else if (od_mm > 0) {
    os << "OD " << Fmt(od_mm) << " x " << Fmt(wall_mm) << " mm";
  } else {
    os << "ID " << Fmt(id_mm) << " mm";
  }
  return os.str();
}

std::string_view ToString(FittingType t) {
  switch (t) {
    case FittingType::kPipe:
      return "pipe";
    case FittingType::kElbow:
      return "elbow";
    case FittingType::kBend:
      return "bend";
    case FittingType::kReducer:
      return "reducer";
    case FittingType::kTee:
      return "tee";
    case FittingType::kCap:
      return "cap";
  }
  return "?";
}

const Arc* Fitting::arc() const {
  if (const auto* e = get<Elbow>()) return e;
  if (const auto* b = get<Bend>()) return b;
  return nullptr;
}

bool Fitting::IntoBranch() const {
  const Tee* t = get<Tee>();
  return t && t->follow_branch;
}

double Fitting::run_mm() const {
  return std::visit(
      [](const auto& k) -> double {
        using K = std::decay_t<decltype(k)>;
        if constexpr (std::is_same_v<K, Tee>)
          return k.center_to_end_mm;
        else if constexpr (std::is_same_v<K, Elbow> || std::is_same_v<K, Bend>)
          return 0.0;
        else
          return k.length_mm;
      },
      kind);
}

std::string Fitting::Describe() const {
  std::ostringstream os;
  switch (type()) {
    case FittingType::kPipe:
      os << "pipe";
      break;
    case FittingType::kElbow: {
      const Elbow& e = *get<Elbow>();
      os << Fmt(e.angle_deg) << "° "
         << (e.radius == Elbow::Radius::kLong    ? "LR "
             : e.radius == Elbow::Radius::kShort ? "SR "
                                                 : "")
         << (e.angle_deg == 180 ? "return" : "elbow");
      break;
    }
    case FittingType::kBend:
      os << Fmt(get<Bend>()->angle_deg) << "° bend";
      break;
    case FittingType::kReducer:
      os << (get<Reducer>()->eccentric ? "eccentric" : "concentric") << " reducer to "
         << pipe_out.Describe();
      break;
    case FittingType::kTee: {
      const Tee& t = *get<Tee>();
      if (t.branch.id_mm < pipe.id_mm)
        os << "reducing tee, branch " << t.branch.Describe();
      else
        os << "tee";
      os << (t.follow_branch ? " (into branch)" : " (run)");
      break;
    }
    case FittingType::kCap:
      os << "cap";
      break;
  }
  return os.str();
}

}  // namespace pipeclimb::network
