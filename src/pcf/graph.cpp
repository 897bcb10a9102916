// The PCF joint graph and the route through it: end points joined within the tolerance, open
// ends, walks along the straightest way (tee runs; --branch choices), and the route chosen.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <unordered_map>

#include "core/units.h"
#include "pcf/detail.h"

namespace pipeclimb::pcf::detail {
namespace {

struct CellHash {
  size_t operator()(const std::array<long long, 3>& k) const {
    return std::hash<long long>()(k[0] * 73856093LL ^ k[1] * 19349663LL ^ k[2] * 83492791LL);
  }
};

struct BranchUse {
  int line = 0;
  std::string port;  // "" = "the way that is not straight on"
  bool used = false;
};

class RouteFinder {
 public:
  explicit RouteFinder(Context& ctx) : ctx_(ctx) {
    for (const auto& b : ctx.opt.branches)
      branches_.push_back({b.line, b.port == "branch" ? "" : b.port, false});
  }

  int ExitPort(int ci, int in, const Vec3& heading) {
    Component& c = ctx_.C(ci);
    switch (c.role) {
      case Role::kCap:
      case Role::kBlind:
        return -1;
      case Role::kStraight:
      case Role::kReducer:
      case Role::kCorner:
      case Role::kOlet:
        return in == 0 ? 1 : 0;
      case Role::kJunction:
        break;
    }
    // A junction: the straightest way on, unless --branch names this one.
    std::vector<int> order;
    for (int k = 0; k < static_cast<int>(c.ports.size()); ++k)
      if (k != in) order.push_back(k);
    auto straightness = [&](int k) {
      Vec3 u = c.ports[k].p - *c.centre;
      return u.norm() > 1e-9 ? u.normalized().dot(heading) : -1.0;
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return straightness(a) > straightness(b) + 1e-9; });
    for (auto& b : branches_) {
      if (b.line != c.line) continue;
      b.used = true;
      if (b.port.empty()) return order.size() > 1 ? order[1] : order[0];
      for (int k = 0; k < static_cast<int>(c.ports.size()); ++k)
        if (c.ports[k].name == b.port) {
          if (k == in)
            throw OptionError("branch", std::to_string(b.line) + ":" + b.port +
                                            ": the route enters the " + c.keyword + " at line " +
                                            ctx_.LineName(c.line) +
                                            " through that port; name another");
          return k;
        }
      std::string list;
      for (const auto& p : c.ports) list += (list.empty() ? "" : ", ") + p.name;
      throw OptionError("branch", std::to_string(b.line) + ":" + b.port + ": the " + c.keyword +
                                      " at line " + ctx_.LineName(c.line) + " has no port " +
                                      b.port + " (allowed: " + list + ")");
    }
    return order[0];
  }

  struct WalkResult {
    std::vector<Step> path;
    double length = 0;
    int turns = 0;           // junctions left other than straight on
    bool clean_end = false;  // ends at an open end or a closed component
    std::vector<Warning> notes;
    std::vector<BranchUse> branches;
  };

