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
#include "core/json_write.h"
#include "core/table.h"
#include "core/text.h"
#include "records/records.h"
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

// index.json: one record per network, its answer in numbers (docs/formats.md, "Report index").
void WriteIndexJson(std::ostream& os, const std::vector<detail::Row>& rows,
                    const robot::Robot& robot, const ReportOptions& opt) {
  {
    JsonWriter w(os);
    w.BeginObject(true);
    w.Field("format", "pipeclimb-report-index/1");
    w.Field("tool_version", opt.version);
    w.Field("robot", robot.name);
    w.Key("networks").BeginArray();
    for (const detail::Row& r : rows) {
      w.BeginObject(true);
      w.Field("slug", r.slug);
      w.Field("file", r.file);
      w.Field("name", r.name);
      w.Field("overall", r.overall);
      w.Field("verdict", r.verdict);
      if (r.invalid || r.internal) {
        w.Field("error", r.worst);
        w.EndObject();
        continue;
      }
      records::WritePassBandJson(w, r.pass_band_deg, r.recommended_mu_deg);
      w.Key("shortest_reach").BeginObject(true);
      w.Field("s_mm", r.reach_mm).Field("mu_deg", r.reach_mu_deg).Field("end_s_mm", r.end_mm);
      w.EndObject();
      w.Key("worst_margin").BeginObject(true);
      if (!r.worst_check.empty()) {
        w.Field("check", r.worst_check).Field("margin", r.worst_margin).Field("unit", r.worst_unit);
        w.Field("normalised", r.worst_normalised).Field("mu_deg", r.worst_mu_deg);
        w.Field("index", r.worst_index).Field("type", r.worst_type).Field("s_mm", r.worst_s_mm);
      }
      w.EndObject();
      w.EndObject();
    }
    w.EndArray();
    w.EndObject();
  }
  os << "\n";
}

// index.csv: the same records, one row per network (empty fields where there is no value).
void WriteIndexCsv(std::ostream& os, const std::vector<detail::Row>& rows) {
  os << "slug,file,name,overall,pass_band_deg,recommended_mu_deg,shortest_reach_s_mm,"
        "shortest_reach_mu_deg,end_s_mm,worst_check,worst_margin,worst_unit,worst_normalised,"
        "worst_mu_deg,worst_index,worst_type,worst_s_mm,error\n";
  auto num = [](double v, int d) { return format::FixedOr(v, d, ""); };
  for (const detail::Row& r : rows) {
    std::string band;
    for (const auto& b : r.pass_band_deg)
      band += (band.empty() ? "" : " ") + format::Fixed(b[0], 1) + ".." + format::Fixed(b[1], 1);
    const bool bad = r.invalid || r.internal;
    os << CsvQuoted(r.slug) << ',' << CsvQuoted(text::ValidUtf8(r.file)) << ','
       << CsvQuoted(text::ValidUtf8(r.name)) << ',' << r.overall << ',' << CsvQuoted(band) << ','
       << (r.recommended_mu_deg ? format::Fixed(*r.recommended_mu_deg, 1) : "") << ','
       << num(r.reach_mm, 2) << ',' << num(r.reach_mu_deg, 1) << ',' << num(r.end_mm, 2) << ','
       << r.worst_check << ',' << num(r.worst_margin, 4) << ',' << r.worst_unit << ','
       << num(r.worst_normalised, 4) << ',' << num(r.worst_mu_deg, 1) << ','
       << (r.worst_index >= 0 ? std::to_string(r.worst_index) : "") << ','
       << CsvQuoted(r.worst_type) << ',' << num(r.worst_s_mm, 2) << ','
       << CsvQuoted(bad ? text::ValidUtf8(r.worst) : "") << "\n";
  }
}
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
  // --pdf needs its programs: checked before any work.
  detail::PdfTools pdf_tools;
  if (opt.pdf) {
    pdf_tools = detail::FindPdfTools();
    if (pdf_tools.chromium.empty() || pdf_tools.pdfunite.empty())
      throw InputError(
          "command line", {}, "--pdf",
          std::string("needs ") +
              (pdf_tools.chromium.empty() ? "chromium ($PIPECLIMB_CHROMIUM or on PATH)" : "") +
              (pdf_tools.chromium.empty() && pdf_tools.pdfunite.empty() ? " and " : "") +
              (pdf_tools.pdfunite.empty() ? "pdfunite (poppler-utils) on PATH" : "") +
              " (allowed: --pdf where both are installed; nothing was written)");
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
    const std::string index_summary =
        std::to_string(pass) + " of " + std::to_string(res.networks) + " networks pass; " +
        std::to_string(res.failed_verdicts) + " fail a verdict; " +
        std::to_string(res.invalid + res.internal) + " could not be analysed.";
    index.set("overall_text", index_summary);
    files::WriteFileAtomic((tmp / "index.html").string(),
                           detail::Render(embedded::index_mustache(), index));
    files::WriteFileAtomic((tmp / "style.css").string(), embedded::style_css());
    files::WriteFileAtomic((tmp / "view3d.js").string(), embedded::view3d_js());
    files::WriteFileAtomic((tmp / "THREE-LICENSE.txt").string(), embedded::three_license_txt());
    {
      files::AtomicFile f((tmp / "index.json").string());
      WriteIndexJson(f.out(), rows, robot, opt);
      f.Commit();
    }
    {
      files::AtomicFile f((tmp / "index.csv").string());
      WriteIndexCsv(f.out(), rows);
      f.Commit();
    }
    if (opt.pdf) {
      detail::PdfCover cover;
      cover.version = opt.version;
      cover.robot = robot.name;
      cover.summary = index_summary;
      std::vector<std::string> inputs = opt.networks;
      if (!robot.file.empty()) inputs.push_back(robot.file);
      for (const auto& in : inputs) {
        std::error_code ec;
        const std::uintmax_t bytes = fs::file_size(in, ec);
        std::string sha;
        try {
          sha = files::Sha256File(in);
        } catch (const InputError&) {
          sha = "(cannot be read)";
        }
        cover.inputs.emplace_back(in, ec ? 0 : bytes, sha);
      }
      std::vector<std::string> pages = {"index.html"};
      for (const auto& r : rows) pages.push_back(r.slug + "/index.html");
      if (progress) progress("printing " + std::to_string(pages.size() + 1) + " pages to PDF");
      detail::PrintPdf(tmp, pages, cover, pdf_tools);
    }
  });
  return res;
}

}  // namespace pipeclimb::report
