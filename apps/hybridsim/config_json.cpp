// JSON → ConfigNode with nlohmann/json's SAX parser. nlohmann/json keeps no
// source positions, so the parser reads the text through a counting
// iterator: at every SAX event the count is the offset just past the token
// the lexer has read, from which the token's start, line and column follow.
#include <cstdint>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hybrid/errors.hpp"
#include "hybridsim/config_document.hpp"

namespace hybridsim {

namespace {

// An input iterator over the text that tells a shared counter how far the
// lexer has read (the parser copies iterators; the copies share the count).
class CountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator(const char* p, std::size_t* consumed) : p_(p), consumed_(consumed) {}
  reference operator*() const { return *p_; }
  CountingIterator& operator++() {
    ++p_;
    ++*consumed_;
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const CountingIterator& o) const { return p_ == o.p_; }
  bool operator!=(const CountingIterator& o) const { return p_ != o.p_; }

 private:
  const char* p_;
  std::size_t* consumed_;
};

class TreeBuilder : public nlohmann::json_sax<nlohmann::json> {
 public:
  TreeBuilder(std::string_view text, const std::string& file, const std::size_t& consumed)
      : text_(text), file_(file), consumed_(consumed) {
    line_starts_.push_back(0);
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') line_starts_.push_back(i + 1);
    }
  }

  ConfigNode take_root() { return std::move(root_); }

  bool null() override { return scalar(other("null", 4)); }
  bool boolean(bool v) override {
    ConfigNode n = at(consumed_ - (v ? 4 : 5));
    n.kind = ConfigNode::Kind::boolean;
    n.boolean = v;
    return scalar(std::move(n));
  }
  bool number_integer(number_integer_t v) override {
    ConfigNode n = at(number_start());
    n.kind = ConfigNode::Kind::integer;
    n.integer = v;
    return scalar(std::move(n));
  }
  bool number_unsigned(number_unsigned_t v) override {
    ConfigNode n = at(number_start());
    n.kind = ConfigNode::Kind::integer;
    if (v > static_cast<number_unsigned_t>(std::numeric_limits<std::int64_t>::max())) {
      n.out_of_range = true;
      n.text = std::to_string(v);
    } else {
      n.integer = static_cast<std::int64_t>(v);
    }
    return scalar(std::move(n));
  }
  bool number_float(number_float_t v, const string_t&) override {
    ConfigNode n = at(number_start());
    n.kind = ConfigNode::Kind::floating;
    n.number = v;
    return scalar(std::move(n));
  }
  bool string(string_t& v) override {
    ConfigNode n = at(string_start());
    n.kind = ConfigNode::Kind::string;
    n.text = v;
    return scalar(std::move(n));
  }
  bool binary(binary_t&) override { return scalar(other("binary", 0)); }
  bool start_object(std::size_t) override { return open(ConfigNode::Kind::table); }
  bool start_array(std::size_t) override { return open(ConfigNode::Kind::array); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }

