// JSON text out: every document pipeclimb writes goes through DumpJson, so a string that is not
// valid UTF-8 (a file name is bytes) is written with U+FFFD in its place instead of failing.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace pipeclimb {

template <class Json>
std::string DumpJson(const Json& j, int indent = 2) {
  return j.dump(indent, ' ', false, Json::error_handler_t::replace);
}

}  // namespace pipeclimb