  // Walks from an open end along the straightest way (and the --branch choices). It stops where
  // the file's line turns without a fitting or the bore steps without a reducer.
  WalkResult Walk(std::pair<int, int> start) {
    WalkResult w;
    for (auto& b : branches_) b.used = false;
    std::vector<char> visited(ctx_.parsed.comps.size(), 0);
    auto [ci, in] = start;
    const double kInLine = std::cos(units::Rad(3.0));
    std::optional<Vec3> axis;  // the pipe axis arriving at the current component
    while (true) {
      Component& c = ctx_.C(ci);
      visited[ci] = 1;
      Vec3 heading = ctx_.Heading(c, in);
      int out = ExitPort(ci, in, heading);
      Step s{ci, in, out};
      w.path.push_back(s);
      w.length += ctx_.StepLength(s);
      if (out < 0) {
        w.clean_end = true;
        break;
      }
      const bool through_centre =
          c.centre && (c.role == Role::kCorner || c.role == Role::kJunction);
      Vec3 dir_out = c.ports[out].p - (through_centre ? *c.centre : c.ports[in].p);
      dir_out = dir_out.norm() > 1e-9 ? dir_out.normalized() : heading;
      if (c.role == Role::kReducer && axis) dir_out = *axis;  // its chord leans by the offset
      axis = dir_out;
      if (c.role == Role::kJunction && dir_out.dot(heading) < std::cos(units::Rad(2.0))) ++w.turns;
      const int node_index = c.ports[out].node;
      const Node& node = ctx_.graph.nodes[node_index];
      int next = -1, next_port = -1;
      double best = -2;
      int step_line = 0;
      for (auto [cj, k] : node.ports) {
        if (cj == ci) continue;
        if (!ctx_.Connectable(ci, out, cj, k)) {
          step_line = ctx_.C(cj).line;
          continue;
        }
        // A reducer's chord leans by its offset: judge it by its leaning, not as a kink.
        double score = ctx_.C(cj).role == Role::kReducer
                           ? std::max(ctx_.Heading(ctx_.C(cj), k).dot(dir_out), 0.9999)
                           : ctx_.Heading(ctx_.C(cj), k).dot(dir_out);
        if (score > best) {
          best = score;
          next = cj;
          next_port = k;
        }
      }
      if (next < 0) {  // an open end
        w.clean_end = true;
        if (step_line)
          w.notes.push_back({ctx_.FileOf(c.ports[out].line), ctx_.At(c.ports[out].line), c.keyword,
                             "the bore steps without a reducer here (into the component at line " +
                                 ctx_.LineName(step_line) + "); the route ends here"});
        break;
      }
      const int at_line = c.ports[out].line;
      if (node.ports.size() > 2) {
        std::string lines;
        for (auto [cj, k] : node.ports)
          lines += (lines.empty() ? "" : ", ") + ctx_.LineName(ctx_.C(cj).line);
        w.notes.push_back({ctx_.FileOf(at_line), ctx_.At(at_line), c.keyword,
                           std::to_string(node.ports.size()) +
                               " components meet at this end point without a tee (lines " + lines +
                               "); the route takes the one most in line"});
      }
      if (best < kInLine) {
        w.notes.push_back(
            {ctx_.FileOf(at_line), ctx_.At(at_line), c.keyword,
             "the line turns " + Num(units::Deg(std::acos(std::clamp(best, -1.0, 1.0))), 1) +
                 "° at this end point without a bend (into the " + ctx_.C(next).keyword +
                 " at line " + ctx_.LineName(ctx_.C(next).line) + "); the route ends here"});
        break;
      }
      if (visited[next]) {
        w.notes.push_back(
            {ctx_.FileOf(ctx_.C(next).line), ctx_.At(ctx_.C(next).line), "route",
             "the route comes back to the component at this line (a loop); it stops there"});
        break;
      }
      ci = next;
      in = next_port;
    }
    w.branches = branches_;
    return w;
  }

