// `report --pdf`: every page printed by headless Chromium (the browser the pages are made for),
// after a cover page with the date, the tool's version and the inputs' SHA-256, joined into one
// report.pdf by poppler's pdfunite. Both are programs pipeclimb runs, found on PATH.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <sstream>
#include <thread>

#include "core/errors.h"
#include "core/files.h"
#include "core/text.h"
#include "report/internal.h"

extern char** environ;

namespace pipeclimb::report::detail {
namespace fs = std::filesystem;

namespace {

std::string OnPath(const std::string& name) {
  if (name.find('/') != std::string::npos) return ::access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(ss, dir, ':');) {
    const std::string p = (dir.empty() ? "." : dir) + "/" + name;
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return "";
}

// Runs a program with stdout and stderr to /dev/null (Chromium's log is noise here), killing it
// after `timeout_s`. Returns its exit status (-1: could not start or was killed).
int Run(const std::vector<std::string>& argv, int timeout_s) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // The child must not inherit the blocked SIGINT/SIGTERM of pipeclimb's signal thread.
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &fa, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) return -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(timeout_s);
  int status = 0;
  while (true) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0) return -1;
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

PdfTools FindPdfTools() {
  PdfTools t;
  const char* env = std::getenv("PIPECLIMB_CHROMIUM");
  t.chromium = OnPath(env && *env ? env : "chromium");
  t.pdfunite = OnPath("pdfunite");
  return t;
}

void PrintPdf(const fs::path& dir, const std::vector<std::string>& pages, const PdfCover& cover,
              const PdfTools& tools) {
  const fs::path work = dir / ".print";
  fs::create_directory(work);
  // The cover: when, by what, from which inputs (the template escapes every string).
  {
    std::time_t now = std::time(nullptr);
    char when[32];
    std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    kainjow::mustache::data d;
    d.set("when", std::string(when));
    d.set("version", cover.version);
    d.set("robot", cover.robot);
    d.set("summary", cover.summary);
    kainjow::mustache::list inputs;
    for (const auto& [file, bytes, sha] : cover.inputs) {
      kainjow::mustache::data r;
      r.set("file", text::ValidUtf8(file));
      r.set("bytes", std::to_string(bytes));
      r.set("sha", sha);
      inputs.push_back(r);
    }
    d.set("inputs", inputs);
    files::WriteFileAtomic((work / "cover.html").string(), Render(embedded::cover_mustache(), d));
  }
  std::vector<std::string> all = {".print/cover.html"};
  all.insert(all.end(), pages.begin(), pages.end());
  std::vector<std::string> pdfs;
  const fs::path profile = work / "profile";
  for (size_t i = 0; i < all.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%03zu.pdf", i);
    const std::string pdf = (work / name).string();
    const std::string url = "file://" + fs::absolute(dir / all[i]).string();
    const int rc = Run({tools.chromium, "--headless", "--no-sandbox", "--use-gl=angle",
                        "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-first-run",
                        "--disable-extensions", "--user-data-dir=" + profile.string(),
                        "--no-pdf-header-footer", "--run-all-compositor-stages-before-draw",
                        "--virtual-time-budget=15000", "--print-to-pdf=" + pdf, url},
                       180);
    std::error_code ec;
    if (rc != 0 || fs::file_size(pdf, ec) == 0 || ec)
      throw OutputError("cannot print " + all[i] + " to PDF: " + tools.chromium + " exited " +
                        std::to_string(rc));
    pdfs.push_back(pdf);
  }
  std::vector<std::string> unite = {tools.pdfunite};
  unite.insert(unite.end(), pdfs.begin(), pdfs.end());
  unite.push_back((dir / "report.pdf").string());
  if (Run(unite, 120) != 0) throw OutputError("cannot join the pages into report.pdf (pdfunite)");
  fs::remove_all(work);
}

}  // namespace pipeclimb::report::detail
