#include "core/files.h"

#include <fcntl.h>
#include <openssl/evp.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <ostream>
#include <set>
#include <thread>

#include "core/errors.h"
#include "core/text.h"

namespace pipeclimb::files {
namespace fs = std::filesystem;
namespace {

// ---- The registry of temporaries, emptied by the signal thread ----------------------------------

struct Temp {
  std::string path;
  std::string restore_to;  // non-empty: an old output moved aside, put back if `restore_to` is gone
};

std::mutex& RegistryMutex() {
  static std::mutex m;
  return m;
}
std::vector<Temp>& Registry() {
  static std::vector<Temp> r;
  return r;
}

void Register(const std::string& path, const std::string& restore_to = "") {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  Registry().push_back({path, restore_to});
}
void Unregister(const std::string& path) {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  auto& r = Registry();
  r.erase(std::remove_if(r.begin(), r.end(), [&](const Temp& t) { return t.path == path; }),
          r.end());
}

// Removes a temporary while other threads may still be writing into it (the signal thread does
// not stop the workers): a file created between remove_all's listing and its final rmdir made it
// fail with ENOTEMPTY and left the folder behind. The folder is first renamed, so writers that open
// by its old path fail from then on, and removed again until it is gone (bounded).
void RemoveTempWhileWritten(const std::string& path) {
  std::error_code ec;
  const std::string doomed = path + "-removing";  // still matches RemoveStale's pattern
  fs::rename(path, doomed, ec);
  const std::string& victim = ec ? path : doomed;
  for (int attempt = 0; attempt < 100; ++attempt) {
    ec.clear();
    fs::remove_all(victim, ec);
    std::error_code e2;
    if (!fs::exists(fs::symlink_status(victim, e2))) return;
  }
}

// Removes (or restores) every registered temporary. Called with the registry lock held.
void CleanUpLocked() {
  std::error_code ec;
  for (const Temp& t : Registry()) {
    if (!t.restore_to.empty() && !fs::exists(fs::symlink_status(t.restore_to, ec))) {
      fs::rename(t.path, t.restore_to, ec);
      if (!ec) continue;
    }
    RemoveTempWhileWritten(t.path);
  }
  Registry().clear();
}

off_t g_stdout_start = -1;  // where this run's output to a regular-file stdout begins

std::string Err(int e) { return std::strerror(e); }

std::string Quoted(const std::string& s) { return "\"" + text::Shown(s, 120) + "\""; }

// Names of temporaries: ".<name>.pipeclimb-tmp.<pid>.XXXXXX" and ".<name>.pipeclimb-old.<pid>.X".
std::string TempPrefix(const std::string& name, const char* kind) {
  return "." + name + ".pipeclimb-" + kind + "." + std::to_string(::getpid()) + ".";
}

// Removes the temporaries of dead runs for output `name` in folder `dir`; restores an old output
// that a killed run had moved aside when the output itself is gone.
void RemoveStale(const fs::path& dir, const std::string& name) {
  std::error_code ec;
  const fs::path target = dir / name;
  for (const char* kind : {"old", "tmp"}) {
    const std::string prefix = "." + name + ".pipeclimb-" + kind + ".";
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string entry = it->path().filename().string();
      if (entry.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string rest = entry.substr(prefix.size());
      const size_t dot = rest.find('.');
      if (dot == std::string::npos || dot == 0) continue;
      const auto pid = text::ParseWhole(rest.substr(0, dot));
      if (!pid || *pid <= 0) continue;
      if (::kill(static_cast<pid_t>(*pid), 0) == 0 || errno != ESRCH) continue;  // still running
      std::error_code e2;
      if (std::string(kind) == "old" && !fs::exists(fs::symlink_status(target, e2))) {
        fs::rename(it->path(), target, e2);
        if (!e2) continue;
      }
      fs::remove_all(it->path(), e2);
    }
  }
}

// Lexically normal absolute form of a path that may not exist, resolving what does exist.
fs::path Canonical(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p).lexically_normal() : c;
}

bool IsWithin(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin(), o = outer.begin();
  for (; o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

std::string StripTrailingSlashes(std::string s) {
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

}  // namespace

// ---- Inputs
// --------------------------------------------------------------------------------------

std::string ReadInputFile(const std::string& path, std::string_view what, std::size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO with no writer must not block; the type is checked on the open file.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0)
    throw InputError(path, {}, "", "cannot open the file for reading (" + Err(errno) + ")");
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    throw InputError(path, {}, "", "cannot read the file (" + Err(e) + ")");
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(
        path, {}, "",
        std::string(S_ISDIR(st.st_mode) ? "is a directory"
                                        : "is not a regular file (a FIFO, device or socket)") +
            ", not a " + std::string(what) + " (allowed: a regular file)");
  }
  if (static_cast<std::size_t>(st.st_size) > max_bytes) {
    ::close(fd);
    throw InputError(path, {}, "",
                     "is " + std::to_string(st.st_size) + " bytes, more than the " +
                         std::to_string(max_bytes) + " bytes allowed for a " + std::string(what));
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  std::string data;
  data.resize(static_cast<std::size_t>(st.st_size) + 1);
  std::size_t got = 0;
  while (true) {
    if (got == data.size()) {
      if (data.size() > max_bytes) break;
      data.resize(std::min(max_bytes + 1, 2 * data.size() + 4096));
    }
    const ssize_t n = ::read(fd, data.data() + got, data.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      throw InputError(path, {}, "", "cannot read the file (" + Err(e) + ")");
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  if (got > max_bytes)
    throw InputError(path, {}, "",
                     "is more than the " + std::to_string(max_bytes) + " bytes allowed for a " +
                         std::string(what));
  data.resize(got);
  return data;
}

// ---- Signals
// -------------------------------------------------------------------------------------

void InstallSignalCleanup() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct stat st {};
    if (::fstat(STDOUT_FILENO, &st) == 0 && S_ISREG(st.st_mode))
      g_stdout_start = ::lseek(STDOUT_FILENO, 0, SEEK_CUR);
    ::signal(SIGPIPE, SIG_IGN);
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);  // every thread started later inherits the mask
    std::thread([set] {
      int sig = 0;
      while (sigwait(&set, &sig) != 0) {
      }
      std::lock_guard<std::mutex> lock(RegistryMutex());  // never in the middle of a swap
      CleanUpLocked();
      const char* name = sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP";
      std::fprintf(stderr,
                   "pipeclimb: interrupted by %s; temporary files removed, nothing replaced\n",
                   name);
      std::fflush(stderr);
      ::_exit(128 + sig);
    }).detach();
  });
}