  std::vector<Step> ChooseRoute() {
    if (ctx_.open_nodes.empty()) {
      int line = ctx_.parsed.comps[ctx_.selected.front()].line;
      throw InputError(ctx_.FileOf(line), ctx_.At(line), "route",
                       "pipeline \"" + ctx_.pipeline_name +
                           "\" has no open end to start from (every end "
                           "is capped or joined; " +
                           std::to_string(ctx_.graph.nodes.size()) + " joints)");
    }
    std::vector<std::pair<int, int>> starts;
    if (ctx_.opt.start && ctx_.opt.start->open_end) {
      if (*ctx_.opt.start->open_end >= ctx_.open_nodes.size())
        throw OptionError("start", "open end " + std::to_string(*ctx_.opt.start->open_end) +
                                       " does not exist (the plant has " +
                                       std::to_string(ctx_.open_nodes.size()) + ")");
      starts.push_back(ctx_.open_nodes[*ctx_.opt.start->open_end]);
    } else if (ctx_.opt.start) {
      starts.push_back(FindStart());
    } else {
      starts = ctx_.open_nodes;
    }
    // Fewest turns at junctions (the straightest way along the runs), then the longest.
    std::optional<WalkResult> best;
    auto better = [](const WalkResult& a, const WalkResult& b) {
      if (a.turns != b.turns) return a.turns < b.turns;
      return a.length > b.length + 1e-6;
    };
    for (const auto& n : starts) {
      WalkResult w = Walk(n);
      Candidate r;
      r.start_line = ctx_.C(w.path.front().comp).line;
      r.end_line = ctx_.C(w.path.back().comp).line;
      r.components = static_cast<int>(w.path.size());
      r.turns = w.turns;
      r.length_mm = w.length;
      r.ends = w.clean_end ? "at an end" : (w.notes.empty() ? "" : w.notes.back().message);
      candidates_.push_back(r);
      if (!best || better(w, *best)) best = std::move(w);
    }
    branches_ = best->branches;
    route_length_ = best->length;
    for (auto& n : best->notes) ctx_.warnings.push_back(n);
    for (const auto& b : branches_)
      if (!b.used)
        ctx_.warnings.push_back({"import options",
                                 {},
                                 "branch",
                                 std::to_string(b.line) + (b.port.empty() ? "" : ":" + b.port) +
                                     ": no junction at that line is on the route; ignored"});
    bool any_length = false;
    for (const auto& s : best->path) any_length = any_length || ctx_.StepLength(s) > 0;
    if (!any_length)
      throw InputError(ctx_.FileOf(ctx_.C(best->path.front().comp).line),
                       ctx_.At(ctx_.C(best->path.front().comp).line), "route",
                       "the route from this line has no length");
    return best->path;
  }

  // The open end --start names: by the line of its END-POINT or component, or by its point.
  std::pair<int, int> FindStart() {
    const auto& ends = ctx_.ends;
    std::string list;
    for (size_t i = 0; i < ends.size() && i < 12; ++i)
      list += (list.empty() ? "" : ", ") + std::to_string(ends[i].line) + " (" + ends[i].component +
              " at " + Num(ends[i].point_mm.x() / ctx_.parsed.coord_scale, 1) + "," +
              Num(ends[i].point_mm.y() / ctx_.parsed.coord_scale, 1) + "," +
              Num(ends[i].point_mm.z() / ctx_.parsed.coord_scale, 1) + ")";
    if (ends.size() > 12) list += ", ...";
    const Start& st = *ctx_.opt.start;
    if (st.line) {
      for (size_t i = 0; i < ends.size(); ++i)
        if (ends[i].line == *st.line || ends[i].component_line == *st.line)
          return ctx_.open_nodes[i];
      throw OptionError("start", std::to_string(*st.line) +
                                     " is not the line of an open end of pipeline \"" +
                                     ctx_.pipeline_name + "\" (allowed: " + list + ")");
    }
    const Vec3 q = *st.point * ctx_.parsed.coord_scale;
    int best = -1;
    double bd = std::max(ctx_.opt.tolerance_mm, 1.0);
    for (size_t i = 0; i < ends.size(); ++i) {
      const double d = (ends[i].point_mm - q).norm();
      if (d <= bd) {
        bd = d;
        best = static_cast<int>(i);
      }
    }
    if (best >= 0) return ctx_.open_nodes[best];
    throw OptionError("start", Num(st.point->x(), 1) + "," + Num(st.point->y(), 1) + "," +
                                   Num(st.point->z(), 1) + " is not at an open end of pipeline \"" +
                                   ctx_.pipeline_name + "\" (allowed: one of the lines " + list +
                                   ", or its x,y,z)");
  }

  std::vector<Candidate> candidates_;
  double route_length_ = 0;

 private:
  Context& ctx_;
  std::vector<BranchUse> branches_;
};

}  // namespace

namespace {
const SourceFile* SourceOf(const std::vector<SourceFile>& sources, int line) {
  for (auto it = sources.rbegin(); it != sources.rend(); ++it)
    if (line >= it->first_line) return &*it;
  return sources.empty() ? nullptr : &sources.front();
}
}  // namespace

SourceLoc Context::At(int line) const {
  const auto& fc = parsed.first_col;
  return {LocalLine(line), line > 0 && line < static_cast<int>(fc.size()) ? fc[line] : 1};
}

int Context::LocalLine(int line) const {
  const SourceFile* s = SourceOf(sources, line);
  return s && line > 0 ? line - s->first_line + 1 : line;
}

