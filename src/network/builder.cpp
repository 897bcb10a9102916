// BuildNetwork: a NetworkSpec (from JSON or a PCF) checked and resolved into a Network. Every
// value is checked here, with the place it was written, so both inputs give the same messages.
#include <cmath>

#include "core/format.h"
#include "core/units.h"
#include "network/spec.h"
#include "standards/standards.h"

namespace pipeclimb::network {
namespace {

std::string Fmt(double v) { return format::Sig(v, 10); }

class Builder {
 public:
  explicit Builder(const NetworkSpec& spec) : spec_(spec) {}

  [[noreturn]] void Fail(const Field& at, const std::string& msg) const {
    throw InputError(spec_.file, at.loc, at.name, msg + spec_.note);
  }
  Field Sub(const Field& at, const std::string& key) const { return {at.loc, at.name + "." + key}; }

  double Length(const Given<double>& g, double max = kMaxLengthMm,
                double min = kMinLengthMm) const {
    if (!(g.value >= min) || g.value > max)
      Fail(g.at,
           Fmt(g.value) + " is outside the allowed range [" + Fmt(min) + ", " + Fmt(max) + "] mm");
    return g.value;
  }

  Pipe ResolvePipe(const PipeSpec& s) const {
    Pipe p;
    p.label = s.label;
    if (s.nps) {
      p.nps = s.nps->value;
      try {
        standards::NominalInches(p.nps);
      } catch (const standards::StandardsError& e) {
        Fail(s.nps->at, e.what());
      }
    }
    if (s.schedule) {
      p.schedule = s.schedule->value;
      standards::PipeSize size;
      try {
        size = standards::LookupPipe(p.nps, p.schedule);
      } catch (const standards::StandardsError& e) {
        // An unknown NPS is the NPS's fault; an unknown schedule is the schedule's.
        const bool nps_known = !standards::SchedulesFor(p.nps).empty();
        Fail(nps_known ? s.schedule->at : s.nps->at, e.what());
      }
      p.schedule = size.schedule;
      p.od_mm = size.od_mm;
      p.wall_mm = size.wall_mm;
      p.id_mm = size.id_mm;
      if (p.wall_mm <= 0)
        Fail(s.schedule->at, "the tables list NPS " + p.nps + " Sch " + p.schedule +
                                 " without a metric wall (status " +
                                 std::string(standards::ToString(size.status)) +
                                 "); give od_mm and wall_mm explicitly");
      p.source = "ASME " + size.standard + " NPS " + p.nps + " Sch " + p.schedule + " (" +
                 std::string(standards::ToString(size.status)) + ")";
      return p;
    }
    if (s.nps && standards::SchedulesFor(p.nps).empty()) {
      try {
        standards::LookupPipe(p.nps, "40");
      } catch (const standards::StandardsError& e) {
        Fail(s.nps->at, e.what());
      }
    }
    if (s.od_mm && s.wall_mm) {
      p.od_mm = Length(*s.od_mm, kMaxDiameterMm, kMinDiameterMm);
      p.wall_mm = Length(*s.wall_mm, kMaxDiameterMm, kMinWallMm);
      if (2 * p.wall_mm >= p.od_mm)
        Fail(s.wall_mm->at, Fmt(p.wall_mm) + " leaves no bore in od_mm " + Fmt(p.od_mm) +
                                " (allowed: less than od_mm / 2 = " + Fmt(p.od_mm / 2) + ")");
      p.id_mm = p.od_mm - 2 * p.wall_mm;
      p.source = "explicit od_mm/wall_mm";
      return p;
    }
    if (s.id_mm) {
      p.id_mm = Length(*s.id_mm, kMaxDiameterMm, kMinDiameterMm);
      p.source = "explicit id_mm";
      return p;
    }
    Fail(s.at, "missing field \"schedule\" (an nps needs a schedule, e.g. \"40\")");
  }

  // B16.9 dimension for the fitting's NPS, or a located error saying how to give it explicitly.
  standards::FittingDim Table(const Field& at, const Pipe& pipe, const char* fitting,
                              const char* dim, const std::string& alt) const {
    if (pipe.nps.empty())
      Fail(at, "the pipe has no NPS, so the ASME B16.9 " + std::string(fitting) + " " + dim +
                   " is unknown; give " + alt);
    try {
      return standards::LookupFitting(pipe.nps, fitting, dim);
    } catch (const standards::StandardsError& e) {
      Fail(at, std::string(e.what()) + " (as " + alt + ")");
    }
  }

