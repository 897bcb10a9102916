// PCF emission: the chosen route as fittings of a NetworkSpec, located at their PCF lines.
// Straights of one bore merge into one pipe; a slight kink between straights becomes a gentle
// bend; elbows and bends go through their CENTRE-POINT corners; tees on the run keep their branch
// as an opening; olets become openings on their straight; reducers, caps and blind flanges end or
// change the bore. Every approximation is a warning with its line.
#include <algorithm>
#include <cmath>

#include "core/units.h"
#include "network/network.h"
#include "pcf/detail.h"
#include "standards/standards.h"

namespace pipeclimb::pcf::detail {
namespace {

using network::kMinBendDeg;
using network::kMinLengthMm;

class Emitter {
 public:
  explicit Emitter(Context& ctx) : ctx_(ctx) {}

  Emitted Run(const std::vector<Step>& path) {
    Emit(path);
    return std::move(out_);
  }

 private:
  struct Opening {
    double pos = 0;  // along the pending straight from its start
    Vec3 toward = Vec3::Zero();
    double outlet = 0;
    BorePipe pipe;
    int line = 0;
  };

  // Where fitting route[next] and its fields are: the PCF line, as the network builder says it.
  network::Field At(int line, const char* key = nullptr) const {
    network::Field f{ctx_.At(line), "route[" + std::to_string(out_.route.size()) + "]"};
    if (key) f.name += std::string(".") + key;
    return f;
  }
  template <class T>
  Given<T> G(T v, int line, const char* key) const {
    return {std::move(v), At(line, key)};
  }
  template <class T>
  std::optional<Given<T>> Opt(T v, int line, const char* key) const {
    return G(std::move(v), line, key);
  }

  // Appends a fitting; it carries its own pipe when that differs from the running one.
  void AddFitting(network::FittingSpec::Kind kind, const BorePipe& pipe, int line,
                  const std::string& source) {
    network::FittingSpec f;
    f.at = At(line);
    if (pipe != current_) f.pipe = Located(pipe.spec, At(line, "pipe"));
    f.source = source;
    f.kind = std::move(kind);
    out_.route.push_back(std::move(f));
    out_.lines.push_back(line);
  }

  std::string Src(const Component& c) const {
    return "PCF line " + ctx_.LineName(c.line) + ": " + c.keyword;
  }

  void StartPending(const BorePipe& pipe) {
    pending_ = true;
    pend_pipe_ = pipe;
    pend_len_ = 0;
    pend_p0_ = p_;
    pend_lines_.clear();
    pend_open_.clear();
  }

  void Extend(const BorePipe& pipe, double len, int line) {
    if (!pending_ || pipe != pend_pipe_) {
      Flush();
      StartPending(pipe);
    }
    pend_len_ += len;
    p_ += len * d_;
    if (pend_lines_.empty() || pend_lines_.back() != line) pend_lines_.push_back(line);
  }

  // Moves the route's end back by `delta` along the pending straight (a fitting needs the room).
  void Trim(double delta, const Component& c, const std::string& why) {
    if (delta <= 1e-6) return;
    double avail = pending_ ? pend_len_ : 0;
    double t = std::min(delta, avail);
    if (pending_) {
      pend_len_ -= t;
      p_ -= t * d_;
    }
    if (delta - t > 0.01)
      ctx_.warnings.push_back({ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
                               why + "; " + Num(delta - t, 2) +
                                   " mm more than the straight before it, so "
                                   "the route runs that much beyond the file's points"});
  }

