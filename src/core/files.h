// Reading inputs and writing outputs safely (README, "Input limits" and "Output folders").
//
// Inputs: only regular files, with a size limit, never blocking on a FIFO or reading a device.
// Outputs: every file goes through a fresh temporary beside it and a rename, so a reader sees the
// old file or the whole new one; an output folder is built in a fresh temporary folder and swapped
// in whole, and pipeclimb only ever replaces a folder it made itself (it marks it) or an empty or
// missing one. Temporaries are removed on every exit path: errors, SIGINT/SIGTERM/SIGHUP (a signal
// thread), and, for a killed run, by the next run into the same place.
#pragma once

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace pipeclimb::files {

/// Reads a whole input file. Throws InputError naming the file when it is missing, not a regular
/// file (a folder, a FIFO, a device), larger than `max_bytes`, or unreadable. `what` names the
/// kind of file in messages ("network file").
std::string ReadInputFile(const std::string& path, std::string_view what, std::size_t max_bytes);
/// The SHA-256 of a file's bytes (OpenSSL), in lower-case hex; throws InputError like
/// ReadInputFile (at most 2 GiB).
std::string Sha256File(const std::string& path);

/// Call once from main, before any other thread starts: SIGINT, SIGTERM and SIGHUP are then taken
/// by a thread of their own, which removes every temporary output registered below and ends the
/// process with 128 + the signal number. SIGPIPE is ignored (a write to a closed pipe is an error).
void InstallSignalCleanup();

/// Checks the single-file outputs of a command before any work: each is not a folder, not the
/// same file as an input or as another output (InputError naming the option); then that its
/// folder exists and is writable (OutputError: exit 3). `outputs` holds (option, path) pairs;
/// empty paths are skipped.
void CheckOutputFiles(const std::vector<std::pair<std::string, std::string>>& outputs,
                      const std::vector<std::string>& inputs);

/// A file written through a fresh temporary (mkstemp, beside it) and renamed into place by
/// Commit(). The temporary is removed if Commit() is never reached, and on a signal.
class AtomicFile {
 public:
  /// Throws OutputError when the temporary cannot be created (a missing or read-only folder).
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  std::ostream& out();
  /// Flushes, checks every write, and renames into place. Throws OutputError with the path.
  void Commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// WriteFileAtomic(path, content): an AtomicFile with `content`, committed.
void WriteFileAtomic(const std::string& path, std::string_view content);

/// An output folder (`--out`) under pipeclimb's rule: it may be missing, empty, or a folder that
/// pipeclimb wrote (its marker file lists every entry, and nothing else may be in it); it may not
/// be a file, a symbolic link, the root, the current folder or one of its ancestors, or a folder
/// that holds an input. Trailing slashes are fine.
class OutputDir {
 public:
  /// Validates before any work (InputError naming `option` and what is allowed; nothing is
  /// touched) and removes temporaries left by killed runs into the same place.
  OutputDir(const std::string& path, const std::string& option,
            const std::vector<std::string>& inputs);
  /// Builds the new folder with `fill(tmp)` in a fresh temporary folder beside it, writes the
  /// marker, and swaps it in for the old one. On any failure the temporary is removed and the old
  /// folder is left as it was; the exception is passed on. `fill` must create sub-folders with
  /// create_directory (never create_directories), so nothing reappears after a signal's cleanup.
  void Build(const std::function<void(const std::string& tmp)>& fill) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;    // as given, trailing slashes removed
  std::string parent_;  // its folder
  std::string name_;    // its last component
};

/// The marker file in every folder pipeclimb writes.
inline constexpr const char* kMarkerName = ".pipeclimb-output";

/// Flushes standard output and checks it: 0, or the error number when a write to it failed (a
/// full disk, a closed pipe). When standard output is a regular file, what this run wrote to it is
/// then cut off again, so nothing half-written remains. Call once, at exit.
int FinishStdout();

}  // namespace pipeclimb::files