  static void AddTableDim(Fitting& f, const std::string& name, const standards::FittingDim& d,
                          double used_mm, const std::string& how = "") {
    DimensionUsed u;
    u.name = name;
    u.mm = used_mm;
    u.source = "B16.9 " + d.fitting + " " + d.dimension + " = " + Fmt(d.mm) + " mm" +
               (how.empty() ? "" : " " + how);
    u.status = std::string(standards::ToString(d.status));
    u.note = d.note;
    if (!d.disagreeing.empty())
      u.note += (u.note.empty() ? "" : "; ") + ("disagreeing: " + d.disagreeing);
    f.dims.push_back(u);
  }
  static void AddGivenDim(Fitting& f, const std::string& name, double mm) {
    f.dims.push_back({name, mm, "file", "given", ""});
  }

  // A dimension the file gives (checked as a length), else the B16.9 table's for the fitting.
  double GivenOr(Fitting& f, const std::optional<Given<double>>& given, const char* name,
                 const Pipe& table_pipe, const char* table, const char* dim,
                 const std::string& alt) const {
    if (given) {
      const double mm = Length(*given);
      AddGivenDim(f, name, mm);
      return mm;
    }
    const auto d = Table(f_at_, table_pipe, table, dim, alt);
    AddTableDim(f, name, d, d.mm);
    return d.mm;
  }

  void CheckRadius(const Fitting& f, double radius, const Field& at) const {
    const double bore_r = f.pipe.bore_radius_mm();
    if (radius <= bore_r)
      Fail(at, Fmt(radius) + " mm is not larger than the bore radius " + Fmt(bore_r) +
                   " mm (allowed: radius > bore radius)");
  }

  void Kind(Fitting& f, const PipeFittingSpec& s) const {
    f.kind = PipeFitting{Length(s.length_mm)};
    AddGivenDim(f, "length", s.length_mm.value);
  }

  void Kind(Fitting& f, const ElbowSpec& s) const {
    Elbow e;
    e.angle_deg = s.angle_deg.value;
    if (e.angle_deg != 45 && e.angle_deg != 90 && e.angle_deg != 180)
      Fail(s.angle_deg.at, Fmt(e.angle_deg) +
                               " is not a B16.9 elbow angle (allowed: 45, 90, 180; use a "
                               "\"bend\" for other angles)");
    if (s.radius_mm) {
      e.radius_mm = Length(*s.radius_mm);
      e.radius = Elbow::Radius::kGiven;
      AddGivenDim(f, "R", e.radius_mm);
      CheckRadius(f, e.radius_mm, s.radius_mm->at);
    } else {
      const bool lr = !s.radius || s.radius->value == "long";
      e.radius = lr ? Elbow::Radius::kLong : Elbow::Radius::kShort;
      const Field at = s.radius ? s.radius->at : f_at_;
      const std::string alt = "\"radius_mm\"";
      if (e.angle_deg == 180) {
        auto o = Table(at, f.pipe, lr ? "return180_lr" : "return180_sr", "O", alt);
        e.radius_mm = o.mm / 2;
        AddTableDim(f, "R", o, e.radius_mm, "(R = O/2)");
      } else {
        auto a = Table(at, f.pipe, lr ? "elbow90_lr" : "elbow90_sr", "A", alt);
        e.radius_mm = a.mm;
        AddTableDim(f, "R", a, e.radius_mm, e.angle_deg == 45 ? "(R of the 90° elbow)" : "(R = A)");
        if (e.angle_deg == 45 && lr) {
          if (auto b = standards::FindFitting(f.pipe.nps, "elbow45_lr", "B")) {
            const double b_calc = e.radius_mm * std::tan(units::kPi / 8);
            AddTableDim(f, "B", *b, b->mm,
                        "(table; R tan 22.5° = " + Fmt(std::round(b_calc * 10) / 10) + " mm)");
          }
        }
      }
      CheckRadius(f, e.radius_mm, at);
    }
    e.toward = s.toward.value;
    e.toward_loc = s.toward.at.loc;
    f.kind = e;
  }