const std::string& Context::FileOf(int line) const {
  const SourceFile* s = SourceOf(sources, line);
  return s ? s->file : file;
}

std::string Context::LineName(int line) const {
  const SourceFile* s = SourceOf(sources, line);
  if (!s || s == &sources.front()) return std::to_string(line);
  return std::to_string(LocalLine(line)) + " of " +
         std::filesystem::path(s->file).filename().string();
}

bool Context::Closed(int ci) const {
  Role r = parsed.comps[ci].role;
  return r == Role::kCap || r == Role::kBlind;
}

bool Context::Connectable(int ca, int pa, int cb, int pb) const {
  const Component& a = parsed.comps[ca];
  const Component& b = parsed.comps[cb];
  return std::abs(a.ports[pa].bore - b.ports[pb].bore) < 1e-6 || a.role == Role::kReducer ||
         b.role == Role::kReducer;
}

Vec3 Context::Heading(const Component& c, int in) const {
  const Vec3& a = c.ports[in].p;
  Vec3 d = Vec3::Zero();
  if (c.centre && (c.role == Role::kCorner || c.role == Role::kJunction)) d = *c.centre - a;
  if (d.norm() < 1e-9 && c.ports.size() >= 2) d = c.ports[in == 0 ? 1 : 0].p - a;
  return d.norm() > 1e-9 ? d.normalized() : Vec3::UnitX();
}

double Context::StepLength(const Step& s) const {
  const Component& c = C(s.comp);
  if (s.out < 0) return c.end_count == 2 ? (c.ports[0].p - c.ports[1].p).norm() : 0;
  if (c.centre && (c.role == Role::kCorner || c.role == Role::kJunction))
    return (c.ports[s.in].p - *c.centre).norm() + (c.ports[s.out].p - *c.centre).norm();
  return (c.ports[s.out].p - c.ports[s.in].p).norm();
}

Graph BuildGraph(std::vector<Component>& comps, const std::vector<int>& selected, double tol) {
  Graph g;
  std::unordered_map<std::array<long long, 3>, std::vector<int>, CellHash> cells;
  auto key = [&](const Vec3& p) {
    return std::array<long long, 3>{static_cast<long long>(std::floor(p.x() / tol)),
                                    static_cast<long long>(std::floor(p.y() / tol)),
                                    static_cast<long long>(std::floor(p.z() / tol))};
  };
  auto find_or_add = [&](const Vec3& p, int line) {
    auto k = key(p);
    int best = -1;
    double best_d = tol;
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          auto it = cells.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it == cells.end()) continue;
          for (int n : it->second) {
            double d = (g.nodes[n].p - p).norm();
            if (d <= best_d) {
              best_d = d;
              best = n;
            }
          }
        }
    if (best >= 0) {
      if (best_d > g.nodes[best].gap) {
        g.nodes[best].gap = best_d;
        g.nodes[best].gap_line = line;
      }
      return best;
    }
    g.nodes.push_back({p, {}, 0, 0});
    cells[k].push_back(static_cast<int>(g.nodes.size()) - 1);
    return static_cast<int>(g.nodes.size()) - 1;
  };
  for (int ci : selected) {
    Component& c = comps[ci];
    if (c.role == Role::kOlet && c.end_count == 0) continue;  // an opening, placed later
    if ((c.role == Role::kStraight || c.role == Role::kOlet) && c.end_count == 2 &&
        (c.ports[0].p - c.ports[1].p).norm() < tol) {
      c.collapsed = true;  // zero-length PIPE / WELD: nothing between its neighbours
      continue;
    }
    for (size_t k = 0; k < c.ports.size(); ++k) {
      if (c.role == Role::kOlet && k >= 2) break;  // an olet's branch point is not a joint
      int n = find_or_add(c.ports[k].p, c.ports[k].line);
      c.ports[k].node = n;
      g.nodes[n].ports.push_back({ci, static_cast<int>(k)});
    }
  }
  return g;
}

