#include "cli/common.h"

#include "kinematics/paths.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>

namespace pipeclimb::cli {

int Guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << "pipeclimb: error: " << e.what() << "\n";
    return kInvalidInput;
  } catch (const OutputError& e) {
    std::cerr << "pipeclimb: error: " << e.what() << "\n";
    return kInternal;
  } catch (const std::exception& e) {
    std::cerr << "pipeclimb: internal error: " << e.what() << "\n";
    return kInternal;
  }
}

network::Route LoadRoute(const std::string& path) {
  return network::Route(network::LoadNetwork(path));
}

robot::Robot LoadRobotOption(const std::string& path) {
  return path.empty() ? robot::DefaultRobot() : robot::LoadRobot(path);
}

void CheckRouteFitsRobot(const network::Route& route, const robot::Robot& robot) {
  try {
    kinematics::MakeTimeline(route, robot);
  } catch (const std::invalid_argument& e) {
    throw InputError(route.network().file, {}, "route", e.what());
  }
}

std::vector<double> ParseMuOption(const std::string& mu, double sweep_deg) {
  if (sweep_deg > 0) {
    if (!mu.empty()) throw InputError("command line", {}, "--sweep", "give --mu or --sweep, not both");
    if (!(sweep_deg <= 120)) throw InputError("command line", {}, "--sweep", Fixed(sweep_deg, 3) + " is outside (0, 120] degrees");
    return kinematics::SweepAngles(sweep_deg);
  }
  if (mu.empty()) return {0, 30, 60};
  if (mu == "all") return kinematics::SweepAngles(1.0);
  std::vector<double> out;
  size_t start = 0;
  while (start <= mu.size()) {
    size_t comma = mu.find(',', start);
    std::string tok = mu.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    double v = std::strtod(tok.c_str(), &end);
    if (tok.empty() || end != tok.c_str() + tok.size() || !std::isfinite(v) || std::abs(v) > 360)
      throw InputError("command line", {}, "--mu", "\"" + tok + "\" is not an angle (allowed: \"all\" or degrees in [-360, 360], comma-separated, e.g. 0,30,60)");
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

void CheckWritable(const std::string& path, const std::string& option) {
  namespace fs = std::filesystem;
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw OutputError("cannot write " + path + " (" + option + "): the folder " + dir.string() + " does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw OutputError("cannot write " + path + " (" + option + "): the folder " + dir.string() +
                      " is not writable (" + std::strerror(errno) + ")");
  if (fs::is_directory(path, ec))
    throw OutputError("cannot write " + path + " (" + option + "): it is a directory");
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  fs::path target(path);
  fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  // mkstemp: a fresh name opened O_EXCL, so a planted file or symlink is never written through;
  // the rename then replaces `path` itself (a symlink there is replaced, not followed).
  std::string tmpl = (dir / ("." + target.filename().string() + ".XXXXXX")).string();
  int fd = ::mkstemp(tmpl.data());
  if (fd < 0) throw OutputError("cannot write " + path + " (" + std::strerror(errno) + ")");
  ::fchmod(fd, 0644);
  const char* p = content.data();
  size_t left = content.size();
  bool ok = true;
  while (left > 0) {
    ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      ok = false;
      break;
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  const int err = errno;
  if (::close(fd) != 0) ok = false;
  std::error_code ec;
  if (!ok) {
    fs::remove(tmpl, ec);
    throw OutputError("cannot write " + path + " (" + std::strerror(err) + ")");
  }
  fs::rename(tmpl, target, ec);
  if (ec) {
    fs::remove(tmpl, ec);
    throw OutputError("cannot write " + path + " (" + ec.message() + ")");
  }
}

void ReplaceDirAtomic(const std::string& path, const std::function<void(const std::string&)>& fill) {
  namespace fs = std::filesystem;
  fs::path target(path);
  while (!target.empty() && target.filename().empty()) target = target.parent_path();  // "out/"
  fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  std::string tmpl = (parent / ("." + target.filename().string() + ".XXXXXX")).string();
  if (!::mkdtemp(tmpl.data()))
    throw OutputError("cannot create a folder beside " + path + " (" + std::strerror(errno) + ")");
  ::chmod(tmpl.c_str(), 0755);
  try {
    fill(tmpl);
  } catch (...) {
    fs::remove_all(tmpl, ec);
    throw;
  }
  // Swap: the old folder (or a symlink at `path`, which is replaced, not followed) goes last.
  const fs::path old = tmpl + ".old";  // unique: the random part of the fresh folder
  const bool had = fs::exists(fs::symlink_status(target));
  if (had) fs::rename(target, old, ec);
  if (ec) {
    fs::remove_all(tmpl, ec);
    throw OutputError("cannot replace " + path + " (" + ec.message() + ")");
  }
  fs::rename(tmpl, target, ec);
  if (ec) {
    if (had) fs::rename(old, target);
    fs::remove_all(tmpl);
    throw OutputError("cannot replace " + path + " (" + ec.message() + ")");
  }
  if (had) fs::remove_all(old, ec);
}

namespace {
const char kSpaces[] = "                                                                                                                                ";
}  // namespace

void Table::Print(std::ostream& os) const {
  std::vector<size_t> width(header_.size(), 0);
  auto measure = [&](const std::vector<std::string>& row) {
    for (size_t i = 0; i < row.size() && i < width.size(); ++i) {
      // Count UTF-8 code points, not bytes, so that "°" takes one column.
      size_t n = 0;
      for (unsigned char c : row[i]) n += (c & 0xC0) != 0x80;
      width[i] = std::max(width[i], n);
    }
  };
  measure(header_);
  for (const auto& r : rows_) measure(r);
  auto print = [&](const std::vector<std::string>& row) {
    for (size_t i = 0; i < row.size(); ++i) {
      size_t n = 0;
      for (unsigned char c : row[i]) n += (c & 0xC0) != 0x80;
      os << row[i];
      if (i + 1 < row.size())
        for (size_t pad = width[i] - n + 2; pad > 0;) {
          const size_t k = std::min(pad, sizeof kSpaces - 1);
          os.write(kSpaces, static_cast<std::streamsize>(k));
          pad -= k;
        }
    }
    os << "\n";
  };
  print(header_);
  size_t total = 0;
  for (size_t w : width) total += w + 2;
  os << std::string(total > 2 ? total - 2 : 0, '-') << "\n";
  for (const auto& r : rows_) print(r);
}

std::string Fixed(double v, int decimals) {
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0;  // no "-0.00"
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  // std::to_chars: the same digits as the iostream fixed format, without a stream per number.
  char buf[352];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  return std::string(buf, r.ptr);
}

std::string VecStr(const network::Vec3& v, int decimals) {
  return "(" + Fixed(v.x(), decimals) + ", " + Fixed(v.y(), decimals) + ", " +
         Fixed(v.z(), decimals) + ")";
}

double Round(double v, int decimals) {
  double f = std::pow(10.0, decimals);
  double r = std::round(v * f) / f;
  return r == 0 ? 0.0 : r;
}

nlohmann::json VecJson(const network::Vec3& v, int decimals) {
  return nlohmann::json::array({Round(v.x(), decimals), Round(v.y(), decimals), Round(v.z(), decimals)});
}

}  // namespace pipeclimb::cli