  void Flush() {
    if (!pending_) return;
    pending_ = false;
    std::sort(pend_open_.begin(), pend_open_.end(),
              [](const Opening& a, const Opening& b) { return a.pos < b.pos; });
    std::string src = "PCF line";
    if (pend_lines_.size() > 1) src += "s";
    for (size_t i = 0; i < pend_lines_.size() && i < 6; ++i)
      src += (i ? ", " : " ") + std::to_string(pend_lines_[i]);
    if (pend_lines_.size() > 6)
      src += ", ... (" + std::to_string(pend_lines_.size()) + " components)";
    src += pend_lines_.size() > 1 ? ": straight run" : ": straight";
    int line = pend_lines_.empty() ? 0 : pend_lines_.front();
    double cursor = 0;
    auto pipe_piece = [&](double len) {
      if (len < kMinLengthMm) return;  // within the joint tolerance: no fitting of 10 µm
      AddFitting(network::PipeFittingSpec{G(Round6(len), line, "length_mm")}, pend_pipe_, line,
                 src);
    };
    for (const Opening& o : pend_open_) {
      const double c = std::max(o.pipe.bore_r(), 1.0);
      double start = o.pos - c;
      if (start < cursor) start = cursor;
      if (start + 2 * c > pend_len_) start = pend_len_ - 2 * c;
      if (start < cursor - 1e-9) {
        ctx_.warnings.push_back({ctx_.FileOf(o.line), ctx_.At(o.line), "OLET",
                                 "no room for its opening on the straight (" + Num(pend_len_, 1) +
                                     " mm, next to another opening or a fitting); not modelled"});
        continue;
      }
      if (std::abs(start + c - o.pos) > 0.5)
        ctx_.warnings.push_back({ctx_.FileOf(o.line), ctx_.At(o.line), "OLET",
                                 "its opening is moved " + Num(start + c - o.pos, 1) +
                                     " mm along the pipe to fit on the straight"});
      pipe_piece(start - cursor);
      network::TeeSpec t;
      t.branch_toward = G(RoundVec(o.toward, 9), o.line, "branch_toward");
      t.branch = Located(o.pipe.spec, At(o.line, "branch"));
      t.center_to_end_mm = Opt(Round6(c), o.line, "center_to_end_mm");
      t.outlet_mm =
          Opt(Round6(std::max(o.outlet, pend_pipe_.bore_r() + 1e-3)), o.line, "outlet_mm");
      AddFitting(t, pend_pipe_, o.line,
                 "PCF line " + ctx_.LineName(o.line) + ": OLET (branch opening)");
      cursor = start + 2 * c;
    }
    pipe_piece(pend_len_ - cursor);
  }

  // Openings (olets) on the route's straights: component index of the host step -> olets.
  void PlaceOlets(const std::vector<Step>& path) {
    for (int ci : ctx_.selected) {
      const Component& o = ctx_.C(ci);
      if (o.role != Role::kOlet) continue;
      int host = -1;
      for (size_t si = 0; si < path.size(); ++si) {
        const Step& s = path[si];
        const Component& h = ctx_.C(s.comp);
        if (s.out < 0 ||
            !(h.role == Role::kStraight || (h.role == Role::kOlet && h.end_count == 2)))
          continue;
        if (s.comp == ci) {
          host = static_cast<int>(si);
          break;
        }
        Vec3 a = h.ports[s.in].p, b = h.ports[s.out].p;
        Vec3 ab = b - a;
        double L = ab.norm();
        if (L < 1e-9) continue;
        double t = (*o.centre - a).dot(ab) / L;
        double r = (*o.centre - a - t * ab / L).norm();
        double rb = ctx_.bores->For(h, h.ports[s.in]).bore_r();
        if (t >= -ctx_.opt.tolerance_mm && t <= L + ctx_.opt.tolerance_mm &&
            r <= std::max(rb, ctx_.opt.tolerance_mm)) {
          host = static_cast<int>(si);
          break;
        }
      }
      if (host < 0) {
        if (o.end_count == 0)
          ctx_.warnings.push_back(
              {ctx_.FileOf(o.line), ctx_.At(o.line), "OLET",
               "its CENTRE-POINT is on no straight of the route; its branch opening is "
               "off the route"});
        continue;
      }
      olets_[host].push_back(ci);
      out_.olets_on_route.insert(ci);
    }
  }

