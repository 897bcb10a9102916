#include "core/json_doc.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <vector>

#include "core/files.h"

namespace pipeclimb {
namespace {

// Forward iterator over the text that counts how far nlohmann's lexer has read.
struct CountingIt {
  using iterator_category = std::forward_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;
  const char* p = nullptr;
  size_t* consumed = nullptr;
  reference operator*() const { return *p; }
  CountingIt& operator++() {
    ++p;
    ++*consumed;
    return *this;
  }
  CountingIt operator++(int) {
    CountingIt old = *this;
    ++*this;
    return old;
  }
  bool operator==(const CountingIt& o) const { return p == o.p; }
  bool operator!=(const CountingIt& o) const { return p != o.p; }
};

using json = nlohmann::json;

// Builds the DOM and records the start offset of every value by its JSON pointer.
class LocatingHandler : public nlohmann::json_sax<json> {
 public:
  LocatingHandler(const std::string& text, const std::string& file, const size_t* consumed,
                  std::unordered_map<std::string, SourceLoc>* locs)
      : text_(text), file_(file), consumed_(consumed), locs_(locs) {}

  json result;

  bool null() override { return Value(json(nullptr)); }
  bool boolean(bool v) override { return Value(json(v)); }
  bool number_integer(number_integer_t v) override { return Value(json(v)); }
  bool number_unsigned(number_unsigned_t v) override { return Value(json(v)); }
  bool number_float(number_float_t v, const string_t&) override { return Value(json(v)); }
  bool string(string_t& v) override { return Value(json(v)); }
  bool binary(binary_t&) override { return Value(json()); }

  bool start_object(std::size_t) override {
    CheckDepth();
    json* j = Place(json::object());
    stack_.push_back({j, "", {}, 0});
    return true;
  }
  bool key(string_t& k) override {
    size_t start = TokenStart();
    Frame& f = stack_.back();
    if (!f.keys.insert(k).second) {
      throw InputError(file_, Loc(start), FieldName(Pointer() + "/" + k),
                       "duplicate key \"" + k + "\" (each key may appear once in an object)");
    }
    f.key = k;
    return true;
  }
  bool end_object() override {
    stack_.pop_back();
    last_end_ = *consumed_;
    return true;
  }
  bool start_array(std::size_t) override {
    CheckDepth();
    json* j = Place(json::array());
    stack_.push_back({j, "", {}, 0});
    return true;
  }
  bool end_array() override {
    stack_.pop_back();
    last_end_ = *consumed_;
    return true;
  }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception& ex) override {
    std::string what = ex.what();
    // nlohmann's message: "[json.exception.parse_error.101] parse error at line 3, column 5: ..."
    size_t colon = what.find(": ", what.find("parse error"));
    std::string detail = colon == what.npos ? what : what.substr(colon + 2);
    size_t off = position > 0 ? position - 1 : 0;
    if (ex.id == 406) {
      // A number too large for a double: valid JSON, so name the field and the number.
      size_t end = std::min(off + 1, text_.size()), start = end;
      while (start > last_end_ &&
             std::string_view("0123456789+-.eE").find(text_[start - 1]) != std::string_view::npos)
        --start;
      std::string field = Pointer();
      if (!stack_.empty())
        field += "/" + (stack_.back().node->is_array() ? std::to_string(stack_.back().next_index)
                                                       : stack_.back().key);
      throw InputError(file_, Loc(start), FieldName(field),
                       text_.substr(start, end - start) +
                           " is out of range (allowed: a finite number, at most about 1.8e308)");
    }
    throw InputError(file_, Loc(off), "", "JSON syntax error: " + detail);
  }

 private:
  struct Frame {
    json* node;
    std::string key;
    std::set<std::string> keys;
    size_t next_index;
  };