void CollectEnds(Context& ctx) {
  for (size_t n = 0; n < ctx.graph.nodes.size(); ++n) {
    const Node& node = ctx.graph.nodes[n];
    for (auto [ci, k] : node.ports) {
      if (ctx.Closed(ci)) continue;
      bool joined = false;
      for (auto [cj, kj] : node.ports)
        if (cj != ci && ctx.Connectable(ci, k, cj, kj)) joined = true;
      if (joined) continue;
      const Component& c = ctx.parsed.comps[ci];
      ctx.open_nodes.push_back({ci, k});
      ctx.ends.push_back({"", c.ports[k].line, c.line, c.keyword, node.p, c.ports[k].bore});
    }
  }
}

// The port a component is left through when entered at `in`.

void ReportGraphWarnings(Context& ctx, const std::vector<Step>& path) {
  std::vector<char> on(ctx.parsed.comps.size(), 0);
  for (const auto& s : path) on[s.comp] = 1;
  // Gaps at the route's joints.
  std::set<int> route_nodes;
  for (const auto& s : path)
    for (const auto& p : ctx.C(s.comp).ports)
      if (p.node >= 0) route_nodes.insert(p.node);
  for (int n : route_nodes) {
    const Node& node = ctx.graph.nodes[n];
    if (node.gap > 0.01)
      ctx.warnings.push_back({ctx.FileOf(node.gap_line), ctx.At(node.gap_line), "END-POINT",
                              "a gap of " + Num(node.gap, 3) +
                                  " mm to the neighbouring component's end "
                                  "(joined: within --tolerance-mm " +
                                  Num(ctx.opt.tolerance_mm, 3) + ")"});
  }
  // Near misses between open ends: not joined.
  for (size_t i = 0; i < ctx.open_nodes.size() && ctx.open_nodes.size() <= 2000; ++i)
    for (size_t j = i + 1; j < ctx.open_nodes.size(); ++j) {
      double d = (ctx.ends[i].point_mm - ctx.ends[j].point_mm).norm();
      if (d < 1e-9) continue;  // one joint: a bore step, reported on the route
      if (d < 10 * ctx.opt.tolerance_mm)
        ctx.warnings.push_back({ctx.FileOf(ctx.ends[i].line), ctx.At(ctx.ends[i].line), "END-POINT",
                                "open end " + Num(d, 3) + " mm from the open end at line " +
                                    ctx.LineName(ctx.ends[j].line) +
                                    ": not joined (beyond --tolerance-mm " +
                                    Num(ctx.opt.tolerance_mm, 3) + ")"});
    }
  // Components off the route, grouped by connected piece.
  if (ctx.opt.plant) return;
  std::vector<int> off;
  for (int ci : ctx.selected)
    if (!on[ci] && !ctx.C(ci).collapsed &&
        !(ctx.C(ci).role == Role::kOlet && ctx.C(ci).end_count == 0))
      off.push_back(ci);
  std::vector<char> seen(ctx.parsed.comps.size(), 0);
  int groups = 0;
  for (int ci : off) {
    if (seen[ci]) continue;
    std::vector<int> stack{ci}, group;
    seen[ci] = 1;
    while (!stack.empty()) {
      int c = stack.back();
      stack.pop_back();
      group.push_back(c);
      for (const auto& p : ctx.C(c).ports)
        if (p.node >= 0)
          for (auto [cj, k] : ctx.graph.nodes[p.node].ports)
            if (!seen[cj] && !on[cj]) {
              seen[cj] = 1;
              stack.push_back(cj);
            }
    }
    std::sort(group.begin(), group.end());
    ++groups;
    int first = ctx.C(group.front()).line, last = ctx.C(group.back()).line;
    ctx.warnings.push_back({ctx.FileOf(first), ctx.At(first), ctx.C(group.front()).keyword,
                            std::to_string(group.size()) + " component(s) off the route (lines " +
                                ctx.LineName(first) +
                                (last != first ? "-" + ctx.LineName(last) : "") +
                                "); pick another route with --start or --branch"});
  }
  (void)groups;
}

RouteChoice ChooseRoute(Context& ctx) {
  RouteFinder f(ctx);
  RouteChoice out;
  out.path = f.ChooseRoute();
  out.candidates = f.candidates_;
  out.length_mm = f.route_length_;
  return out;
}

}  // namespace pipeclimb::pcf::detail