int FinishStdout() {
  errno = 0;
  std::cout.flush();
  int err = std::cout.fail() ? (errno ? errno : EIO) : 0;
  errno = 0;
  if ((std::fflush(stdout) != 0 || std::ferror(stdout)) && !err) err = errno ? errno : EIO;
  const bool ok = err == 0;
  if (!ok && g_stdout_start >= 0) {
    if (::ftruncate(STDOUT_FILENO, g_stdout_start) != 0) {
      // Nothing more can be done: the message says what happened.
    }
  }
  return err;
}

// ---- Single-file outputs
// -------------------------------------------------------------------------

void CheckOutputFiles(const std::vector<std::pair<std::string, std::string>>& outputs,
                      const std::vector<std::string>& inputs) {
  std::vector<std::pair<std::string, fs::path>> seen;
  for (const auto& [option, path] : outputs) {
    if (path.empty()) continue;
    std::error_code ec;
    const fs::path p(path);
    if (fs::is_directory(p, ec))
      throw InputError("command line", {}, option,
                       Quoted(path) + " is a folder (allowed: a file path)");
    if (!p.has_filename() || p.filename() == "." || p.filename() == "..")
      throw InputError("command line", {}, option,
                       Quoted(path) + " names a folder (allowed: a file path)");
    const fs::path c = Canonical(p);
    for (const auto& in : inputs) {
      if (in.empty()) continue;
      const bool same = fs::equivalent(p, in, ec) || Canonical(in) == c;
      if (same)
        throw InputError("command line", {}, option,
                         Quoted(path) + " is the input " + Quoted(in) +
                             " (allowed: a path that is not an input; nothing was written)");
    }
    for (const auto& [other_option, other] : seen)
      if (other == c)
        throw InputError("command line", {}, option,
                         Quoted(path) + " is also the path of " + other_option +
                             " (allowed: a different file for each output)");
    seen.push_back({option, c});
  }
  // Then what can only fail on writing (exit 3), checked now so no work is wasted.
  for (const auto& [option, path] : outputs) {
    if (path.empty()) continue;
    const fs::path dir =
        fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
      throw OutputError("cannot write " + path + " (" + option + "): the folder " + dir.string() +
                        " does not exist");
    if (::access(dir.c_str(), W_OK) != 0)
      throw OutputError("cannot write " + path + " (" + option + "): the folder " + dir.string() +
                        " is not writable (" + Err(errno) + ")");
  }
}