  void Emit(const std::vector<Step>& path) {
    PlaceOlets(path);
    const Step& first = path.front();
    const Component& c0 = ctx_.C(first.comp);
    out_.start = ctx_.graph.nodes[c0.ports[first.in].node].p;
    out_.start_dir = ctx_.Heading(c0, first.in);
    p_ = out_.start;
    d_ = out_.start_dir;
    current_ = ctx_.bores->For(c0, c0.ports[first.in]);
    out_.first_pipe = current_;
    for (size_t si = 0; si < path.size(); ++si) {
      const Step& s = path[si];
      Component& c = ctx_.C(s.comp);
      const Port& in = c.ports[s.in];
      BorePipe pin = ctx_.bores->For(c, in);
      if (s.out < 0) {
        EmitEnd(c, pin);
        break;
      }
      const Port& out = c.ports[s.out];
      BorePipe pout = ctx_.bores->For(c, out);
      const Vec3 target = ctx_.graph.nodes[out.node].p;
      switch (c.role) {
        case Role::kStraight:
        case Role::kOlet:
          if (std::abs(pin.id_mm - pout.id_mm) > 1e-6) {
            EmitReducer(c, pin, pout, target, s);
          } else {
            EmitStraight(c, pin, target, si);
          }
          break;
        case Role::kReducer:
          if (std::abs(pin.id_mm - pout.id_mm) <= 1e-6) {
            ctx_.warnings.push_back({ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
                                     "both ends have the same bore; read as a straight"});
            EmitStraight(c, pin, target, si);
          } else {
            EmitReducer(c, pin, pout, target, s);
          }
          break;
        case Role::kCorner:
          EmitCorner(c, s, pin, pout, target);
          break;
        case Role::kJunction:
          EmitJunction(c, s, pin, pout, target);
          break;
        case Role::kCap:
        case Role::kBlind:
          EmitEnd(c, pin);
          break;
      }
      out_.expected.push_back({target, out.line});
      if (c.role == Role::kCap || c.role == Role::kBlind) break;
    }
    Flush();
  }

  void EmitStraight(const Component& c, const BorePipe& pipe, const Vec3& target, size_t si) {
    Vec3 v = target - p_;
    // A slight kink at the joint (sloped pipelines, small field deflections): a gentle bend.
    const double kink =
        v.norm() > 1e-6 ? std::acos(std::clamp(v.normalized().dot(d_), -1.0, 1.0)) : 0;
    if (kink > units::Rad(0.01) && kink < units::Rad(3.5) && v.norm() > 1.0) {
      const double R = 6 * pipe.bore_r();
      const double T = R * std::tan(0.5 * kink);
      const Vec3 u = v.normalized();
      ctx_.warnings.push_back({ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
                               "the line kinks " + Num(units::Deg(kink), 2) +
                                   "° where it starts, without a "
                                   "fitting; modelled as a bend of R = " +
                                   Num(R, 1) + " mm (3 x bore)"});
      const Vec3 corner = p_;
      Trim(T, c,
           "the kink's bend (tangent " + Num(T, 1) + " mm) is longer than the straight before it");
      Flush();
      network::BendSpec b;
      b.angle_deg = G(Round6(units::Deg(kink)), c.line, "angle_deg");
      b.radius_mm = Opt(Round6(R), c.line, "radius_mm");
      b.toward = G(RoundVec(u, 12), c.line, "toward");
      AddFitting(b, pipe, c.line, Src(c) + " (kink at its start)");
      Vec3 n = (u - u.dot(d_) * d_).normalized();
      p_ += R * std::sin(kink) * d_ + R * (1 - std::cos(kink)) * n;
      d_ = u;
      (void)corner;
      v = target - p_;
    }
    double L = v.dot(d_);
    double lateral = (v - L * d_).norm();
    if (lateral > std::max(ctx_.opt.tolerance_mm, 0.5) && c.keyword != "WELD")
      ctx_.warnings.push_back({ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
                               "ends " + Num(lateral, 2) +
                                   " mm off the route's axis (the file's line "
                                   "turns " +
                                   Num(units::Deg(std::atan2(lateral, std::max(L, 1e-9))), 2) +
                                   "° here without a bend); the route goes straight on"});
    if (L < -ctx_.opt.tolerance_mm)
      ctx_.warnings.push_back({ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
                               "lies " + Num(-L, 2) +
                                   " mm behind the route's end (the fitting before it "
                                   "needed more room); skipped"});
    double Lu = std::max(L, 0.0);
    Extend(pipe, Lu, c.line);
    auto it = olets_.find(static_cast<int>(si));
    if (it != olets_.end())
      for (int oi : it->second) {
        const Component& o = ctx_.C(oi);
        Vec3 toward = o.ports.back().p - *o.centre;
        Vec3 perp = toward - toward.dot(d_) * d_;
        if (perp.norm() < 1e-6) {
          ctx_.warnings.push_back({ctx_.FileOf(o.line), ctx_.At(o.line), "OLET",
                                   "its branch runs along the pipe; not modelled"});
          continue;
        }
        double ang = units::Deg(std::acos(std::clamp(toward.normalized().dot(d_), -1.0, 1.0)));
        if (std::abs(ang - 90) > 5)
          ctx_.warnings.push_back(
              {ctx_.FileOf(o.line), ctx_.At(o.line), "OLET",
               "branch at " + Num(ang, 1) + "° to the pipe, modelled as perpendicular"});
        Opening op;
        op.pos = (*o.centre - pend_p0_).dot(d_);
        op.toward = perp.normalized();
        op.outlet = toward.norm();
        op.pipe = ctx_.bores->For(o, o.ports.back());
        op.line = o.line;
        if (op.pipe.id_mm > pend_pipe_.id_mm) {
          ctx_.warnings.push_back(
              {ctx_.FileOf(o.line), ctx_.At(o.line), "OLET",
               "branch bore larger than the pipe's; modelled with the pipe's bore"});
          op.pipe = pend_pipe_;
        }
        pend_open_.push_back(op);
      }
  }

