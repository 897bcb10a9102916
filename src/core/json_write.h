// JSON out, streamed: the one writer behind every JSON document pipeclimb writes (records, the
// report, `import`). Its text is exactly what nlohmann::json's dump(2) gives for the same document
// (two-space indentation, numbers in the shortest form that reads back, "null" for non-finite
// ones, keys of an object in ascending order unless it is begun as ordered), but nothing is built
// in memory first: an 870 MB `paths --json` streams at disk speed. Strings that are not valid
// UTF-8 are written with U+FFFD in place of the bad bytes.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace pipeclimb {

class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& os);
  /// Flushes what is buffered (does not check the stream: callers check it).
  ~JsonWriter();
  JsonWriter(const JsonWriter&) = delete;
  JsonWriter& operator=(const JsonWriter&) = delete;

  /// An object; `ordered`: its keys keep the order they are written in (else they must ascend).
  JsonWriter& BeginObject(bool ordered = false);
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  JsonWriter& Key(std::string_view key);

  JsonWriter& Value(double v);
  JsonWriter& Value(int v) { return Integer(v); }
  JsonWriter& Value(long v) { return Integer(v); }
  JsonWriter& Value(long long v) { return Integer(v); }
  JsonWriter& Value(unsigned v) { return Integer(static_cast<long long>(v)); }
  JsonWriter& Value(unsigned long v) { return Integer(static_cast<long long>(v)); }
  JsonWriter& Value(bool v);
  JsonWriter& Value(std::string_view v);
  JsonWriter& Value(const char* v) { return Value(std::string_view(v)); }
  JsonWriter& Value(const std::string& v) { return Value(std::string_view(v)); }
  JsonWriter& Null();

  /// Key(k) then Value(v).
  template <class T>
  JsonWriter& Field(std::string_view key, const T& v) {
    Key(key);
    return Value(v);
  }
  /// A number, or null when it is not finite.
  JsonWriter& Field(std::string_view key, double v) {
    Key(key);
    return Value(v);
  }
  /// Key(k) then [x, y, z].
  JsonWriter& Vec3(std::string_view key, double x, double y, double z);

  /// Pushes the buffer to the stream.
  void Flush();

 private:
  JsonWriter& Integer(long long v);
  JsonWriter& Close(const char* empty, char close);
  void BeforeValue();
  void Indent();
  struct Level {
    bool object = false, ordered = false, any = false;
    std::string last_key;
  };
  std::ostream& os_;
  std::string buf_;
  std::vector<Level> stack_;
  bool after_key_ = false;
};

/// `s` as a JSON string literal, quoted and escaped as nlohmann::json writes it.
std::string JsonQuoted(std::string_view s);

}  // namespace pipeclimb