namespace {
// An output buffer on a file descriptor that keeps the first write error (errno), so a full disk
// is reported as "No space left on device", not a bare stream failure.
class FdBuf : public std::streambuf {
 public:
  explicit FdBuf(int fd) : fd_(fd), buf_(1 << 16) { setp(buf_.data(), buf_.data() + buf_.size()); }
  int error() const { return error_; }
  bool Drain() {
    const char* p = pbase();
    size_t left = static_cast<size_t>(pptr() - pbase());
    while (left > 0 && !error_) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        break;
      }
      p += n;
      left -= static_cast<size_t>(n);
    }
    setp(buf_.data(), buf_.data() + buf_.size());
    return !error_;
  }

 protected:
  int_type overflow(int_type c) override {
    if (!Drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return Drain() ? 0 : -1; }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n >= static_cast<std::streamsize>(buf_.size())) {  // large writes go straight through
      if (!Drain()) return 0;
      std::streamsize done = 0;
      while (done < n) {
        const ssize_t k = ::write(fd_, s + done, static_cast<size_t>(n - done));
        if (k < 0) {
          if (errno == EINTR) continue;
          error_ = errno;
          return done;
        }
        done += k;
      }
      return n;
    }
    return std::streambuf::xsputn(s, n);
  }

 private:
  int fd_;
  std::vector<char> buf_;
  int error_ = 0;
};
}  // namespace

struct AtomicFile::Impl {
  std::string path, tmp;
  int fd = -1;
  std::unique_ptr<FdBuf> buf;
  std::unique_ptr<std::ostream> os;
  bool committed = false;
};

AtomicFile::AtomicFile(const std::string& path) : impl_(std::make_unique<Impl>()) {
  const fs::path target(path);
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string name = target.filename().string();
  std::error_code ec;
  if (fs::is_directory(dir, ec)) RemoveStale(dir, name);
  std::string tmpl = (dir / (TempPrefix(name, "tmp") + "XXXXXX")).string();
  // Registered before it exists, so a signal between mkstemp and the registration cannot leave it.
  {
    std::lock_guard<std::mutex> lock(RegistryMutex());
    impl_->fd = ::mkstemp(tmpl.data());
    if (impl_->fd >= 0) Registry().push_back({tmpl, ""});
  }
  if (impl_->fd < 0) {
    const int e = errno;
    if (!fs::is_directory(dir, ec))
      throw OutputError("cannot write " + path + ": the folder " + dir.string() +
                        " does not exist");
    throw OutputError("cannot write " + path + " (" + Err(e) + ")");
  }
  ::fchmod(impl_->fd, 0644);
  impl_->path = path;
  impl_->tmp = tmpl;
  impl_->buf = std::make_unique<FdBuf>(impl_->fd);
  impl_->os = std::make_unique<std::ostream>(impl_->buf.get());
}

AtomicFile::~AtomicFile() {
  if (impl_->committed) return;
  impl_->os.reset();
  impl_->buf.reset();
  ::close(impl_->fd);
  std::error_code ec;
  fs::remove(impl_->tmp, ec);
  Unregister(impl_->tmp);
}