  bool key(string_t& k) override {
    const SourcePos pos = where(string_start());
    const ConfigNode& table = stack_.back();
    if (table.find(k) != nullptr) {
      throw hybrid::InvalidArgument(location_prefix(file_, pos) + "duplicate key '" + one_line(k) + "'");
    }
    pending_key_ = k;
    pending_key_pos_ = pos;
    return true;
  }

  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& ex) override {
    // ex.what(): "[json.exception.parse_error.101] parse error at line 3,
    // column 7: syntax error while parsing value - invalid literal; ...".
    // The line and column come from `position` (bytes read) instead, the
    // same way as every other position in this file; the text keeps only
    // what went wrong.
    std::string what = ex.what();
    const auto colon = what.find(": ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    if (what.rfind("syntax error ", 0) == 0) what = what.substr(13);
    throw hybrid::InvalidArgument(location_prefix(file_, where(position == 0 ? 0 : position - 1)) +
                                  "JSON syntax error " + one_line(what));
  }

 private:
  SourcePos where(std::size_t offset) const {
    // The last line start at or before offset.
    std::size_t lo = 0, hi = line_starts_.size();
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      (line_starts_[mid] <= offset ? lo : hi) = mid;
    }
    return {static_cast<long>(lo + 1), static_cast<long>(offset - line_starts_[lo] + 1)};
  }
  ConfigNode at(std::size_t offset) const {
    ConfigNode n;
    n.pos = where(offset);
    return n;
  }
  ConfigNode other(const char* name, std::size_t length) const {
    ConfigNode n = at(consumed_ >= length ? consumed_ - length : 0);
    n.other_name = name;
    return n;
  }
  // The lexer reads one character past a number (then "ungets" it, which
  // an iterator cannot see), unless the number ends the text.
  std::size_t number_start() const {
    std::size_t end = consumed_;
    if (end > 0 && end <= text_.size() && !is_number_char(text_[end - 1])) --end;
    std::size_t b = end;
    while (b > 0 && is_number_char(text_[b - 1])) --b;
    return b;
  }
  static bool is_number_char(char c) {
    return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
  }
  // A string token ends at its closing quote; its opening quote is the
  // first quote before that not escaped by an odd run of backslashes.
  std::size_t string_start() const {
    if (consumed_ < 2) return 0;
    std::size_t j = consumed_ - 1;  // the closing quote
    while (j > 0) {
      --j;
      if (text_[j] != '"') continue;
      std::size_t backslashes = 0;
      while (j >= backslashes + 1 && text_[j - backslashes - 1] == '\\') ++backslashes;
      if (backslashes % 2 == 0) return j;
    }
    return 0;
  }

  bool open(ConfigNode::Kind kind) {
    if (static_cast<int>(stack_.size()) >= kMaxConfigNesting) {
      throw hybrid::InvalidArgument(location_prefix(file_, where(consumed_ - 1)) + "nesting deeper than " +
                                    std::to_string(kMaxConfigNesting) + " levels");
    }
    ConfigNode n = at(consumed_ - 1);
    n.kind = kind;
    keys_.push_back({pending_key_, pending_key_pos_});
    stack_.push_back(std::move(n));
    return true;
  }
  bool close() {
    ConfigNode n = std::move(stack_.back());
    stack_.pop_back();
    auto [key, key_pos] = std::move(keys_.back());
    keys_.pop_back();
    pending_key_ = std::move(key);
    pending_key_pos_ = key_pos;
    return scalar(std::move(n));
  }
  // Attach a finished value to the enclosing array or object (or make it the root).
  bool scalar(ConfigNode n) {
    if (stack_.empty()) {
      root_ = std::move(n);
      return true;
    }
    ConfigNode& parent = stack_.back();
    if (parent.kind == ConfigNode::Kind::array) {
      parent.items.push_back(std::move(n));
    } else {
      n.pos = pending_key_pos_;  // an entry is located at its key
      parent.entries.push_back(ConfigEntry{std::move(pending_key_), std::move(n)});
      pending_key_.clear();
    }
    return true;
  }

  std::string_view text_;
  const std::string& file_;
  const std::size_t& consumed_;
  std::vector<std::size_t> line_starts_;
  std::vector<ConfigNode> stack_;
  std::vector<std::pair<std::string, SourcePos>> keys_;  // the key of each open container
  std::string pending_key_;
  SourcePos pending_key_pos_;
  ConfigNode root_;
};

}  // namespace

ConfigNode parse_json_document(std::string_view text, const std::string& file) {
  std::size_t consumed = 0;
  TreeBuilder builder(text, file, consumed);
  CountingIterator first(text.data(), &consumed), last(text.data() + text.size(), &consumed);
  nlohmann::json::sax_parse(first, last, &builder);
  return builder.take_root();
}

}  // namespace hybridsim