  void EmitReducer(const Component& c, const BorePipe& pin, const BorePipe& pout,
                   const Vec3& target, const Step& s) {
    Flush();
    Vec3 v = target - p_;
    double L = v.dot(d_);
    if (L < 1.0) {
      ctx_.warnings.push_back({ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
                               "is " + Num(L, 2) + " mm long along the route; modelled 1 mm long"});
      L = 1.0;
    }
    Vec3 chord = c.ports[s.out].p - c.ports[s.in].p;
    Vec3 lateral = chord - chord.dot(d_) * d_;
    network::ReducerSpec f;
    f.to = Located(pout.spec, At(c.line, "to"));
    f.length_mm = Opt(Round6(L), c.line, "length_mm");
    const double dr = pin.bore_r() - pout.bore_r();
    bool ecc = c.keyword.find("ECCENTRIC") != std::string::npos;
    if (ecc && lateral.norm() > 0.5 && std::abs(dr) > 1e-6) {
      Vec3 flat = (dr > 0 ? 1.0 : -1.0) * lateral.normalized();
      if (c.flat && c.flat->dot(flat) < 0.5)
        ctx_.warnings.push_back(
            {ctx_.FileOf(c.flat_line), ctx_.At(c.flat_line), "FLAT-DIRECTION",
             c.flat_text + " disagrees with the end points (their offset keeps the " +
                 "side towards " + Num(flat.x(), 2) + "," + Num(flat.y(), 2) + "," +
                 Num(flat.z(), 2) + " in line); the end points are used"});
      f.eccentric = true;
      f.flat = Opt(RoundVec(flat, 9), c.line, "flat");
      const double off = std::min(lateral.norm(), std::max(pin.bore_r(), pout.bore_r()));
      if (std::abs(off - std::abs(dr)) > 1e-3) f.offset_mm = Opt(Round6(off), c.line, "offset_mm");
      p_ += L * d_ + (dr > 0 ? off : -off) * flat;
    } else {
      if (ecc)
        ctx_.warnings.push_back(
            {ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
             "its END-POINTs are on one axis (no offset)" +
                 std::string(c.flat ? " though FLAT-DIRECTION says " + c.flat_text : "") +
                 "; modelled as concentric, following the end points"});
      f.eccentric = false;
      p_ += L * d_;
    }
    AddFitting(f, pin, c.line, Src(c));
    current_ = pout;
  }

