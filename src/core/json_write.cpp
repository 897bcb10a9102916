#include "core/json_write.h"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <ostream>

#include "core/errors.h"

namespace pipeclimb {
namespace {

constexpr size_t kFlushAt = 1 << 20;

// Valid UTF-8 with nothing to escape (no control character, quote or backslash): written as is,
// as nlohmann writes it (the common case, and the fast one).
bool Plain(std::string_view s) {
  const size_t n = s.size();
  for (size_t i = 0; i < n;) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if (c < 0x20 || c == '"' || c == '\\') return false;
      ++i;
      continue;
    }
    // A multi-byte sequence: the lead byte's length, continuation bytes, no overlong form,
    // surrogate or code point beyond U+10FFFF.
    const size_t len = c >= 0xC2 && c <= 0xDF   ? 2
                       : c >= 0xE0 && c <= 0xEF ? 3
                       : c >= 0xF0 && c <= 0xF4 ? 4
                                                : 0;
    if (len == 0 || i + len > n) return false;
    for (size_t k = 1; k < len; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return false;
    const unsigned char c1 = static_cast<unsigned char>(s[i + 1]);
    if ((c == 0xE0 && c1 < 0xA0) || (c == 0xED && c1 > 0x9F) || (c == 0xF0 && c1 < 0x90) ||
        (c == 0xF4 && c1 > 0x8F))
      return false;
    i += len;
  }
  return true;
}

void AppendQuoted(std::string& out, std::string_view s) {
  if (Plain(s)) {
    out += '"';
    out.append(s.data(), s.size());
    out += '"';
    return;
  }
  // nlohmann's own escaping (control characters, UTF-8 checked, bad bytes replaced by U+FFFD).
  out +=
      nlohmann::json(std::string(s)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace

std::string JsonQuoted(std::string_view s) {
  std::string out;
  AppendQuoted(out, s);
  return out;
}

JsonWriter::JsonWriter(std::ostream& os) : os_(os) { buf_.reserve(kFlushAt + 4096); }

JsonWriter::~JsonWriter() { Flush(); }

void JsonWriter::Flush() {
  if (!buf_.empty()) os_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
  buf_.clear();
}

void JsonWriter::Indent() { buf_.append(2 * stack_.size(), ' '); }

void JsonWriter::BeforeValue() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (stack_.empty()) return;
  Level& l = stack_.back();
  PC_DEMAND(!l.object, "a value in an object needs a key");
  buf_ += l.any ? ",\n" : "[\n";
  l.any = true;
  Indent();
}

JsonWriter& JsonWriter::Key(std::string_view key) {
  PC_DEMAND(!stack_.empty() && stack_.back().object && !after_key_, "a key outside an object");
  Level& l = stack_.back();
  PC_DEMAND(l.ordered || !l.any || key > l.last_key,
            "keys of an object must ascend (as nlohmann::json orders them): \"" + std::string(key) +
                "\" after \"" + l.last_key + "\"");
  buf_ += l.any ? ",\n" : "{\n";
  l.any = true;
  if (!l.ordered) l.last_key = key;
  Indent();
  AppendQuoted(buf_, key);
  buf_ += ": ";
  after_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::BeginObject(bool ordered) {
  BeforeValue();
  stack_.push_back({true, ordered, false, {}});
  return *this;
}

JsonWriter& JsonWriter::EndObject() {
  PC_DEMAND(!stack_.empty() && stack_.back().object && !after_key_, "EndObject without an object");
  return Close("{}", '}');
}

JsonWriter& JsonWriter::Close(const char* empty, char close) {
  const bool any = stack_.back().any;
  stack_.pop_back();
  if (any) {
    buf_ += '\n';
    Indent();
    buf_ += close;
  } else {
    buf_ += empty;
  }
  if (buf_.size() >= kFlushAt) Flush();
  return *this;
}

JsonWriter& JsonWriter::BeginArray() {
  BeforeValue();
  stack_.push_back({false, false, false, {}});
  return *this;
}

JsonWriter& JsonWriter::EndArray() {
  PC_DEMAND(!stack_.empty() && !stack_.back().object, "EndArray without an array");
  return Close("[]", ']');
}

JsonWriter& JsonWriter::Value(double v) {
  BeforeValue();
  if (!std::isfinite(v)) {
    buf_ += "null";
    return *this;
  }
  char tmp[64];
  char* end = nlohmann::detail::to_chars(tmp, tmp + sizeof tmp, v);
  buf_.append(tmp, static_cast<size_t>(end - tmp));
  return *this;
}

JsonWriter& JsonWriter::Integer(long long v) {
  BeforeValue();
  char tmp[32];
  auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
  buf_.append(tmp, r.ptr);
  return *this;
}

JsonWriter& JsonWriter::Value(bool v) {
  BeforeValue();
  buf_ += v ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::Value(std::string_view v) {
  BeforeValue();
  AppendQuoted(buf_, v);
  return *this;
}

JsonWriter& JsonWriter::Null() {
  BeforeValue();
  buf_ += "null";
  return *this;
}

JsonWriter& JsonWriter::Vec3(std::string_view key, double x, double y, double z) {
  Key(key);
  BeginArray();
  Value(x);
  Value(y);
  Value(z);
  return EndArray();
}

}  // namespace pipeclimb