  void CheckDepth() {
    if (static_cast<int>(stack_.size()) >= kMaxJsonDepth)
      throw InputError(file_, Loc(TokenStart()), FieldName(Pointer()),
                       "nesting deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  }

  // 1-based line and column (columns count bytes) of an offset; offsets asked for only grow, so
  // the scan is linear over the whole file.
  SourceLoc Loc(size_t offset) {
    if (offset < cursor_) {
      cursor_ = 0;
      cursor_loc_ = {1, 1};
    }
    for (; cursor_ < offset && cursor_ < text_.size(); ++cursor_) {
      if (text_[cursor_] == '\n') {
        ++cursor_loc_.line;
        cursor_loc_.column = 1;
      } else {
        ++cursor_loc_.column;
      }
    }
    return cursor_loc_;
  }

  // First byte of the token just read: skips white space and separators after the last token.
  size_t TokenStart() {
    size_t end = *consumed_;
    size_t i = last_end_;
    while (i < end && (text_[i] == ' ' || text_[i] == '\t' || text_[i] == '\n' ||
                       text_[i] == '\r' || text_[i] == ',' || text_[i] == ':'))
      ++i;
    last_end_ = end;
    return i;
  }

  std::string Pointer() const {
    std::string p;
    for (size_t i = 1; i < stack_.size(); ++i) {
      const Frame& parent = stack_[i - 1];
      p += "/" + (parent.node->is_array() ? std::to_string(parent.next_index - 1) : parent.key);
    }
    return p;
  }

  // Puts a value at the current place; returns where it lives.
  json* Place(json v) {
    size_t start = TokenStart();
    json* where;
    std::string ptr;
    if (stack_.empty()) {
      result = std::move(v);
      where = &result;
    } else {
      Frame& f = stack_.back();
      if (f.node->is_array()) {
        f.node->push_back(std::move(v));
        where = &f.node->back();
        ++f.next_index;
      } else {
        where = &(*f.node)[f.key];
        *where = std::move(v);
      }
    }
    // Pointer of the placed value: parents' pointer plus its own key/index.
    ptr = Pointer();
    if (!stack_.empty()) {
      const Frame& f = stack_.back();
      ptr += "/" + (f.node->is_array() ? std::to_string(f.next_index - 1) : f.key);
    }
    (*locs_)[ptr] = Loc(start);
    return where;
  }

  bool Value(json v) {
    Place(std::move(v));
    return true;
  }

  const std::string& text_;
  const std::string& file_;
  const size_t* consumed_;
  std::unordered_map<std::string, SourceLoc>* locs_;
  std::vector<Frame> stack_;
  size_t last_end_ = 0;
  size_t cursor_ = 0;
  SourceLoc cursor_loc_{1, 1};
};

}  // namespace

JsonDoc JsonDoc::Parse(const std::string& text, const std::string& file) {
  JsonDoc doc;
  doc.file_ = file;
  size_t consumed = 0;
  CountingIt first{text.data(), &consumed};
  CountingIt last{text.data() + text.size(), &consumed};
  LocatingHandler handler(text, file, &consumed, &doc.locs_);
  json::sax_parse(first, last, &handler);
  doc.root_ = std::move(handler.result);
  return doc;
}

std::string FieldName(const std::string& ptr) {
  std::string out;
  size_t i = 0;
  while (i < ptr.size()) {
    size_t next = ptr.find('/', i + 1);
    std::string tok = ptr.substr(i + 1, next == ptr.npos ? ptr.npos : next - i - 1);
    bool index = !tok.empty() && tok.find_first_not_of("0123456789") == tok.npos;
    if (index && !out.empty()) {
      out += "[" + tok + "]";
    } else {
      if (!out.empty()) out += ".";
      out += tok;
    }
    i = next == ptr.npos ? ptr.size() : next;
  }
  return out;
}

JsonDoc JsonDoc::Load(const std::string& path, std::string_view what, std::size_t max_bytes) {
  return Parse(files::ReadInputFile(path, what, max_bytes), path);
}

SourceLoc JsonDoc::LocOf(const std::string& pointer) const {
  std::string p = pointer;
  while (true) {
    auto it = locs_.find(p);
    if (it != locs_.end()) return it->second;
    if (p.empty()) return {};
    p.erase(p.rfind('/'));
  }
}

}  // namespace pipeclimb