  // A bend through the corner `cp` from the current direction towards `b_dir` (unit), with
  // tangent legs |a|, |b| in the file.
  void EmitBend(const Component& c, const BorePipe& pipe, const Vec3& cp, const Vec3& a,
                const Vec3& b, bool sharp_ok, const std::string& what) {
    const double la = a.norm(), lb = b.norm();
    const double theta_geom =
        units::kPi - std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
    const Vec3 bh = b.normalized();
    const double theta = std::acos(std::clamp(d_.dot(bh), -1.0, 1.0));
    const double deg = units::Deg(theta), deg_geom = units::Deg(theta_geom);
    if (std::abs(deg - deg_geom) > 0.5)
      ctx_.warnings.push_back({ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
                               "the route arrives at " + Num(std::abs(deg - deg_geom), 2) +
                                   "° to its first leg (END-POINT to CENTRE-POINT); it turns " +
                                   Num(deg, 2) + "° onto its second leg instead of the " +
                                   Num(deg_geom, 2) + "° its points give"});
    double R = 0.5 * (la + lb) / std::tan(0.5 * theta_geom);
    const double rmin = 1.01 * pipe.bore_r();
    std::string src = Src(c);
    if (R < rmin) {
      if (!sharp_ok)
        ctx_.warnings.push_back({ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
                                 "radius " + Num(R, 2) + " mm is not larger than the bore radius " +
                                     Num(pipe.bore_r(), 2) + " mm; modelled with R = " +
                                     Num(rmin, 2) + " mm (1.01 x bore radius)"});
      else
        ctx_.warnings.push_back(
            {ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
             what + " turns " + Num(deg, 1) + "° at its CENTRE-POINT (a mitre, R = " + Num(R, 1) +
                 " mm); modelled as a bend of R = " + Num(rmin, 2) +
                 " mm (1.01 x bore radius), the tightest the model bends; no tracked robot "
                 "passes a mitre"});
      R = rmin;
      src += " (radius raised to 1.01 x bore radius)";
    }
    const double T = R * std::tan(0.5 * theta);
    // Put the bend's corner on the file's CENTRE-POINT (projected on the route's line).
    MeetPoint(T, cp, c,
              "its tangent length " + Num(T, 1) + " mm is longer than the straight before it",
              pipe);
    if (deg < kMinBendDeg) return;  // a turn this small is a straight
    network::BendSpec f;
    f.angle_deg = G(Round6(std::min(deg, 180.0)), c.line, "angle_deg");
    f.radius_mm = Opt(Round6(R), c.line, "radius_mm");
    f.toward = G(RoundVec(bh, 9), c.line, "toward");
    AddFitting(f, pipe, c.line, src);
    // Advance along the arc.
    Vec3 n = (bh - bh.dot(d_) * d_).normalized();
    p_ += R * std::sin(theta) * d_ + R * (1 - std::cos(theta)) * n;
    d_ = bh;
  }

  BorePipe current_pipe_for_gap(const BorePipe& fallback) const {
    return pending_ ? pend_pipe_ : fallback;
  }

  // A fitting that begins `needed` mm before `point` (its corner or centre, projected on the
  // route's line): the straight before it is trimmed, or extended to meet it; then flushed.
  void MeetPoint(double needed, const Vec3& point, const Component& c, const std::string& too_long,
                 const BorePipe& pipe) {
    const double delta = needed - (point - p_).dot(d_);
    if (delta > 0)
      Trim(delta, c, too_long);
    else if (-delta > 1e-3)
      Extend(current_pipe_for_gap(pipe), -delta, c.line);
    Flush();
  }

  void EmitCorner(const Component& c, const Step& s, const BorePipe& pin, const BorePipe& pout,
                  const Vec3& target) {
    Vec3 a = c.ports[s.in].p - *c.centre, b = c.ports[s.out].p - *c.centre;
    if (a.norm() < 1e-6 || b.norm() < 1e-6 || a.normalized().dot(b.normalized()) < -0.99999) {
      // End points in line with the centre: no turn (e.g. a valve written as a BEND).
      if (a.norm() >= 1e-6 && b.norm() >= 1e-6)
        ctx_.warnings.push_back(
            {ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
             "its END-POINTs are in line with its CENTRE-POINT (no turn); read as a straight"});
      else
        ctx_.warnings.push_back(
            {ctx_.FileOf(c.centre_line), ctx_.At(c.centre_line), "CENTRE-POINT",
             "coincides with an END-POINT of the " + c.keyword + "; read as a straight"});
      if (std::abs(pin.id_mm - pout.id_mm) > 1e-6)
        EmitReducer(c, pin, pout, target, s);
      else
        EmitStraight(c, pin, target, static_cast<size_t>(-1));
      return;
    }
    if (a.normalized().dot(b.normalized()) > 0.99999)
      throw InputError(ctx_.FileOf(c.centre_line), ctx_.At(c.centre_line), "CENTRE-POINT",
                       "both END-POINTs of the " + c.keyword + " at line " + ctx_.LineName(c.line) +
                           " lie on one side of it: a 180° turn cannot be written with a corner");
    if (std::abs(pin.id_mm - pout.id_mm) > 1e-6)
      ctx_.warnings.push_back({ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
                               "its ends have different bores; modelled with the inlet's bore"});
    const bool sharp = c.keyword == "VALVE-ANGLE" || c.keyword == "INSTRUMENT-ANGLE";
    if (sharp)
      ctx_.warnings.push_back(
          {ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
           "an angle valve: modelled as a bend through its CENTRE-POINT (its body turns "
           "sharply inside)"});
    EmitBend(c, pin, *c.centre, a, b, sharp, "the angle valve's body");
  }

