#include "design/design.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "core/errors.h"
#include "core/files.h"
#include "core/format.h"
#include "core/limits.h"
#include "core/parallel.h"
#include "core/table.h"
#include "core/text.h"
#include "kinematics/paths.h"
#include "records/records.h"
#include "verdicts/verdicts.h"

namespace pipeclimb::design {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kShardFormat = "pipeclimb-design-shard/1";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

InputError CommandLine(const std::string& option, const std::string& message) {
  return InputError("command line", {}, option, message);
}

std::string RobotJson(const robot::Robot& r) {
  std::ostringstream os;
  {
    JsonWriter w(os);
    records::WriteRobotJson(w, r);
  }
  return os.str();
}

// The seeded generator of the hypercube: SplitMix64, so every build draws the same samples.
struct SplitMix {
  unsigned long long x;
  unsigned long long Next() {
    unsigned long long z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double Unit() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

json PlaceJson(const Place& p) {
  return json{{"check", p.check}, {"input", p.input}, {"index", p.index},
              {"type", p.type},   {"s_mm", p.s_mm},   {"mu_deg", p.mu_deg}};
}

Place PlaceFrom(const json& j) {
  Place p;
  p.check = j.at("check").get<std::string>();
  p.input = j.at("input").get<int>();
  p.index = j.at("index").get<int>();
  p.type = j.at("type").get<std::string>();
  p.s_mm = j.at("s_mm").get<double>();
  p.mu_deg = j.at("mu_deg").get<double>();
  return p;
}

// A number as the shard file keeps it: NaN (no margin) as null.
json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double NumFrom(const json& j) { return j.is_null() ? kNaN : j.get<double>(); }

json ResultJson(const VariantResult& r) {
  json ins = json::array();
  for (const auto& in : r.inputs) {
    json j{{"pass", in.pass},
           {"overall", in.overall},
           {"error", in.error},
           {"band_deg", in.band_deg},
           {"recommended_mu_deg",
            in.recommended_mu_deg ? json(*in.recommended_mu_deg) : json(nullptr)},
           {"margin", Num(in.margin)},
           {"margin_at", PlaceJson(in.margin_at)},
           {"reach_mm", in.reach_mm},
           {"end_mm", in.end_mm},
           {"failure", in.failure ? PlaceJson(*in.failure) : json(nullptr)}};
    ins.push_back(j);
  }
  return json{{"variant", r.index}, {"values", r.values}, {"invalid", r.invalid}, {"inputs", ins}};
}

VariantResult ResultFrom(const json& j) {
  VariantResult r;
  r.index = j.at("variant").get<std::size_t>();
  r.values = j.at("values").get<std::vector<double>>();
  r.invalid = j.at("invalid").get<std::string>();
  for (const auto& ji : j.at("inputs")) {
    InputResult in;
    in.pass = ji.at("pass").get<bool>();
    in.overall = ji.at("overall").get<std::string>();
    in.error = ji.at("error").get<std::string>();
    in.band_deg = ji.at("band_deg").get<double>();
    if (!ji.at("recommended_mu_deg").is_null())
      in.recommended_mu_deg = ji.at("recommended_mu_deg").get<double>();
    in.margin = NumFrom(ji.at("margin"));
    in.margin_at = PlaceFrom(ji.at("margin_at"));
    in.reach_mm = ji.at("reach_mm").get<double>();
    in.end_mm = ji.at("end_mm").get<double>();
    if (!ji.at("failure").is_null()) in.failure = PlaceFrom(ji.at("failure"));
    r.inputs.push_back(in);
  }
  return r;
}

// The plan as a shard file's first line holds it (the variants' values are recomputed from it).
json PlanJson(const Plan& p) {
  json inputs = json::array();
  for (size_t i = 0; i < p.inputs.size(); ++i)
    inputs.push_back({{"file", p.inputs[i]}, {"sha256", p.sha256[i]}});
  json axes = json::array();
  for (const auto& a : p.axes)
    axes.push_back({{"field", a.field}, {"from", a.from}, {"to", a.to}, {"step", a.step}});
  return json{{"inputs", inputs},     {"robot", json::parse(p.robot_json)},
              {"axes", axes},         {"samples", p.samples},
              {"seed", p.seed},       {"mus", p.mus},
              {"step_mm", p.step_mm}, {"variants", p.variants.size()}};
}

}  // namespace

std::string ShortName(const std::string& field) {
  const size_t dot = field.rfind('.');
  return dot == std::string::npos ? field : field.substr(dot + 1);
}

Axis ParseVary(const std::string& text, bool sampled) {
  const std::string allowed = sampled ? "FIELD=FROM:TO, e.g. geometry.stroke_mm=4:20"
                                      : "FIELD=FROM:TO:STEP, e.g. "
                                        "geometry.stroke_mm=4:20:2";
  const size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw CommandLine(
        "--vary", "\"" + text::Shown(text) + "\" is not a varied field (allowed: " + allowed + ")");
  const std::string name = text.substr(0, eq);
  Axis a;
  std::vector<std::string> matches;
  for (const auto& f : robot::NumericFields())
    if (name == f.key || name == ShortName(f.key)) matches.push_back(f.key);
  if (matches.size() != 1) {
    std::string keys;
    for (const auto& f : robot::NumericFields())
      keys += (keys.empty() ? "" : ", ") + std::string(f.key);
    throw CommandLine("--vary", "\"" + text::Shown(name) + "\" is " +
                                    (matches.empty() ? "not a numeric robot field" : "ambiguous") +
                                    " (allowed: " + keys + ")");
  }
  a.field = matches.front();
  std::vector<std::string> parts;
  std::stringstream ss(text.substr(eq + 1));
  for (std::string part; std::getline(ss, part, ':');) parts.push_back(part);
  if (text.back() == ':') parts.push_back("");
  if (parts.size() != (sampled ? 2u : 3u) && !(sampled && parts.size() == 3))
    throw CommandLine("--vary",
                      "\"" + text::Shown(text) + "\" is not a range (allowed: " + allowed + ")");
  std::vector<double> v;
  for (const auto& part : parts) {
    const auto x = text::ParseDecimal(part);
    if (!x)
      throw CommandLine("--vary", "\"" + text::Shown(part) + "\" in \"" + text::Shown(text) +
                                      "\" is not a number (allowed: " + allowed + ")");
    v.push_back(*x);
  }
  a.from = v[0];
  a.to = v[1];
  a.step = v.size() > 2 ? v[2] : 0;
  const robot::NumericField* field = nullptr;
  for (const auto& f : robot::NumericFields())
    if (a.field == f.key) field = &f;
  const std::string range =
      "[" + format::Sig(field->lo, 10) + ", " + format::Sig(field->hi, 10) + "]";
  if (a.from < field->lo || a.to > field->hi || !(a.to >= a.from))
    throw CommandLine("--vary", "\"" + text::Shown(text) + "\": " + a.field + " from " +
                                    format::Sig(a.from, 10) + " to " + format::Sig(a.to, 10) +
                                    " (allowed: FROM <= TO within " + range +
                                    ", the field's range)");
  if (!sampled) {
    if (!(a.step > 0))
      throw CommandLine("--vary", "\"" + text::Shown(text) + "\": step " + format::Sig(a.step, 10) +
                                      " (allowed: a step > 0)");
    const double n = std::floor((a.to - a.from) / a.step * (1 + 1e-12) + 1e-9) + 1;
    if (n > static_cast<double>(limits::kMaxDesignVariants))
      throw CommandLine("--vary", "\"" + text::Shown(text) + "\" has " + format::Sig(n, 6) +
                                      " values (allowed: at most " +
                                      std::to_string(limits::kMaxDesignVariants) + ")");
    for (long i = 0; i < static_cast<long>(n); ++i) a.values.push_back(a.from + i * a.step);
  }
  return a;
}

Plan MakePlan(const std::vector<std::string>& inputs, const robot::Robot& base,
              std::vector<Axis> axes, int samples, unsigned long seed, std::vector<double> mus,
              double step_mm) {
  Plan p;
  p.inputs = inputs;
  for (const auto& in : inputs) p.sha256.push_back(files::Sha256File(in));
  p.robot_json = RobotJson(base);
  p.robot_name = base.name;
  p.axes = std::move(axes);
  p.samples = samples;
  p.seed = seed;
  p.mus = std::move(mus);
  p.step_mm = step_mm;
  for (size_t i = 0; i < p.axes.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (p.axes[i].field == p.axes[j].field)
        throw CommandLine("--vary",
                          p.axes[i].field + " is varied twice (allowed: each field once)");
  if (samples > 0) {
    if (static_cast<size_t>(samples) > limits::kMaxDesignVariants)
      throw CommandLine("--samples", std::to_string(samples) + " (allowed: at most " +
                                         std::to_string(limits::kMaxDesignVariants) + ")");
    SplitMix rng{seed};
    const size_t n = static_cast<size_t>(samples);
    p.variants.assign(n, std::vector<double>(p.axes.size()));
    for (size_t a = 0; a < p.axes.size(); ++a) {
      std::vector<size_t> strata(n);
      for (size_t i = 0; i < n; ++i) strata[i] = i;
      for (size_t i = n; i-- > 1;) std::swap(strata[i], strata[rng.Next() % (i + 1)]);
      const Axis& ax = p.axes[a];
      for (size_t i = 0; i < n; ++i)
        p.variants[i][a] = ax.from + (ax.to - ax.from) * (strata[i] + rng.Unit()) / n;
    }
    return p;
  }
  double count = 1;
  for (const auto& a : p.axes) count *= static_cast<double>(a.values.size());
  if (count > static_cast<double>(limits::kMaxDesignVariants))
    throw CommandLine("--vary", "the grid has " + format::Sig(count, 6) +
                                    " variants (allowed: at most " +
                                    std::to_string(limits::kMaxDesignVariants) +
                                    "; fewer values, or --samples N)");
  const size_t n = static_cast<size_t>(count);
  for (size_t v = 0; v < n; ++v) {
    std::vector<double> vals(p.axes.size());
    size_t rest = v;
    for (size_t a = p.axes.size(); a-- > 0;) {
      vals[a] = p.axes[a].values[rest % p.axes[a].values.size()];
      rest /= p.axes[a].values.size();
    }
    p.variants.push_back(vals);
  }
  return p;
}

robot::Robot VariantRobot(const Plan& plan, std::size_t v) {
  json doc = json::parse(plan.robot_json);
  const std::vector<double>& vals = plan.variants.at(v);
  for (size_t a = 0; a < plan.axes.size(); ++a) {
    const std::string& key = plan.axes[a].field;
    const size_t dot = key.find('.');
    json& slot = dot == std::string::npos ? doc[key] : doc[key.substr(0, dot)][key.substr(dot + 1)];
    if (key == "geometry.module_length_mm") {
      const double scale = vals[a] / slot.get<double>();
      for (const char* list : {"roller_offsets_mm", "linkage_offsets_mm"})
        for (auto& x : doc["geometry"][list]) x = x.get<double>() * scale;
    }
    slot = vals[a];
  }
  std::string name = doc["name"].get<std::string>() + " [";
  for (size_t a = 0; a < plan.axes.size(); ++a)
    name += (a ? ", " : "") + ShortName(plan.axes[a].field) + " " + format::Sig(vals[a], 10);
  doc["name"] = name + "]";
  return robot::ReadRobot(doc.dump(2), "variant " + std::to_string(v));
}

int VariantResult::Passes() const {
  int n = 0;
  for (const auto& in : inputs) n += in.passes();
  return n;
}

bool VariantResult::Pass() const {
  return invalid.empty() && !inputs.empty() && Passes() == static_cast<int>(inputs.size());
}

double VariantResult::BandDeg() const {
  double b = inputs.empty() ? 0 : std::numeric_limits<double>::infinity();
  for (const auto& in : inputs) b = std::min(b, in.band_deg);
  return b;
}

double VariantResult::Margin() const {
  if (!Pass()) return kNaN;
  double m = std::numeric_limits<double>::infinity();
  for (const auto& in : inputs) m = std::min(m, in.margin);
  return m;
}

std::optional<Place> VariantResult::Limit() const {
  if (!invalid.empty()) return std::nullopt;
  for (const auto& in : inputs)
    if (!in.passes()) return in.failure;
  const InputResult* least = nullptr;
  for (const auto& in : inputs)
    if (!least || in.margin < least->margin) least = &in;
  if (!least) return std::nullopt;
  return least->margin_at;
}

Engine::Engine(const Plan& plan, const study::Options& options) : plan_(plan) {
  const robot::Robot base = robot::ReadRobot(plan.robot_json, "the base robot");
  for (const auto& in : plan.inputs) {
    auto s = std::make_unique<study::Study>(in, base, options);
    s->wall();  // built once, here: the variants share it (read-only) on every thread
    inputs_.push_back(std::move(s));
  }
}

Engine::~Engine() = default;

int Engine::Threads(int requested) const {
  for (const auto& s : inputs_)
    if (s->wall().UsesMesh()) return 1;
  return requested;
}

VariantResult Engine::Evaluate(std::size_t v) const {
  VariantResult r;
  r.index = v;
  r.values = plan_.variants.at(v);
  robot::Robot robot;
  try {
    robot = VariantRobot(plan_, v);
  } catch (const InputError& e) {
    r.invalid = e.field() + ": " + e.message();
    return r;
  }
  for (size_t i = 0; i < inputs_.size(); ++i) {
    study::Study& s = *inputs_[i];
    const network::Route& route = s.route();
    InputResult in;
    in.margin = kNaN;
    try {
      const kinematics::Timeline tl = kinematics::MakeTimeline(route, robot);
      in.end_mm = tl.end_s_mm;
    } catch (const InputError& e) {
      in.overall = "error";
      in.error = e.message();
      r.inputs.push_back(in);
      continue;
    }
    // The verdict work of `check` on the shared route and wall model, one thread per variant.
    const verdicts::CheckResult res =
        verdicts::Check(route, robot, s.wall(), plan_.mus, plan_.step_mm, 1);
    in.overall = std::string(res.Overall());
    in.pass = !res.pass_band_deg.empty();
    for (const auto& b : res.pass_band_deg) in.band_deg += b[1] - b[0];
    in.recommended_mu_deg = res.recommended_mu_deg;
    in.end_mm = res.end_s_mm;
    const verdicts::Orientation* best = nullptr;      // the passing roll with the largest margin
    const verdicts::Orientation* farthest = nullptr;  // the roll that gets farthest
    for (const auto& o : res.orientations) {
      if (o.complete && o.verdict != verdicts::Status::kFail &&
          (!best || o.min_normalised > best->min_normalised))
        best = &o;
      if (!farthest || o.reach_mm > farthest->reach_mm) farthest = &o;
    }
    if (farthest) in.reach_mm = farthest->reach_mm;
    auto place = [&](const verdicts::Verdict& v) {
      return Place{std::string(v.name()), static_cast<int>(i), v.index, v.type, v.s_mm, v.mu_deg};
    };
    if (best && in.pass) {
      in.margin = best->min_normalised;
      const verdicts::Verdict* least = nullptr;
      double least_n = std::numeric_limits<double>::infinity();
      for (const auto& c : best->checks) {
        const double scale = verdicts::MarginScale(robot, c.check);
        if (scale > 0 && std::isfinite(c.margin) && c.margin / scale < least_n) {
          least_n = c.margin / scale;
          least = &c;
        }
      }
      if (least) in.margin_at = place(*least);
    } else {
      if (farthest && farthest->first_failure) in.failure = place(*farthest->first_failure);
    }
    r.inputs.push_back(in);
  }
  return r;
}

Shard ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  const auto k =
      slash == std::string::npos ? std::nullopt : text::ParseWhole(text.substr(0, slash));
  const auto n =
      slash == std::string::npos ? std::nullopt : text::ParseWhole(text.substr(slash + 1));
  if (!k || !n || *n < 1 || *n > 100000 || *k < 1 || *k > *n)
    throw CommandLine("--shard", "\"" + text::Shown(text) +
                                     "\" is not a shard (allowed: K/N with 1 <= K <= N <= 100000, "
                                     "e.g. 3/8)");
  return {static_cast<int>(*k), static_cast<int>(*n)};
}

std::optional<Shard> ShardFromEnvironment() {
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (!id || !count) return std::nullopt;
  const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
  const auto i = text::ParseWhole(id), n = text::ParseWhole(count);
  const auto m = min ? text::ParseWhole(min) : std::optional<long long>(0);
  if (!i || !n || !m || *i - *m < 0 || *i - *m >= *n || *n > 100000)
    throw InputError("environment", {}, "SLURM_ARRAY_TASK_ID",
                     std::string("task ") + id + " of " + count + " (min " + (min ? min : "unset") +
                         ") is not a shard (allowed: MIN <= ID < MIN + COUNT, COUNT <= 100000)");
  return Shard{static_cast<int>(*i - *m + 1), static_cast<int>(*n)};
}

std::string ShardFile(const std::string& dir, const Shard& s) {
  return (fs::path(dir) /
          ("shard-" + std::to_string(s.k) + "-of-" + std::to_string(s.n) + ".jsonl"))
      .string();
}

namespace {

// A results file's lines: the header's plan and the variants, or InputError at the first wrong
// line. A last line without its newline (cut short by a kill) is left out; *good_bytes is where
// the whole lines end.
json ReadShardFile(const std::string& path, std::vector<VariantResult>* out, size_t* good_bytes) {
  const std::string data = files::ReadInputFile(path, "results file", std::size_t(1) << 32);
  json header;
  size_t pos = 0;
  int line = 0;
  *good_bytes = 0;
  while (pos < data.size()) {
    const size_t nl = data.find('\n', pos);
    if (nl == std::string::npos) break;  // cut short: dropped
    ++line;
    const std::string text = data.substr(pos, nl - pos);
    json j;
    try {
      j = json::parse(text);
      if (line == 1) {
        if (j.at("format") != kShardFormat)
          throw InputError(path, {line, 1}, "format",
                           "\"" + text::Shown(j.at("format").dump()) +
                               "\" is not allowed (allowed: " + kShardFormat + ")");
        header = j;
      } else {
        out->push_back(ResultFrom(j));
      }
    } catch (const json::exception& e) {
      throw InputError(path, {line, 1}, line == 1 ? "header" : "variant",
                       std::string("not a design result (") + e.what() + ")");
    }
    pos = nl + 1;
    *good_bytes = pos;
  }
  if (header.is_null())
    throw InputError(path, {1, 1}, "header", "no plan line (the file is empty or cut short)");
  return header;
}

void AppendLine(int fd, const std::string& line, const std::string& path) {
  size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw OutputError("cannot write " + path + ": " + std::strerror(errno));
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL)
    throw OutputError("cannot sync " + path + ": " + std::strerror(errno));
}

}  // namespace

ShardRun RunShard(const Plan& plan, const Engine& engine, const Shard& shard,
                  const std::string& dir, int threads,
                  const std::function<void(std::size_t, std::size_t)>& progress) {
  ShardRun run;
  run.file = ShardFile(dir, shard);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create " + dir + ": " + ec.message());
  json header{{"format", kShardFormat},
              {"plan", PlanJson(plan)},
              {"shard", {shard.k, shard.n}},
              {"tool", "pipeclimb"}};
  std::vector<bool> have(plan.variants.size(), false);
  size_t good = 0;
  bool fresh = !fs::exists(run.file);
  if (!fresh) {
    std::vector<VariantResult> old;
    const json h = ReadShardFile(run.file, &old, &good);
    if (h.at("plan") != header.at("plan") || h.at("shard") != header.at("shard"))
      throw InputError(run.file, {1, 1}, "plan",
                       "these results are of another plan or shard (the inputs, their bytes, the "
                       "robot, the axes, the rolls or the stations differ); allowed: the same "
                       "command, or another --results folder");
    for (const auto& r : old)
      if (r.index < have.size()) have[r.index] = true;
  }
  const int fd = ::open(run.file.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError("cannot open " + run.file + ": " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  // Drop a line cut short by a kill; then append.
  if (::ftruncate(fd, static_cast<off_t>(good)) != 0 ||
      ::lseek(fd, static_cast<off_t>(good), SEEK_SET) < 0)
    throw OutputError("cannot write " + run.file + ": " + std::strerror(errno));
  if (fresh || good == 0) AppendLine(fd, header.dump() + "\n", run.file);
  std::vector<size_t> todo;
  for (size_t v = static_cast<size_t>(shard.k - 1); v < plan.variants.size();
       v += static_cast<size_t>(shard.n)) {
    ++run.variants;
    if (have[v])
      ++run.reused;
    else
      todo.push_back(v);
  }
  std::mutex m;
  size_t done = 0;
  ParallelFor(todo.size(), engine.Threads(threads), [&](size_t i) {
    const VariantResult r = engine.Evaluate(todo[i]);
    const std::string line = ResultJson(r).dump() + "\n";
    std::lock_guard<std::mutex> lock(m);
    AppendLine(fd, line, run.file);
    ++run.computed;
    if (progress) progress(++done, todo.size());
  });
  return run;
}

std::vector<VariantResult> RunAll(const Plan& plan, const Engine& engine, int threads,
                                  const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<VariantResult> out(plan.variants.size());
  std::mutex m;
  size_t done = 0;
  ParallelFor(out.size(), engine.Threads(threads), [&](size_t v) {
    // Through the shard files' encoding, so a run in one piece and a merge read the same numbers.
    out[v] = ResultFrom(json::parse(ResultJson(engine.Evaluate(v)).dump()));
    std::lock_guard<std::mutex> lock(m);
    if (progress) progress(++done, out.size());
  });
  return out;
}

std::vector<VariantResult> Merge(const std::string& dir, Plan* plan) {
  std::vector<std::string> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(dir, {}, "--merge", "is not a folder of design results");
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("shard-", 0) == 0 && e.path().extension() == ".jsonl")
      files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty())
    throw InputError(dir, {}, "--merge", "holds no results (shard-K-of-N.jsonl files)");
  json first;
  std::map<size_t, VariantResult> by_index;
  std::map<size_t, std::string> where;
  for (const auto& f : files) {
    std::vector<VariantResult> rs;
    size_t good = 0;
    const json h = ReadShardFile(f, &rs, &good);
    if (first.is_null())
      first = h;
    else if (h.at("plan") != first.at("plan"))
      throw InputError(f, {1, 1}, "plan",
                       "its plan differs from " + files.front() +
                           "'s (allowed: shards of one `design` command)");
    for (const auto& r : rs) {
      const std::string text = ResultJson(r).dump();
      auto it = by_index.find(r.index);
      if (it != by_index.end()) {
        if (ResultJson(it->second).dump() != text)
          throw InputError(
              f, {}, "variant " + std::to_string(r.index),
              "differs from the same variant in " + where[r.index] + " (allowed: the same result)");
        continue;
      }
      by_index[r.index] = r;
      where[r.index] = f;
    }
  }
  const json& jp = first.at("plan");
  Plan p;
  try {
    for (const auto& in : jp.at("inputs")) {
      p.inputs.push_back(in.at("file").get<std::string>());
      p.sha256.push_back(in.at("sha256").get<std::string>());
    }
    p.robot_json = jp.at("robot").dump(2) + "\n";
    p.robot_name = jp.at("robot").at("name").get<std::string>();
    p.samples = jp.at("samples").get<int>();
    p.seed = jp.at("seed").get<unsigned long>();
    p.mus = jp.at("mus").get<std::vector<double>>();
    p.step_mm = jp.at("step_mm").get<double>();
    for (const auto& ja : jp.at("axes")) {
      Axis a;
      a.field = ja.at("field").get<std::string>();
      a.from = ja.at("from").get<double>();
      a.to = ja.at("to").get<double>();
      a.step = ja.at("step").get<double>();
      p.axes.push_back(a);
    }
  } catch (const json::exception& e) {
    throw InputError(files.front(), {1, 1}, "plan",
                     std::string("not a design plan (") + e.what() + ")");
  }
  const size_t n = jp.at("variants").get<size_t>();
  std::string missing;
  int shown = 0, count = 0;
  std::vector<VariantResult> out;
  for (size_t v = 0; v < n; ++v) {
    auto it = by_index.find(v);
    if (it == by_index.end()) {
      ++count;
      if (shown++ < 10) missing += (missing.empty() ? "" : ", ") + std::to_string(v);
      continue;
    }
    p.variants.push_back(it->second.values);
    out.push_back(it->second);
  }
  if (count)
    throw InputError(dir, {}, "--merge",
                     std::to_string(count) + " of " + std::to_string(n) +
                         " variants have no results yet (" + missing + (count > 10 ? ", ..." : "") +
                         "): run their shards again (finished variants are kept)");
  for (size_t a = 0; a < p.axes.size() && p.samples == 0; ++a)
    p.axes[a].values =
        ParseVary(p.axes[a].field + "=" + format::Sig(p.axes[a].from, 17) + ":" +
                      format::Sig(p.axes[a].to, 17) + ":" + format::Sig(p.axes[a].step, 17),
                  false)
            .values;
  *plan = p;
  return out;
}

std::vector<double> BaseValues(const Plan& plan) {
  const robot::Robot base = robot::ReadRobot(plan.robot_json, "the base robot");
  std::vector<double> out;
  for (const auto& a : plan.axes)
    for (const auto& f : robot::NumericFields())
      if (a.field == f.key) out.push_back(base.*(f.member));
  return out;
}

Summary Summarise(const Plan& plan, const std::vector<VariantResult>& results) {
  Summary s;
  s.variants = results.size();
  // Margins equal to 1e-9 of the scale are a tie (the same check limiting them): the variant
  // nearer the base robot (in each axis's range) wins, then the lower index.
  const std::vector<double> base = BaseValues(plan);
  auto distance = [&](const VariantResult& r) {
    double d = 0;
    for (size_t a = 0; a < plan.axes.size(); ++a) {
      const double span = plan.axes[a].to - plan.axes[a].from;
      const double x = span > 0 ? (r.values[a] - base[a]) / span : 0;
      d += x * x;
    }
    return d;
  };
  for (size_t i = 0; i < results.size(); ++i) {
    const VariantResult& r = results[i];
    s.valid += r.invalid.empty();
    if (!r.Pass()) continue;
    ++s.feasible;
    if (!s.most_robust) {
      s.most_robust = i;
      continue;
    }
    const VariantResult& best = results[*s.most_robust];
    const double dm = r.Margin() - best.Margin();
    if (dm > 1e-9 || (std::abs(dm) <= 1e-9 && distance(r) < distance(best) - 1e-12))
      s.most_robust = i;
  }
  s.fraction = s.variants ? static_cast<double>(s.feasible) / s.variants : 0;
  return s;
}

std::string LimitText(const Plan& plan, const VariantResult& r) {
  if (!r.invalid.empty()) return "no robot: " + r.invalid;
  if (const auto l = r.Limit()) return Describe(plan, *l);
  for (const auto& in : r.inputs)
    if (!in.error.empty()) return in.error;
  return "";
}

std::string Describe(const Plan& plan, const Place& p) {
  const std::string net = p.input >= 0 && p.input < static_cast<int>(plan.inputs.size())
                              ? fs::path(plan.inputs[p.input]).stem().string()
                              : "?";
  return p.check + ", " + net + " route[" + std::to_string(p.index) + "] " + p.type;
}

namespace {

void WritePlace(JsonWriter& w, const Plan& plan, const Place& p) {
  w.BeginObject();
  w.Field("check", p.check);
  w.Field("index", p.index);
  w.Field("input", p.input >= 0 ? plan.inputs[p.input] : std::string());
  w.Field("mu_deg", p.mu_deg);
  w.Field("s_mm", p.s_mm);
  w.Field("type", p.type);
  w.EndObject();
}

}  // namespace

void WriteDesignJson(JsonWriter& w, const Plan& plan, const std::vector<VariantResult>& results) {
  const Summary s = Summarise(plan, results);
  w.BeginObject();
  w.Key("axes").BeginArray();
  for (const auto& a : plan.axes) {
    w.BeginObject();
    w.Field("field", a.field);
    w.Field("from", a.from);
    if (plan.samples == 0) w.Field("step", a.step);
    w.Field("to", a.to);
    if (plan.samples == 0) w.Field("values", static_cast<long>(a.values.size()));
    w.EndObject();
  }
  w.EndArray();
  w.Field("feasible", static_cast<long>(s.feasible));
  w.Field("feasible_fraction", s.fraction);
  w.Field("format", "pipeclimb-design/1");
  w.Key("inputs").BeginArray();
  for (size_t i = 0; i < plan.inputs.size(); ++i) {
    w.BeginObject();
    w.Field("file", plan.inputs[i]);
    w.Field("sha256", plan.sha256[i]);
    w.EndObject();
  }
  w.EndArray();
  w.Key("most_robust");
  if (s.most_robust)
    w.Value(static_cast<long>(*s.most_robust));
  else
    w.Null();
  w.Key("mus_deg").BeginArray();
  for (double m : plan.mus) w.Value(m);
  w.EndArray();
  w.Field("robot", plan.robot_name);
  w.Field("samples", plan.samples);
  if (plan.samples > 0) w.Field("seed", static_cast<long>(plan.seed));
  w.Field("step_mm", plan.step_mm);
  w.Key("variants").BeginArray();
  for (const auto& r : results) {
    w.BeginObject();
    w.Field("band_deg", r.BandDeg());
    w.Field("index", static_cast<long>(r.index));
    w.Key("inputs").BeginArray();
    for (const auto& in : r.inputs) {
      w.BeginObject();
      w.Field("band_deg", in.band_deg);
      w.Field("end_mm", in.end_mm);
      if (!in.error.empty()) w.Field("error", in.error);
      w.Key("failure");
      if (in.failure)
        WritePlace(w, plan, *in.failure);
      else
        w.Null();
      w.Field("margin", in.margin);
      w.Key("margin_at");
      if (in.passes())
        WritePlace(w, plan, in.margin_at);
      else
        w.Null();
      w.Field("overall", in.overall);
      w.Field("pass", in.pass);
      w.Field("reach_mm", in.reach_mm);
      w.Key("recommended_mu_deg");
      if (in.recommended_mu_deg)
        w.Value(*in.recommended_mu_deg);
      else
        w.Null();
      w.EndObject();
    }
    w.EndArray();
    if (!r.invalid.empty()) w.Field("invalid", r.invalid);
    w.Key("limit");
    if (const auto l = r.Limit())
      WritePlace(w, plan, *l);
    else
      w.Null();
    w.Field("margin", r.Margin());
    w.Field("pass", r.Pass());
    w.Field("passes", r.Passes());
    w.Key("values").BeginObject(true);  // in the axes' order
    for (size_t a = 0; a < plan.axes.size(); ++a) w.Field(plan.axes[a].field, r.values[a]);
    w.EndObject();
    w.EndObject();
  }
  w.EndArray();
  w.EndObject();
}

void WriteDesignCsv(std::ostream& os, const Plan& plan, const std::vector<VariantResult>& results) {
  auto csv = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  auto num = [](double v) { return std::isfinite(v) ? format::Sig(v, 17) : std::string(); };
  os << "variant";
  for (const auto& a : plan.axes) os << "," << a.field;
  os << ",pass,input,overall,band_deg,recommended_mu_deg,margin,margin_check,margin_index,"
        "margin_type,margin_s_mm,margin_mu_deg,reach_mm,end_mm,failure_check,failure_index,"
        "failure_type,failure_s_mm,failure_mu_deg,error\n";
  for (const auto& r : results) {
    auto row = [&](const std::string& input, const InputResult* in) {
      os << r.index;
      for (double v : r.values) os << "," << num(v);
      os << "," << (r.Pass() ? "true" : "false") << "," << csv(input);
      if (!in) {
        os << ",invalid" << std::string(17, ',') << csv(r.invalid) << "\n";
        return;
      }
      os << "," << in->overall << "," << num(in->band_deg) << ","
         << (in->recommended_mu_deg ? num(*in->recommended_mu_deg) : "") << "," << num(in->margin);
      if (in->passes())
        os << "," << in->margin_at.check << "," << in->margin_at.index << "," << in->margin_at.type
           << "," << num(in->margin_at.s_mm) << "," << num(in->margin_at.mu_deg);
      else
        os << ",,,,,";
      os << "," << num(in->reach_mm) << "," << num(in->end_mm);
      if (in->failure)
        os << "," << in->failure->check << "," << in->failure->index << "," << in->failure->type
           << "," << num(in->failure->s_mm) << "," << num(in->failure->mu_deg);
      else
        os << ",,,,,";
      os << "," << csv(in->error) << "\n";
    };
    if (!r.invalid.empty()) row("", nullptr);
    for (size_t i = 0; i < r.inputs.size(); ++i) row(plan.inputs[i], &r.inputs[i]);
  }
}

void WriteDesignText(std::ostream& os, const Plan& plan,
                     const std::vector<VariantResult>& results) {
  const Summary s = Summarise(plan, results);
  std::string axes;
  for (const auto& a : plan.axes)
    axes += (axes.empty() ? "" : " x ") + ShortName(a.field) + " " + format::Sig(a.from, 10) +
            ".." + format::Sig(a.to, 10) + (plan.samples ? "" : " step " + format::Sig(a.step, 10));
  os << "design: " << s.variants << " variants (" << (plan.samples ? "Latin hypercube, " : "grid, ")
     << axes << ") x " << plan.inputs.size() << " input" << (plan.inputs.size() == 1 ? "" : "s")
     << ", robot " << plan.robot_name << "\n";
  os << "feasible: " << s.feasible << " of " << s.variants << " ("
     << format::Fixed(100 * s.fraction, 1) << " %) pass every input at some roll; "
     << (s.variants - s.valid) << " make no robot\n";
  if (s.most_robust) {
    const VariantResult& r = results[*s.most_robust];
    os << "most robust: variant " << r.index << " (";
    for (size_t a = 0; a < plan.axes.size(); ++a)
      os << (a ? ", " : "") << ShortName(plan.axes[a].field) << " " << format::Sig(r.values[a], 10);
    os << "): smallest margin " << format::Fixed(r.Margin(), 3) << " of its scale";
    if (const auto l = r.Limit()) os << " (" << Describe(plan, *l) << ")";
    os << "\n";
  } else {
    os << "most robust: none (no variant passes every input)\n";
  }
  os << "rolls: " << plan.mus.size() << " from " << format::Sig(plan.mus.front(), 6) << " deg; "
     << "stations from " << format::Sig(plan.step_mm, 6) << " mm (events and extremes located)\n\n";
  std::vector<std::string> head = {"variant"};
  for (const auto& a : plan.axes) head.push_back(ShortName(a.field));
  for (const char* h : {"pass", "inputs", "band deg", "margin", "limited by"}) head.push_back(h);
  TextTable t(head);
  for (const auto& r : results) {
    std::vector<std::string> row = {std::to_string(r.index)};
    for (double v : r.values) row.push_back(format::Sig(v, 6));
    row.push_back(r.Pass() ? "pass" : "fail");
    row.push_back(std::to_string(r.Passes()) + "/" + std::to_string(plan.inputs.size()));
    row.push_back(r.invalid.empty() ? format::Fixed(r.BandDeg(), 1) : "-");
    row.push_back(r.Pass() ? format::Fixed(r.Margin(), 3) : "-");
    row.push_back(LimitText(plan, r));
    t.Add(row);
  }
  t.Print(os);
}

}  // namespace pipeclimb::design