std::ostream& AtomicFile::out() { return *impl_->os; }

void AtomicFile::Commit() {
  impl_->os->flush();
  int err = impl_->buf->error();
  if (!err && impl_->os->fail()) err = EIO;
  impl_->os.reset();
  impl_->buf.reset();
  if (::close(impl_->fd) != 0 && !err) err = errno;  // NFS reports some errors only here
  const bool ok = err == 0;
  std::error_code ec;
  if (!ok) {
    fs::remove(impl_->tmp, ec);
    Unregister(impl_->tmp);
    impl_->committed = true;
    throw OutputError("cannot write " + impl_->path + " (" + Err(err) + ")");
  }
  {
    std::lock_guard<std::mutex> lock(RegistryMutex());
    fs::rename(impl_->tmp, impl_->path, ec);
    std::error_code ignored;
    if (ec) fs::remove(impl_->tmp, ignored);
    auto& r = Registry();
    r.erase(std::remove_if(r.begin(), r.end(), [&](const Temp& t) { return t.path == impl_->tmp; }),
            r.end());
  }
  impl_->committed = true;
  if (ec) throw OutputError("cannot write " + impl_->path + " (" + ec.message() + ")");
}

void WriteFileAtomic(const std::string& path, std::string_view content) {
  AtomicFile f(path);
  f.out().write(content.data(), static_cast<std::streamsize>(content.size()));
  f.Commit();
}

// ---- Output folders
// ------------------------------------------------------------------------------

OutputDir::OutputDir(const std::string& given, const std::string& option,
                     const std::vector<std::string>& inputs) {
  const std::string allowed =
      " (allowed: a missing or empty folder, or one that pipeclimb wrote; nothing was changed)";
  auto fail = [&](const std::string& why) {
    throw InputError("command line", {}, option, Quoted(given) + " " + why + allowed);
  };
  if (given.empty()) fail("is empty");
  path_ = StripTrailingSlashes(given);
  const fs::path p(path_);
  if (path_ == "/") fail("is the root folder");
  const std::string last = p.filename().string();
  if (last == "." || last == "..") fail("is the current folder or one above it");
  name_ = last;
  parent_ = p.parent_path().empty() ? "." : p.parent_path().string();
  const fs::path c = Canonical(p);
  if (c == c.root_path()) fail("is the root folder");
  std::error_code ec;
  if (IsWithin(Canonical(fs::current_path(ec)), c))
    fail("is the current folder or one of its parents");
  for (const auto& in : inputs) {
    if (in.empty()) continue;
    if (IsWithin(Canonical(in), c)) fail("holds the input " + Quoted(in));
  }
  const fs::file_status st = fs::symlink_status(p, ec);
  const fs::file_status parent_st = fs::status(parent_, ec);
  if (fs::exists(parent_st) && !fs::is_directory(parent_st))
    fail("lies in " + Quoted(parent_) + ", which is a file");
  if (fs::exists(st)) {
    if (fs::is_symlink(st)) fail("is a symbolic link");
    if (!fs::is_directory(st)) fail("is a file, not a folder");
    // Only an empty folder, or one whose marker lists every entry in it.
    std::set<std::string> listed;
    const fs::path marker = p / kMarkerName;
    bool marked = false;
    if (fs::is_regular_file(fs::symlink_status(marker, ec))) {
      std::string m;
      try {
        m = ReadInputFile(marker.string(), "marker file", 16u << 20);
      } catch (const InputError&) {
      }
      size_t pos = 0;
      while (pos < m.size()) {
        size_t nl = m.find('\n', pos);
        if (nl == std::string::npos) nl = m.size();
        std::string line = m.substr(pos, nl - pos);
        if (pos == 0)
          marked = line.rfind("pipeclimb output folder", 0) == 0;
        else if (!line.empty() && line[0] != '#')
          listed.insert(line);
        pos = nl + 1;
      }
    }
    for (fs::recursive_directory_iterator it(p, ec), end; !ec && it != end; it.increment(ec)) {
      std::string rel = it->path().lexically_relative(p).generic_string();
      if (it->is_directory(ec) && !it->is_symlink(ec)) rel += "/";
      if (rel == kMarkerName && marked) continue;
      if (!marked || !listed.count(rel))
        fail("holds " + Quoted((p / rel).generic_string()) + ", which pipeclimb did not write");
    }
    if (ec) fail("cannot be read (" + ec.message() + ")");
  }
  if (fs::is_directory(parent_st)) RemoveStale(parent_, name_);
}

