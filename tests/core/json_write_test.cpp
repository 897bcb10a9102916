// The streamed JSON writer against nlohmann::json's dump(2), which it must match byte for byte:
// random documents (nested objects and arrays, empty ones, integers, doubles from subnormal to
// huge, non-finite numbers, strings with UTF-8, control characters and invalid bytes).
#include "core/json_write.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>

#include "core/errors.h"

using namespace pipeclimb;
using nlohmann::json;

namespace {

std::string RandomString(std::mt19937_64& rng) {
  static const std::vector<std::string> pieces = {"a",
                                                  "Z",
                                                  "0",
                                                  " ",
                                                  "route[3]",
                                                  "\"",
                                                  "\\",
                                                  "\n",
                                                  "\t",
                                                  "\x01",
                                                  "\x1f",
                                                  "°",
                                                  "μ",
                                                  "é",
                                                  "日本",
                                                  "😀",
                                                  "\xe9",
                                                  "\xff",
                                                  "\xc3",
                                                  "\xed\xa0\x80",
                                                  "\xf4\x90\x80\x80"};
  std::string s;
  const int n = std::uniform_int_distribution<int>(0, 6)(rng);
  for (int i = 0; i < n; ++i) s += pieces[rng() % pieces.size()];
  return s;
}

double RandomDouble(std::mt19937_64& rng) {
  switch (rng() % 6) {
    case 0:
      return std::uniform_real_distribution<double>(-1000, 1000)(rng);
    case 1:
      return std::ldexp(std::uniform_real_distribution<double>(0.5, 1)(rng),
                        std::uniform_int_distribution<int>(-1074, 1023)(rng));
    case 2:
      return std::round(std::uniform_real_distribution<double>(-1e6, 1e6)(rng) * 1e4) / 1e4;
    case 3:
      return static_cast<double>(std::uniform_int_distribution<int>(-100, 100)(rng));
    case 4:
      return rng() % 2 ? 0.0 : -0.0;
    default:
      return std::numeric_limits<double>::denorm_min() * static_cast<double>(rng() % 1000);
  }
}

// Builds the same random document twice: as a nlohmann tree and through the writer.
json Build(std::mt19937_64& rng, JsonWriter& w, int depth) {
  const int kind = depth > 4 ? static_cast<int>(rng() % 5) : static_cast<int>(rng() % 7);
  switch (kind) {
    case 0: {
      const double v = RandomDouble(rng);
      w.Value(v);
      return v;
    }
    case 1: {
      const long long v = std::uniform_int_distribution<long long>(-1e15, 1e15)(rng);
      w.Value(v);
      return v;
    }
    case 2: {
      const std::string s = RandomString(rng);
      w.Value(s);
      return s;
    }
    case 3: {
      const bool b = rng() % 2;
      w.Value(b);
      return b;
    }
    case 4:
      w.Null();
      return nullptr;
    case 5: {
      w.BeginArray();
      json a = json::array();
      const int n = static_cast<int>(rng() % 4);
      for (int i = 0; i < n; ++i) a.push_back(Build(rng, w, depth + 1));
      w.EndArray();
      return a;
    }
    default: {
      // Keys in ascending order, as the writer requires of a sorted object.
      std::set<std::string> keys;
      const int n = static_cast<int>(rng() % 4);
      for (int i = 0; i < n; ++i)
        keys.insert("k" + std::to_string(rng() % 50) + RandomString(rng).substr(0, 2));
      w.BeginObject();
      json o = json::object();
      for (const auto& k : keys) {
        w.Key(k);
        o[k] = Build(rng, w, depth + 1);
      }
      w.EndObject();
      return o;
    }
  }
}

}  // namespace

TEST_CASE("The JSON writer writes what nlohmann::json's dump(2) writes", "[core][json]") {
  std::mt19937_64 rng(13);
  for (int doc = 0; doc < 3000; ++doc) {
    std::ostringstream os;
    json expected;
    {
      JsonWriter w(os);
      expected = Build(rng, w, 0);
    }
    const std::string want = expected.dump(2, ' ', false, json::error_handler_t::replace);
    INFO("document " << doc);
    REQUIRE(os.str() == want);
  }
  // Non-finite numbers are null, as nlohmann writes them.
  std::ostringstream os;
  {
    JsonWriter w(os);
    w.BeginArray().Value(std::nan("")).Value(std::numeric_limits<double>::infinity()).EndArray();
  }
  CHECK(os.str() == "[\n  null,\n  null\n]");
}

TEST_CASE("The JSON writer refuses keys out of order in a sorted object", "[core][json]") {
  std::ostringstream os;
  JsonWriter w(os);
  w.BeginObject().Field("b", 1);
  CHECK_THROWS_AS(w.Key("a"), InternalError);
}