  void Kind(Fitting& f, const BendSpec& s) const {
    Bend b;
    b.angle_deg = s.angle_deg.value;
    if (!(b.angle_deg >= kMinBendDeg) || b.angle_deg > 180)
      Fail(s.angle_deg.at, Fmt(b.angle_deg) + " is outside the allowed range [" + Fmt(kMinBendDeg) +
                               ", 180] degrees");
    if (s.radius_mm) {
      b.radius_mm = Length(*s.radius_mm);
      AddGivenDim(f, "R", b.radius_mm);
      CheckRadius(f, b.radius_mm, s.radius_mm->at);
    } else {
      const double k = s.radius_d->value;
      if (!(k > 0) || k > 100)
        Fail(s.radius_d->at, Fmt(k) + " is outside the allowed range (0, 100] diameters");
      if (f.pipe.nps.empty())
        Fail(s.radius_d->at,
             "radius_d needs a pipe with an NPS (R = radius_d x NPS x 25.4 mm); give radius_mm");
      b.radius_mm = k * standards::NominalInches(f.pipe.nps) * 25.4;
      b.radius_d = k;
      f.dims.push_back(
          {"R", b.radius_mm, Fmt(k) + "D, D = NPS " + f.pipe.nps + " x 25.4 mm", "given", ""});
      CheckRadius(f, b.radius_mm, s.radius_d->at);
    }
    b.toward = s.toward.value;
    b.toward_loc = s.toward.at.loc;
    f.kind = b;
  }

  void Kind(Fitting& f, const ReducerSpec& s) const {
    Reducer r;
    r.eccentric = s.eccentric;
    f.pipe_out = ResolvePipe(s.to);
    if (std::abs(f.pipe_out.id_mm - f.pipe.id_mm) < 1e-9)
      Fail(s.to.at, "the pipe after the reducer has the same bore (" + Fmt(f.pipe.id_mm) +
                        " mm) as the pipe before it");
    if (!s.length_mm && !f.pipe.nps.empty() && f.pipe.nps == f.pipe_out.nps)
      Fail(f_at_, "B16.9 has no reducer between two walls of NPS " + f.pipe.nps +
                      " (its H is for a change of size); give \"length_mm\"");
    // B16.9 lists H by the large end.
    const Pipe& large = f.pipe.id_mm >= f.pipe_out.id_mm ? f.pipe : f.pipe_out;
    r.length_mm = GivenOr(f, s.length_mm, "H", large, "reducer", "H", "\"length_mm\"");
    if (s.eccentric) {
      r.flat = s.flat->value;
      r.flat_loc = s.flat->at.loc;
      if (s.offset_mm) {
        const double o = s.offset_mm->value;
        const double lim = std::max(f.pipe.bore_radius_mm(), f.pipe_out.bore_radius_mm());
        if (!(o >= 0) || o > lim)
          Fail(s.offset_mm->at, Fmt(o) + " is outside the allowed range [0, " + Fmt(lim) +
                                    "] mm (at most the larger bore radius)");
        r.offset_mm = o;
      }
    }
    f.kind = r;
  }

  void Kind(Fitting& f, const TeeSpec& s, std::vector<Warning>& warnings) const {
    Tee t;
    t.branch_toward = s.branch_toward.value;
    t.branch_loc = s.branch_toward.at.loc;
    t.branch = s.branch ? ResolvePipe(*s.branch) : f.pipe;
    if (t.branch.id_mm > f.pipe.id_mm + 1e-9)
      Fail(s.branch->at, "branch bore " + Fmt(t.branch.id_mm) + " mm is larger than the run bore " +
                             Fmt(f.pipe.id_mm) + " mm (allowed: at most the run's)");
    t.follow_branch = s.follow_branch;
    const std::string alt = "\"center_to_end_mm\" and \"outlet_mm\"";
    t.center_to_end_mm = GivenOr(f, s.center_to_end_mm, "C", f.pipe, "tee", "C", alt);
    t.outlet_mm = GivenOr(f, s.outlet_mm, "M", f.pipe, "tee", "M", alt);
    if (!s.outlet_mm && t.branch.id_mm < f.pipe.id_mm - 1e-9)
      warnings.push_back({spec_.file, f.loc, f_at_.name,
                          "reducing-tee outlet M is not in the B16.9 tables; used the straight "
                          "tee's M = " +
                              Fmt(t.outlet_mm) + " mm (give outlet_mm to override)"});
    if (t.center_to_end_mm < t.branch.bore_radius_mm())
      Fail(s.center_to_end_mm ? s.center_to_end_mm->at : f_at_,
           "centre-to-end " + Fmt(t.center_to_end_mm) +
               " mm is shorter than the branch bore radius " + Fmt(t.branch.bore_radius_mm()) +
               " mm");
    if (t.outlet_mm < f.pipe.bore_radius_mm())
      Fail(s.outlet_mm ? s.outlet_mm->at : f_at_, "outlet " + Fmt(t.outlet_mm) +
                                                      " mm is shorter than the run bore radius " +
                                                      Fmt(f.pipe.bore_radius_mm()) + " mm");
    f.pipe_out = t.follow_branch ? t.branch : f.pipe;
    f.kind = t;
  }