  void EmitJunction(const Component& c, const Step& s, const BorePipe& pin, const BorePipe& pout,
                    const Vec3& target) {
    (void)target;
    const Vec3 cp = *c.centre;
    Vec3 a = c.ports[s.in].p - cp, b = c.ports[s.out].p - cp;
    if (a.norm() < 1e-6 || b.norm() < 1e-6)
      throw InputError(
          ctx_.FileOf(c.centre_line), ctx_.At(c.centre_line), "CENTRE-POINT",
          "coincides with a port of the " + c.keyword + " at line " + ctx_.LineName(c.line));
    const Vec3 bh = b.normalized();
    const double turn = units::Deg(std::acos(std::clamp(d_.dot(bh), -1.0, 1.0)));
    // The other ports, largest bore first: the branch opening(s) of a run-through.
    std::vector<int> others;
    for (int k = 0; k < static_cast<int>(c.ports.size()); ++k)
      if (k != s.in && k != s.out) others.push_back(k);
    std::stable_sort(others.begin(), others.end(),
                     [&](int x, int y) { return c.ports[x].bore > c.ports[y].bore; });
    if (turn < 2.0) {
      // Straight through: a tee on the run, the other port its branch opening.
      const int k = others.front();
      BorePipe pb = ctx_.bores->For(c, c.ports[k]);
      Vec3 tow = c.ports[k].p - cp;
      Vec3 perp = tow - tow.dot(d_) * d_;
      if (perp.norm() < 1e-6) {
        ctx_.warnings.push_back({ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
                                 "its branch runs along the run; read as a straight"});
        EmitStraight(c, pin, c.ports[s.out].p, static_cast<size_t>(-1));
        return;
      }
      double ang = units::Deg(std::acos(std::clamp(tow.normalized().dot(d_), -1.0, 1.0)));
      if (std::abs(ang - 90) > 5)
        ctx_.warnings.push_back(
            {ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
             "its branch leaves at " + Num(ang, 1) + "° to the run; modelled as perpendicular"});
      if (others.size() > 1)
        ctx_.warnings.push_back(
            {ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
             std::to_string(others.size()) + " branches; the largest is modelled as the opening"});
      if (c.keyword != "TEE" && c.keyword != "TEE-SET-ON" && c.keyword != "TEE-STUB" &&
          c.keyword != "CROSS")
        ctx_.warnings.push_back({ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
                                 "read as a tee on the run (straight through)"});
      if (pb.id_mm > pin.id_mm) {
        ctx_.warnings.push_back({ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
                                 "the route runs through its smaller bore; the branch opening is "
                                 "modelled with the run's bore"});
        pb = pin;
      }
      double C = std::min(a.norm(), b.norm());
      std::string src = Src(c);
      if (C < pb.bore_r()) {
        ctx_.warnings.push_back({ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
                                 "its run is " + Num(a.norm() + b.norm(), 1) +
                                     " mm long, shorter than its branch bore (" +
                                     Num(2 * pb.bore_r(), 1) +
                                     " mm); modelled with centre-to-end " + Num(pb.bore_r(), 1) +
                                     " mm (the pipes either side are shortened)"});
        C = pb.bore_r();
        src += " (centre-to-end raised to the branch bore radius)";
      }
      MeetPoint(C, cp, c,
                "its centre-to-end " + Num(C, 1) + " mm is longer than the straight before it",
                pin);
      network::TeeSpec f;
      f.branch_toward = G(RoundVec(perp.normalized(), 9), c.line, "branch_toward");
      f.branch = Located(pb.spec, At(c.line, "branch"));
      f.center_to_end_mm = Opt(Round6(C), c.line, "center_to_end_mm");
      f.outlet_mm = Opt(Round6(std::max(tow.norm(), pin.bore_r() + 1e-3)), c.line, "outlet_mm");
      AddFitting(f, pin, c.line, src);
      p_ += 2 * C * d_;
      if (std::abs(pin.id_mm - pout.id_mm) > 1e-6)
        ctx_.warnings.push_back({ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
                                 "its run ends have different bores; modelled with the inlet's"});
      return;
    }
    if (std::abs(turn - 90) <= 10) {
      // Into the branch (or out of it): a tee followed into its branch.
      BorePipe pb = pout;
      if (pb.id_mm > pin.id_mm + 1e-9) {
        ctx_.warnings.push_back(
            {ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
             "the route turns from a smaller into a larger bore; the turn is modelled with the "
             "smaller bore"});
        pb = pin;
      }
      Vec3 perp = bh - bh.dot(d_) * d_;
      double C = std::max(a.norm(), pb.bore_r());
      double M = std::max(b.norm(), pin.bore_r() + 1e-3);
      MeetPoint(C, cp, c, "its centre-to-end is longer than the straight before it", pin);
      network::TeeSpec f;
      f.branch_toward = G(RoundVec(perp.normalized(), 9), c.line, "branch_toward");
      f.branch = Located(pb.spec, At(c.line, "branch"));
      f.follow_branch = true;
      f.center_to_end_mm = Opt(Round6(C), c.line, "center_to_end_mm");
      f.outlet_mm = Opt(Round6(M), c.line, "outlet_mm");
      AddFitting(f, pin, c.line, Src(c) + " (turning into " + c.ports[s.out].name + ")");
      current_ = pb;
      p_ += C * d_ + M * perp.normalized();
      d_ = perp.normalized();
      return;
    }
    EmitBend(
        c, pin, cp, a, b, true,
        "the " + c.keyword + "'s way from " + c.ports[s.in].name + " to " + c.ports[s.out].name);
    if (!others.empty())
      ctx_.warnings.push_back({ctx_.FileOf(c.line), ctx_.At(c.line), c.keyword,
                               "the opening of its other port(s) at the turn is not modelled"});
  }

