// Small helpers for building networks inside tests.
#pragma once

#include <string>
#include <vector>

#include "network/route.h"
#include "network/spec.h"

namespace pipeclimb::testing {

/// A network document around a route array (JSON text) with the given pipe and start.
inline std::string NetworkJson(
    const std::string& route, const std::string& pipe = R"({"nps": "10", "schedule": "40"})",
    const std::string& start = R"({"point_mm": [0, 0, 0], "direction": [0, 0, 1]})") {
  return R"({"format": "pipeclimb-network/1", "name": "test", "pipe": )" + pipe + R"(, "start": )" +
         start + R"(, "route": )" + route + "}";
}

inline network::Network ParseNetwork(const std::string& text) {
  return network::ReadNetwork(text, "test.json");
}

inline network::Route BuildRoute(const std::string& text) {
  return network::Route(ParseNetwork(text));
}

inline std::string SourcePath(const std::string& rel) {
  return std::string(PIPECLIMB_SOURCE_DIR) + "/" + rel;
}

inline std::vector<std::string> SourcePaths(const std::vector<std::string>& rel) {
  std::vector<std::string> out;
  for (const auto& r : rel) out.push_back(SourcePath(r));
  return out;
}

}  // namespace pipeclimb::testing