  void Kind(Fitting& f, const CapSpec& s) const {
    Cap c;
    c.length_mm = GivenOr(f, s.length_mm, "E", f.pipe, "cap", "E", "\"length_mm\"");
    const double bore_r = f.pipe.bore_radius_mm();
    if (c.length_mm < 0.5 * bore_r)
      Fail(s.length_mm ? s.length_mm->at : f_at_,
           Fmt(c.length_mm) + " mm is shorter than the cap's dished head (bore radius / 2 = " +
               Fmt(0.5 * bore_r) + " mm)");
    f.kind = c;
  }

  Network Build() {
    Network net;
    net.file = spec_.file;
    net.format = spec_.format;
    net.name = spec_.name;
    net.description = spec_.description;
    net.pipe = ResolvePipe(spec_.pipe);
    net.start_point = spec_.start_point.value;
    net.start_direction = spec_.start_direction.value.normalized();
    net.start_loc = spec_.start_at.loc;
    if (spec_.start_up) {
      const Vec3 up = spec_.start_up->value;
      if (up.normalized().cross(net.start_direction).norm() < 1e-6)
        Fail(spec_.start_up->at,
             "is parallel to start.direction; give a direction across the pipe");
      net.start_up = up;
    }
    Pipe current = net.pipe;
    net.fittings.reserve(spec_.route.size());
    for (size_t i = 0; i < spec_.route.size(); ++i) {
      const FittingSpec& fs = spec_.route[i];
      f_at_ = fs.at;
      Fitting f;
      f.index = static_cast<int>(i);
      f.loc = fs.at.loc;
      f.source = fs.source;
      f.pipe = fs.pipe ? ResolvePipe(*fs.pipe) : current;
      f.pipe_out = f.pipe;
      std::visit(
          [&](const auto& k) {
            if constexpr (std::is_same_v<std::decay_t<decltype(k)>, TeeSpec>)
              Kind(f, k, net.warnings);
            else
              Kind(f, k);
          },
          fs.kind);
      if (!net.fittings.empty()) {
        const Fitting& prev = net.fittings.back();
        if (prev.type() == FittingType::kCap)
          Fail(fs.at,
               "follows a cap at route[" + std::to_string(prev.index) + "] (a cap ends the route)");
        if (std::abs(prev.pipe_out.id_mm - f.pipe.id_mm) > 1e-6)
          net.warnings.push_back({spec_.file, f.loc, fs.at.name,
                                  "bore steps from " + Fmt(prev.pipe_out.id_mm) + " to " +
                                      Fmt(f.pipe.id_mm) + " mm without a reducer"});
      }
      for (const auto& d : f.dims)
        if (d.status == "conflict" || d.status == "single_unverified")
          net.warnings.push_back({spec_.file, f.loc, fs.at.name,
                                  "uses a disputed B16.9 row: " + d.source + " (" + d.status +
                                      (d.note.empty() ? "" : "; " + d.note) + ")"});
      // A fitting's own pipe is for that fitting only; a reducer, or a tee into its branch,
      // changes the pipe of what follows.
      if (f.type() == FittingType::kReducer || f.IntoBranch()) current = f.pipe_out;
      net.fittings.push_back(std::move(f));
    }
    return net;
  }

 private:
  const NetworkSpec& spec_;
  Field f_at_;  // the fitting being built
};

}  // namespace

Network BuildNetwork(const NetworkSpec& spec) { return Builder(spec).Build(); }

}  // namespace pipeclimb::network
