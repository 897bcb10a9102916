// Design sweeps (docs/model.md §11, docs/formats.md "design"): which robots pass these lines.
// A plan varies numeric fields of a base robot over a grid (or a Latin hypercube); each variant is
// judged on every input by the verdict work of `check` (verdicts::Check on the input's route and
// wall model, built once per input and shared by every variant); the results say per variant
// whether it passes every input, its pass band, its smallest normalised margin and what limits it.
// The variants can be split into shards (one results file each, resumable), merged afterwards into
// exactly the output of the run in one piece.
#pragma once

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/json_write.h"
#include "robot/robot.h"
#include "study/study.h"

namespace pipeclimb::design {

/// One varied field: a numeric robot field (its key as `robot show` prints it), the range and,
/// for a grid, the step.
struct Axis {
  std::string field;  ///< "geometry.stroke_mm"
  double from = 0, to = 0, step = 0;
  std::vector<double> values;  ///< a grid's values (from, from + step, ... <= to)
};

/// "FIELD=FROM:TO:STEP" (or "FIELD=FROM:TO" with `samples`); FIELD a key of
/// robot::NumericFields() or its last part when that is unique ("stroke_mm"). Throws InputError
/// (command line, --vary, the text, what is allowed).
Axis ParseVary(const std::string& text, bool sampled);

struct Plan {
  std::vector<std::string> inputs;  ///< network or PCF files, as given
  std::vector<std::string> sha256;  ///< of each input's bytes (a merge checks them)
  std::string robot_json;           ///< the base robot as `robot show` prints it
  std::string robot_name;
  std::vector<Axis> axes;
  int samples = 0;          ///< > 0: a Latin hypercube of this many variants, else the grid
  unsigned long seed = 1;   ///< of the hypercube
  std::vector<double> mus;  ///< the orientations judged, degrees
  double step_mm = 5;
  std::vector<std::vector<double>> variants;  ///< each variant's values, in the axes' order
};

/// The plan: the grid (the product of the axes, the first axis slowest) or the hypercube (each
/// axis cut into `samples` equal strata, one sample in each, the strata paired by seeded
/// permutations). Throws InputError when the plan has more than limits::kMaxDesignVariants
/// variants or an input cannot be read.
Plan MakePlan(const std::vector<std::string>& inputs, const robot::Robot& base,
              std::vector<Axis> axes, int samples, unsigned long seed, std::vector<double> mus,
              double step_mm);

/// The robot of variant v: the base with the axes' values set, read back through the robot
/// file's reader and its checks (robot::ReadRobot). Varying `geometry.module_length_mm` scales
/// the rollers' and linkages' offsets with it (the module's layout kept). Throws InputError with
/// the reader's message when the values make no robot (a stroke beyond the free radius, ...).
robot::Robot VariantRobot(const Plan& plan, std::size_t v);

/// A place along an input's route where a check limits the variant.
struct Place {
  std::string check;
  int input = -1;  ///< index in Plan::inputs
  int index = -1;  ///< route index
  std::string type;
  double s_mm = 0, mu_deg = 0;
};

struct InputResult {
  std::string overall;  ///< check's pass / partial / fail, or "error" (see `error`)
  std::string error;    ///< why it was not judged (the route is shorter than the robot, ...)
  bool pass = false;    ///< some roll asked passes (check's pass band is not empty)
  double band_deg = 0;  ///< the pass band's width over one period (0 for single rolls apart)
  std::optional<double> recommended_mu_deg;
  /// The smallest normalised margin (each check's margin over its scale) at the best roll that
  /// passes (the largest such margin: check's recommended roll); NaN when none passes.
  double margin = 0;
  Place margin_at;
  double reach_mm = 0, end_mm = 0;  ///< the farthest reach over the rolls, and the route's end
  std::optional<Place> failure;     ///< when none passes: the first failure of the farthest roll
  bool passes() const { return pass; }
};

struct VariantResult {
  std::size_t index = 0;
  std::vector<double> values;
  std::string invalid;  ///< why the values make no robot (then `inputs` is empty)
  std::vector<InputResult> inputs;
  int Passes() const;
  bool Pass() const;       ///< valid, and a roll passes every input
  double BandDeg() const;  ///< the narrowest pass band over the inputs
  double Margin() const;   ///< the smallest margin over the inputs (NaN unless Pass())
  /// What limits the variant: the first failure of the first input it does not pass, else the
  /// place of its smallest margin.
  std::optional<Place> Limit() const;
};

/// The inputs' routes and wall models, built once; Evaluate may run on several threads.
class Engine {
 public:
  Engine(const Plan& plan, const study::Options& options);
  ~Engine();
  VariantResult Evaluate(std::size_t v) const;
  /// The threads to use for `requested` (0: every core): one when an input's wall model queries
  /// the bore mesh (--wall mesh), whose trees stay on one thread (as in verdicts::Check).
  int Threads(int requested) const;