  void EmitEnd(const Component& c, const BorePipe& pipe) {
    // A cap or blind flange: the route ends closed.
    double len = c.end_count == 2 ? (c.ports[0].p - c.ports[1].p).norm() : 0;
    std::string src = Src(c);
    double E = 0;
    if (c.role == Role::kCap) {
      E = len;
      if (E <= 0 && !pipe.nps.empty())
        if (auto e = standards::FindFitting(pipe.nps, "cap", "E")) {
          E = e->mm;
          src += " (length E from ASME B16.9)";
        }
      if (E < 0.5 * pipe.bore_r()) {
        E = 0.5 * pipe.bore_r();
        src += " (length raised to its dished head, bore radius / 2)";
      }
    } else {
      // A flat plate: a cap whose dished head starts at the flange's face.
      E = 0.5 * pipe.bore_r();
      src += std::string(" (") + (c.keyword == "FLANGE-BLIND" ? "blind flange" : "closed end") +
             ": a cap whose head starts at its face)";
    }
    Flush();
    AddFitting(network::CapSpec{Opt(Round6(E), c.line, "length_mm")}, pipe, c.line, src);
    out_.end_closed = true;
  }

  // --- result -------------------------------------------------------------------------------
  Context& ctx_;
  Emitted out_;
  std::map<int, std::vector<int>> olets_;  // host step -> olet components
  Vec3 p_ = Vec3::Zero(), d_ = Vec3::UnitX();
  BorePipe current_;
  bool pending_ = false;
  BorePipe pend_pipe_;
  double pend_len_ = 0;
  Vec3 pend_p0_ = Vec3::Zero();
  std::vector<int> pend_lines_;
  std::vector<Opening> pend_open_;
};

}  // namespace

Emitted EmitRoute(Context& ctx, const std::vector<Step>& path) { return Emitter(ctx).Run(path); }

}  // namespace pipeclimb::pcf::detail
