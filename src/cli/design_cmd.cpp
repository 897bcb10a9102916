// `pipeclimb design NET_OR_PCF... [--robot BASE] --vary FIELD=FROM:TO:STEP... [--samples N]
// [--json|--csv] [--out DIR] [--results DIR [--shard K/N]]` and `pipeclimb design --merge DIR`:
// which variants of a robot pass every input, with their margins and what limits them
// (pipeclimb-design/1, docs/formats.md "design"). Exit 0 when a variant passes every input, 1
// when none does.
#include <array>
#include <chrono>
#include <iostream>
#include <sstream>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/options.h"
#include "core/limits.h"
#include "core/text.h"
#include "design/design.h"

namespace pipeclimb::cli {
namespace {

constexpr double kDefaultSweepDeg = 10;

struct DesignOptions {
  std::vector<std::string> files;
  std::string robot;
  std::vector<std::string> vary;
  int samples = 0;
  long long seed = 1;
  SweepOptions sweep;
  std::string out, results, shard, merge;
  WallOptions wall;
};

// Progress on stderr: at most one line every 2 s, and the last.
auto Progress() {
  auto last =
      std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  return [last](std::size_t done, std::size_t total) {
    const auto now = std::chrono::steady_clock::now();
    if (done < total && now - *last < std::chrono::seconds(2)) return;
    *last = now;
    std::cerr << "pipeclimb: design: " << done << "/" << total << " variants\n";
  };
}

int RunDesign(const DesignOptions& opt, const DesignPictures& pictures) {
  const SweepOptions& sw = opt.sweep;
  if (sw.json && sw.csv)
    throw InputError("command line", {}, "--json", "--json and --csv cannot both be given");
  design::Plan plan;
  std::vector<design::VariantResult> results;
  std::vector<std::string> inputs;
  if (!opt.merge.empty()) {
    for (const auto& [given, name] :
         std::vector<std::pair<bool, const char*>>{{!opt.files.empty(), "network files"},
                                                   {!opt.vary.empty(), "--vary"},
                                                   {opt.samples > 0, "--samples"},
                                                   {!opt.shard.empty(), "--shard"},
                                                   {!opt.results.empty(), "--results"},
                                                   {!opt.robot.empty(), "--robot"}})
      if (given)
        throw InputError("command line", {}, "--merge",
                         std::string(name) +
                             " cannot be given with --merge (allowed: --merge DIR with --json, "
                             "--csv, --out; the plan is the one in DIR's results)");
  } else {
    if (opt.files.empty())
      throw InputError("command line", {}, "design",
                       "no network or PCF file given (allowed: design NET... --vary "
                       "FIELD=FROM:TO:STEP, or design --merge DIR)");
    if (opt.vary.empty())
      throw InputError("command line", {}, "--vary",
                       "no field varied (allowed: one or more --vary FIELD=FROM:TO:STEP, e.g. "
                       "--vary geometry.stroke_mm=4:20:2)");
    if (!opt.shard.empty() && opt.results.empty())
      throw InputError("command line", {}, "--shard",
                       "needs --results DIR (the folder of the shards' results files)");
  }
  std::optional<files::OutputDir> out;
  inputs = opt.files;
  if (!opt.robot.empty()) inputs.push_back(opt.robot);
  if (!opt.out.empty()) out.emplace(opt.out, "--out", inputs);
  if (!opt.merge.empty()) {
    results = design::Merge(opt.merge, &plan);
  } else {
    const robot::Robot base = LoadRobotOption(opt.robot);
    std::vector<design::Axis> axes;
    for (const auto& v : opt.vary) axes.push_back(design::ParseVary(v, opt.samples > 0));
    // Default: every 10° (12 rolls; a pass band's edges are located between them).
    const double sweep = sw.sweep_deg > 0 ? sw.sweep_deg : sw.mu.empty() ? kDefaultSweepDeg : 0;
    const std::vector<double> mus = ParseMuOption(sw.mu, sweep);
    plan = design::MakePlan(opt.files, base, axes, opt.samples,
                            static_cast<unsigned long>(opt.seed), mus, sw.step_mm);
    design::Engine engine(plan, opt.wall.ToStudy());
    if (!opt.results.empty()) {
      std::optional<design::Shard> shard;
      if (!opt.shard.empty())
        shard = design::ParseShard(opt.shard);
      else
        shard = design::ShardFromEnvironment();
      const bool sliced = shard.has_value();
      const design::ShardRun run = design::RunShard(
          plan, engine, shard.value_or(design::Shard{1, 1}), opt.results, sw.jobs, Progress());
      std::cerr << "pipeclimb: design: " << run.file << ": " << run.variants
                << " variants of this shard (" << run.computed << " computed, " << run.reused
                << " already there)\n";
      if (sliced) return kOk;  // a slice: `design --merge DIR` gives the answer
      design::Plan merged;
      results = design::Merge(opt.results, &merged);
      plan = merged;
    } else {
      results = design::RunAll(plan, engine, sw.jobs, Progress());
    }
  }
  // Each encoding once: the folder's files are the bytes the command prints.
  auto encode = [&](int which) {
    std::ostringstream os;
    if (which == 0) {
      JsonWriter w(os);
      design::WriteDesignJson(w, plan, results);
      w.Flush();
      os << "\n";
    } else if (which == 1) {
      design::WriteDesignCsv(os, plan, results);
    } else {
      design::WriteDesignText(os, plan, results);
    }
    return os.str();
  };
  PrintRecord(sw, encode, out ? &*out : nullptr, "design",
              [&](const std::string& dir) { pictures(plan, results, dir); });
  return design::Summarise(plan, results).feasible > 0 ? kOk : kCheckFailed;
}

}  // namespace

void SetupDesign(CLI::App& app, Runner* run, DesignPictures pictures) {
  auto opt = std::make_shared<DesignOptions>();
  CLI::App* sub = app.add_subcommand(
      "design",
      "Which variants of a robot pass these lines: a grid (or Latin hypercube) over robot "
      "fields, each variant judged by check on every input; shards for a cluster; exit 0 when "
      "a variant passes every input, 1 when none does");
  sub->add_option("inputs", opt->files, "Network or PCF files");
  sub->add_option("--robot", opt->robot, "The base robot file (default: the built-in MPC-III)");
  sub->add_option("--vary", opt->vary,
                  "FIELD=FROM:TO:STEP (with --samples: FIELD=FROM:TO), FIELD a numeric field as "
                  "`robot show` prints it (geometry.stroke_mm) or its last part (stroke_mm); "
                  "repeatable: the grid is the product");
  sub->add_option("--samples", opt->samples,
                  "A Latin hypercube of N variants over the --vary ranges instead of the grid")
      ->check(Whole(1, static_cast<long long>(limits::kMaxDesignVariants)));
  sub->add_option("--seed", opt->seed, "The hypercube's seed (default 1)")
      ->check(Whole(0, 1000000000000LL));
  AddSweepOptions(sub, &opt->sweep,
                  "Orientations judged: \"all\" (0..119 at 1°) or degrees, comma-separated "
                  "(default: every 10°, --sweep 10)",
                  "JSON (pipeclimb-design/1)", "CSV, one row per variant and input");
  sub->add_option("--out", opt->out,
                  "Also write design.json, design.csv, design.txt, the feasible-region charts "
                  "and a page (index.html) into this folder");
  sub->add_option("--results", opt->results,
                  "Keep each variant's result in DIR/shard-K-of-N.jsonl as it is done; a re-run "
                  "skips the variants already there");
  sub->add_option("--shard", opt->shard,
                  "K/N: only the K-th of N slices of the variants (needs --results; default from "
                  "SLURM_ARRAY_TASK_ID, _MIN and _COUNT when --results is given)");
  sub->add_option("--merge", opt->merge,
                  "Combine the shards' results in DIR into the answer of the whole plan");
  AddWallOptions(sub, &opt->wall);
  sub->callback(
      [opt, run, pictures] { *run = [opt, pictures] { return RunDesign(*opt, pictures); }; });
}

}  // namespace pipeclimb::cli
