// The batch report: the networks' pages in parallel (the OSMesa renderer is used by one at a time),
// then the index, all in a fresh folder swapped in for --out when complete.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "core/files.h"
#include "core/format.h"
#include "core/text.h"
#include "report/internal.h"

namespace pipeclimb::report {

namespace fs = std::filesystem;
using kainjow::mustache::data;
using kainjow::mustache::list;

namespace detail {

std::string F(double v, int d) { return format::FixedOr(v, d, "-"); }

std::string Render(std::string_view tmpl, const data& d) {
  kainjow::mustache::mustache m{std::string(tmpl)};
  PC_DEMAND(m.is_valid(), "template: " + m.error_message());
  return m.render(d);
}

}  // namespace detail

namespace {
std::mutex g_progress_mutex;
}  // namespace

std::string Slug(const std::string& path) {
  std::string stem = fs::path(path).stem().string(), out;
  for (char c : stem) {
    char l = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    out += (std::isalnum(static_cast<unsigned char>(l)) || l == '-' || l == '_') ? l : '_';
  }
  if (out.empty() || out == "." || out == "..") out = "network";
  return out;
}

ReportResult WriteReport(const robot::Robot& robot, const ReportOptions& opt,
                         void (*progress)(const std::string&)) {
  // The output folder's rule is checked before any work (InputError: nothing is touched).
  std::vector<std::string> inputs = opt.networks;
  inputs.push_back(robot.file);
  const files::OutputDir out(opt.out_dir, "--out", inputs);
  // Unique slugs.
  std::vector<std::string> slugs;
  for (const auto& p : opt.networks) {
    std::string s = Slug(p), u = s;
    for (int k = 2; std::find(slugs.begin(), slugs.end(), u) != slugs.end(); ++k)
      u = s + "-" + std::to_string(k);
    slugs.push_back(u);
  }
  ReportResult res;
  out.Build([&](const std::string& tmp_dir) {
    const fs::path tmp(tmp_dir);
    std::vector<detail::Row> rows(opt.networks.size());
    std::atomic<size_t> next{0}, done{0};
    std::mutex failure_mutex;
    std::exception_ptr failure;  // an output that could not be written stops the whole report
    auto worker = [&] {
      for (size_t i; (i = next++) < opt.networks.size();) {
        {
          std::lock_guard<std::mutex> lock(failure_mutex);
          if (failure) return;
        }
        auto say = [&](const std::string& stage) {
          if (!progress) return;
          std::lock_guard<std::mutex> lock(g_progress_mutex);
          progress("[" + std::to_string(done.load()) + "/" + std::to_string(opt.networks.size()) +
                   " done] " + opt.networks[i] + ": " + stage);
        };
        try {
          rows[i] =
              detail::BuildNetwork(opt.networks[i], slugs[i], robot, opt, tmp / slugs[i], say);
        } catch (...) {
          std::lock_guard<std::mutex> lock(failure_mutex);
          if (!failure) failure = std::current_exception();
          return;
        }
        ++done;
        say(rows[i].invalid ? "invalid input" : rows[i].verdict);
      }
    };
    std::vector<std::thread> pool;
    for (int k = 0; k < std::max(1, std::min<int>(opt.jobs, static_cast<int>(opt.networks.size())));
         ++k)
      pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
    res.networks = static_cast<int>(rows.size());
    data index;
    list rl;
    for (const detail::Row& r : rows) {
      res.failed_verdicts += r.failed;
      res.invalid += r.invalid;
      res.internal += r.internal;
      data d;
      d.set("slug", r.slug);
      d.set("name", text::ValidUtf8(r.name));
      d.set("file", text::ValidUtf8(r.file));
      d.set("pipe", r.pipe);
      d.set("fittings", r.fittings);
      d.set("length", r.length);
      d.set("traverse", r.traverse);
      d.set("verdict", r.verdict);
      d.set("verdict_class", r.verdict_class);
      d.set("worst", r.worst);
      d.set("thumb", r.thumb);
      rl.push_back(d);
    }
    index.set("rows", rl);
    index.set("count", std::to_string(rows.size()));
    index.set("robot", robot.name);
    std::string mus;
    for (double m : opt.mus) mus += (mus.empty() ? "" : ", ") + detail::F(m, 0) + "°";
    index.set("mus", mus);
    index.set("version", opt.version);
    const int pass = res.networks - res.failed_verdicts - res.invalid - res.internal;
    index.set("overall_class",
              res.failed_verdicts || res.invalid || res.internal ? "fail" : "pass");
    index.set("overall_text", std::to_string(pass) + " of " + std::to_string(res.networks) +
                                  " networks pass; " + std::to_string(res.failed_verdicts) +
                                  " fail a verdict; " + std::to_string(res.invalid + res.internal) +
                                  " could not be analysed.");
    files::WriteFileAtomic((tmp / "index.html").string(),
                           detail::Render(embedded::index_mustache(), index));
    files::WriteFileAtomic((tmp / "style.css").string(), embedded::style_css());
  });
  return res;
}

}  // namespace pipeclimb::report