void OutputDir::Build(const std::function<void(const std::string& tmp)>& fill) const {
  std::error_code ec;
  fs::create_directories(parent_, ec);
  if (!fs::is_directory(parent_, ec))
    throw OutputError("cannot create the folder " + parent_ + " for " + path_);
  std::string tmpl = (fs::path(parent_) / (TempPrefix(name_, "tmp") + "XXXXXX")).string();
  {
    std::lock_guard<std::mutex> lock(RegistryMutex());
    if (!::mkdtemp(tmpl.data()))
      throw OutputError("cannot create a folder beside " + path_ + " (" + Err(errno) + ")");
    Registry().push_back({tmpl, ""});
  }
  ::chmod(tmpl.c_str(), 0755);
  auto discard = [&] {
    std::lock_guard<std::mutex> lock(RegistryMutex());
    std::error_code e;
    fs::remove_all(tmpl, e);
    auto& r = Registry();
    r.erase(std::remove_if(r.begin(), r.end(), [&](const Temp& t) { return t.path == tmpl; }),
            r.end());
  };
  try {
    fill(tmpl);
    // The marker lists every entry, so a later run replaces only what pipeclimb wrote.
    std::string manifest =
        "pipeclimb output folder: a later run may replace it whole; any file not listed below "
        "stops that\n";
    std::vector<std::string> entries;
    for (fs::recursive_directory_iterator it(tmpl), end; it != end; ++it) {
      std::string rel = it->path().lexically_relative(tmpl).generic_string();
      if (it->is_directory() && !it->is_symlink()) rel += "/";
      entries.push_back(rel);
    }
    std::sort(entries.begin(), entries.end());
    for (const auto& e : entries) manifest += e + "\n";
    WriteFileAtomic((fs::path(tmpl) / kMarkerName).string(), manifest);
  } catch (const fs::filesystem_error& e) {
    discard();
    throw OutputError("cannot write " + path_ + " (" + e.code().message() + ")");
  } catch (...) {
    discard();
    throw;
  }
  // The swap, with the registry locked so a signal never sees it half done.
  std::lock_guard<std::mutex> lock(RegistryMutex());
  auto& reg = Registry();
  reg.erase(std::remove_if(reg.begin(), reg.end(), [&](const Temp& t) { return t.path == tmpl; }),
            reg.end());
  const fs::path target(path_);
  const std::string old =
      (fs::path(parent_) / (TempPrefix(name_, "old") + tmpl.substr(tmpl.size() - 6))).string();
  const bool had = fs::exists(fs::symlink_status(target, ec));
  if (had) {
    fs::rename(target, old, ec);
    if (ec) {
      fs::remove_all(tmpl, ec);
      throw OutputError("cannot replace " + path_ + " (" + ec.message() + ")");
    }
  }
  fs::rename(tmpl, target, ec);
  if (ec) {
    const std::string why = ec.message();
    if (had) fs::rename(old, target, ec);
    fs::remove_all(tmpl, ec);
    throw OutputError("cannot replace " + path_ + " (" + why + ")");
  }
  if (had) fs::remove_all(old, ec);
}

std::string Sha256File(const std::string& path) {
  const std::string data = ReadInputFile(path, "file", std::size_t(1) << 31);
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  PC_DEMAND(EVP_Digest(data.data(), data.size(), md, &n, EVP_sha256(), nullptr) == 1,
            "OpenSSL computes a SHA-256");
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned i = 0; i < n; ++i) {
    out += hex[md[i] >> 4];
    out += hex[md[i] & 15];
  }
  return out;
}

}  // namespace pipeclimb::files