 private:
  const Plan& plan_;
  std::vector<std::unique_ptr<study::Study>> inputs_;
};

/// A slice of the variants: shard k of n (1-based) takes the variants v with v % n == k - 1.
struct Shard {
  int k = 1, n = 1;
};
/// "K/N" (1 <= K <= N <= 100000); throws InputError (--shard).
Shard ParseShard(const std::string& text);
/// From SLURM_ARRAY_TASK_ID (less SLURM_ARRAY_TASK_MIN, plus 1) and SLURM_ARRAY_TASK_COUNT
/// when both are set; throws InputError when they are set but make no shard.
std::optional<Shard> ShardFromEnvironment();

/// The results file of a shard in `dir`: shard-K-of-N.jsonl.
std::string ShardFile(const std::string& dir, const Shard& s);

struct ShardRun {
  std::size_t variants = 0, computed = 0, reused = 0;
  std::string file;
};
/// Runs the shard's variants that its results file in `dir` does not hold yet, on `threads`
/// threads, appending each result as one line as soon as it is done (flushed and synced), so a
/// killed run loses only the variants in progress. The file starts with the plan; a file of
/// another plan is refused (InputError), never overwritten. A last line cut short by a kill is
/// dropped. `progress(done, total)` after each variant.
ShardRun RunShard(const Plan& plan, const Engine& engine, const Shard& shard,
                  const std::string& dir, int threads,
                  const std::function<void(std::size_t, std::size_t)>& progress);

/// Every variant, computed in memory (no results file).
std::vector<VariantResult> RunAll(const Plan& plan, const Engine& engine, int threads,
                                  const std::function<void(std::size_t, std::size_t)>& progress);

/// Reads the results files in `dir` (shard-*.jsonl): one plan, every variant exactly once (the
/// same variant in two files must agree). Throws InputError naming the file and line of what is
/// wrong, or the variants that are missing.
std::vector<VariantResult> Merge(const std::string& dir, Plan* plan);

struct Summary {
  std::size_t variants = 0, valid = 0, feasible = 0;
  double fraction = 0;  ///< feasible / variants
  /// The feasible variant with the largest margin (a tie within 1e-9: the one nearest the base
  /// robot, each axis measured in its range; then the lower index).
  std::optional<std::size_t> most_robust;
};
Summary Summarise(const Plan& plan, const std::vector<VariantResult>& results);
/// The base robot's values of the plan's axes.
std::vector<double> BaseValues(const Plan& plan);

/// pipeclimb-design/1 (docs/formats.md): the plan, the summary and every variant.
void WriteDesignJson(JsonWriter& w, const Plan& plan, const std::vector<VariantResult>& results);
/// One row per variant and input (docs/formats.md).
void WriteDesignCsv(std::ostream& os, const Plan& plan, const std::vector<VariantResult>& results);
/// The summary and a table of the variants, for people.
void WriteDesignText(std::ostream& os, const Plan& plan, const std::vector<VariantResult>& results);

/// "stroke, mpc3-paper route[3] elbow" for a limit (the input by its file's stem).
std::string Describe(const Plan& plan, const Place& p);
/// Why a variant is limited, for people: "no robot: ..." for values that make no robot, else
/// Describe() of its limit, else an input's error ("" when nothing limits it).
std::string LimitText(const Plan& plan, const VariantResult& r);
/// The axis field's short name: "stroke_mm" for "geometry.stroke_mm".
std::string ShortName(const std::string& field);

}  // namespace pipeclimb::design
