#include "cli/common.h"

#include "core/json_dump.h"
#include "core/limits.h"
#include "core/text.h"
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
  int rc = kInternal;
  try {
    rc = body();
  } catch (const InputError& e) {
    std::cerr << "pipeclimb: error: " << e.what() << "\n";
    rc = kInvalidInput;
  } catch (const OutputError& e) {
    std::cerr << "pipeclimb: error: " << e.what() << "\n";
    rc = kInternal;
  } catch (const std::bad_alloc&) {
    std::cerr << "pipeclimb: internal error: out of memory\n";
    rc = kInternal;
  } catch (const std::exception& e) {
    std::cerr << "pipeclimb: internal error: " << e.what() << "\n";
    rc = kInternal;
  }
  if (const int err = files::FinishStdout(); err && rc != kInternal) {
    std::cerr << "pipeclimb: error: cannot write to standard output (" << std::strerror(err)
              << "); when it is a file, what this run wrote to it was removed\n";
    return kInternal;
  } else if (err) {
    return kInternal;
  }
  return rc;
}

network::Route LoadRoute(const std::string& path) {
  return network::Route(network::LoadNetwork(path));
}

robot::Robot LoadRobotOption(const std::string& path) {
  return path.empty() ? robot::DefaultRobot() : robot::LoadRobot(path);
}

void CheckRouteFitsRobot(const network::Route& route, const robot::Robot& robot) {
  kinematics::MakeTimeline(route, robot);  // throws InputError naming the network file
}

void CheckLimit(double count, double limit, const std::string& option, const std::string& what,
                const std::string& fix) {
  if (count <= limit) return;
  throw InputError("command line", {}, option,
                   what + ": " + text::ShownNumber(std::ceil(count)) + " (allowed: at most " +
                       text::ShownNumber(limit) + "; " + fix + ")");
}

void CheckStdout() {
  if (std::cout) return;
  const int err = errno ? errno : EIO;
  throw OutputError(std::string("cannot write to standard output (") + std::strerror(err) + ")");
}

void PrintJson(const nlohmann::json& j) { std::cout << DumpJson(j, 2) << "\n"; }

std::vector<double> ParseMuOption(const std::string& mu, double sweep_deg) {
  if (sweep_deg > 0) {
    if (!mu.empty()) throw InputError("command line", {}, "--sweep", "give --mu or --sweep, not both");
    return kinematics::SweepAngles(sweep_deg);
  }
  if (mu.empty()) return {0, 30, 60};
  if (mu == "all") return kinematics::SweepAngles(1.0);
  std::vector<double> out;
  size_t start = 0;
  while (start <= mu.size()) {
    size_t comma = mu.find(',', start);
    std::string tok = mu.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto v = text::ParseDecimal(tok);
    if (!v || std::abs(*v) > 360)
      throw InputError("command line", {}, "--mu",
                       "\"" + text::Shown(tok) + "\" is not an angle (allowed: \"all\" or decimal degrees in [-360, 360], comma-separated, e.g. 0,30,60)");
    out.push_back(*v);
    if (out.size() > static_cast<size_t>(limits::kMaxOrientations))
      throw InputError("command line", {}, "--mu", "more than " + std::to_string(limits::kMaxOrientations) + " orientations (allowed: at most " + std::to_string(limits::kMaxOrientations) + ")");
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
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
