#include "config/yaml_map.hpp"

#include <yaml-cpp/eventhandler.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

namespace dronesim {
namespace {

/// User text echoed in a message stays on one line: control characters (newline, CR, NUL, ...)
/// are written as escapes.
std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

/// Echoed input is cut short: a 100 MB key made a 100 MB error line.
std::string shortened(const std::string& s, std::size_t most) {
  if (s.size() <= most) return s;
  return s.substr(0, most) + "... (" + std::to_string(s.size()) + " bytes)";
}

std::string format_error(const std::string& file, int line, int col, const std::string& field, const std::string& what) {
  return escaped(shortened(file, 1000)) + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + escaped(shortened(field, 200)) +
         ": " + escaped(shortened(what, 500));
}

/// Where a second document starts, if the text has one.
std::optional<YAML::Mark> second_document(const std::string& text) {
  struct Starts final : YAML::EventHandler {
    std::optional<YAML::Mark> mark;
    void OnDocumentStart(const YAML::Mark& m) override { mark = m; }
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnMapEnd() override {}
  } first, next;
  std::istringstream in(text);
  YAML::Parser parser(in);
  if (!parser.HandleNextDocument(first)) return std::nullopt;
  if (!parser.HandleNextDocument(next)) return std::nullopt;
  // The parser stuck on a token it cannot use (the #1040 case): a syntax error, not a document.
  if (next.mark && first.mark && next.mark->pos == first.mark->pos) {
    throw YAML::ParserException(*next.mark, "not valid YAML here (a stray ',' or similar)");
  }
  return next.mark;
}

}  // namespace

InputError::InputError(const std::string& file, int line, int col, const std::string& field, const std::string& what)
    : std::runtime_error(format_error(file, line, col, field, what)),
      file_(file),
      line_(line),
      column_(col),
      field_(field),
      message_(what) {}

void check_input_file(const std::string& path, std::uintmax_t max_bytes) {
  // Refused before reading: a device or pipe (/dev/zero reads forever, a FIFO blocks) and
  // oversized files.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    throw InputError(path, 1, 1, "file", "not a regular file");
  }
  if (!ec && std::filesystem::exists(status) && std::filesystem::file_size(path, ec) > max_bytes) {
    throw InputError(path, 1, 1, "file", "larger than the " + std::to_string(max_bytes >> 20) + " MiB limit for input files");
  }
}

YAML::Node load_yaml_file(const std::string& path) {
  check_input_file(path, kMaxInputBytes);
  std::ifstream in(path);
  if (!in) throw InputError(path, 1, 1, "file", std::string("cannot read: ") + std::strerror(errno));
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, 1, 1, "file", "cannot read");
  try {
    // One document only: a second one (or text after "...") is not silently dropped. Not
    // YAML::LoadAll: in yaml-cpp 0.7 it loops forever, allocating, on input as small as ","
    // (jbeder/yaml-cpp#1040, fixed upstream by #1319; found by fuzz_system). The parser is asked
    // for at most two documents instead.
    if (const std::optional<YAML::Mark> second = second_document(text.str())) {
      throw InputError(path, second->line >= 0 ? second->line + 1 : 1, second->column >= 0 ? second->column + 1 : 1, "document",
                       "a second YAML document; a file holds one");
    }
    YAML::Node root = YAML::Load(text.str());
    if (!root.IsMap()) {
      const int line = root.Mark().line >= 0 ? root.Mark().line + 1 : 1;
      const int col = root.Mark().column >= 0 ? root.Mark().column + 1 : 1;
      throw InputError(path, line, col, "document", "expected a mapping of keys to values");
    }
    return root;
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, e.mark.column + 1, "yaml", e.msg);
  }
}

YamlMap::YamlMap(const YAML::Node& node, std::string file, std::string path) : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.IsMap()) fail_at(node_, path_.empty() ? "document" : path_, "expected a mapping");
  std::vector<std::string> seen;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) fail_at(kv.first, field(key), "duplicate key");
    seen.push_back(key);
  }
}

void YamlMap::ask(std::string_view key) const {
  if (std::find(asked_.begin(), asked_.end(), key) == asked_.end()) asked_.emplace_back(key);
}

void YamlMap::finish() const {
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (std::find(asked_.begin(), asked_.end(), key) != asked_.end()) continue;
    const std::string guess = nearest(key, asked_);
    if (!guess.empty()) fail_at(kv.first, field(key), "unknown key (did you mean '" + guess + "'?)");
    std::vector<std::string> valid = asked_;
    std::sort(valid.begin(), valid.end());
    std::string list;
    for (const std::string& k : valid) list += (list.empty() ? "" : ", ") + k;
    fail_at(kv.first, field(key), "unknown key (expected one of: " + list + ")");
  }
}

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  // Levenshtein distance, one row at a time.
  const auto distance = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diag = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
        diag = up;
      }
    }
    return row[b.size()];
  };
  const std::size_t limit = std::clamp<std::size_t>(word.size() / 3, 1, 3);
  std::string best;
  std::size_t best_d = limit + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

bool YamlMap::has(std::string_view key) const {
  ask(key);
  return static_cast<bool>(node_[std::string(key)]);
}

YAML::Node YamlMap::get(std::string_view key) const {
  ask(key);
  // A const Node's operator[] returns a "zombie" for an absent key, on which IsSequence(),
  // size() and friends throw YAML::InvalidNode; callers test the shape of what they get, so an
  // absent key is a valid node of type Undefined instead (false, not a sequence, size 0).
  const YAML::Node n = node_[std::string(key)];
  return n ? n : YAML::Node(YAML::NodeType::Undefined);
}

std::string YamlMap::field(std::string_view key) const { return path_.empty() ? std::string(key) : path_ + "." + std::string(key); }

void YamlMap::fail_at(const YAML::Node& at, const std::string& field_name, const std::string& what) const {
  YAML::Mark m = at.Mark();
  // A copied node has no place (its mark is the default, 0:0 at offset 0, which in a nested map
  // no node of the file has): take the one of the key it was copied from.
  if (origins_ && m.pos <= 0 && m.line <= 0 && m.column <= 0) {
    m = origins_->group;
    const std::string& pre = origins_->prefix;
    if (field_name.size() > pre.size() + 1 && field_name.compare(0, pre.size(), pre) == 0 && field_name[pre.size()] == '.') {
      const std::string key = field_name.substr(pre.size() + 1, field_name.find_first_of(".[", pre.size() + 1) - pre.size() - 1);
      if (const auto it = origins_->keys.find(key); it != origins_->keys.end()) m = it->second;
    }
  }
  throw InputError(file_, m.line >= 0 ? m.line + 1 : 1, m.column >= 0 ? m.column + 1 : 1, field_name, what);
}

void YamlMap::fail(std::string_view key, const std::string& what) const {
  ask(key);
  const YAML::Node n = node_[std::string(key)];
  fail_at(n ? n : node_, field(key), what);
}

YAML::Node YamlMap::required(std::string_view key) const {
  ask(key);
  YAML::Node n = node_[std::string(key)];
  if (!n) {
    // A misspelt required key is reported as the misspelling, not as a missing field.
    for (const auto& kv : node_) {
      const std::string other = kv.first.Scalar();
      if (std::find(asked_.begin(), asked_.end(), other) == asked_.end() && nearest(other, {std::string(key)}) == key) {
        fail_at(kv.first, field(other), "unknown key (did you mean '" + std::string(key) + "'?)");
      }
    }
  }
  if (!n || n.IsNull()) fail(key, "required field is missing");
  return n;
}

double YamlMap::number_at(const YAML::Node& n, const std::string& field_name) const {
  if (!n.IsScalar()) fail_at(n, field_name, "expected a number");
  // yaml-cpp tags a quoted scalar "!": "10" is a string, not a number.
  if (n.Tag() == "!") fail_at(n, field_name, "expected a number, got the quoted string '" + n.Scalar() + "'");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail_at(n, field_name, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail_at(n, field_name, "must be finite, got '" + n.Scalar() + "'");
  return v;
}

double YamlMap::number(std::string_view key, std::optional<double> fallback) const {
  if (!has(key) && fallback) return *fallback;
  return number_at(required(key), field(key));
}

double YamlMap::positive(std::string_view key, std::optional<double> fallback) const {
  const double v = number(key, fallback);
  if (!(v > 0.0)) fail(key, "must be positive, got " + node_[std::string(key)].Scalar());
  return v;
}

double YamlMap::non_negative(std::string_view key, std::optional<double> fallback) const {
  const double v = number(key, fallback);
  if (v < 0.0) fail(key, "must not be negative, got " + node_[std::string(key)].Scalar());
  return v;
}

int YamlMap::positive_int(std::string_view key, std::optional<int> fallback) const {
  const double v = number(key, fallback ? std::optional<double>(*fallback) : std::nullopt);
  if (v <= 0.0 || v != std::floor(v) || v > 1e9) fail(key, "must be a positive integer");
  return static_cast<int>(v);
}

bool YamlMap::boolean(std::string_view key, std::optional<bool> fallback) const {
  if (!has(key) && fallback) return *fallback;
  const YAML::Node n = required(key);
  // YAML 1.2's booleans only, unquoted: yaml-cpp would also take "yes", "on", "y" (YAML 1.1) and
  // the quoted string "true", which a typo or a string meant as a name should not become.
  if (n.IsScalar() && n.Tag() != "!") {
    const std::string& v = n.Scalar();
    if (v == "true" || v == "True" || v == "TRUE") return true;
    if (v == "false" || v == "False" || v == "FALSE") return false;
  }
  fail_at(n, field(key), "expected true or false, got '" + n.Scalar() + "'");
}

std::string YamlMap::string(std::string_view key, std::optional<std::string> fallback) const {
  if (!has(key) && fallback) return *fallback;
  const YAML::Node n = required(key);
  if (!n.IsScalar() || n.Scalar().empty()) fail_at(n, field(key), "expected a non-empty string");
  return n.Scalar();
}

Eigen::VectorXd YamlMap::vector(std::string_view key, int size, std::optional<Eigen::VectorXd> fallback) const {
  if (!has(key) && fallback) return *fallback;
  const YAML::Node n = required(key);
  const std::string name = field(key);
  if (!n.IsSequence() || static_cast<int>(n.size()) != size) {
    fail_at(n, name, "expected a list of " + std::to_string(size) + " numbers");
  }
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v[i] = number_at(n[i], name + "[" + std::to_string(i) + "]");
  return v;
}

Eigen::Vector3d YamlMap::vec3(std::string_view key, std::optional<Eigen::Vector3d> fallback) const {
  if (!has(key) && fallback) return *fallback;
  return vector(key, 3);
}

YamlMap YamlMap::map(std::string_view key) const {
  YamlMap m(required(key), file_, field(key));
  m.origins_ = origins_;
  return m;
}

YamlMap YamlMap::child(const YAML::Node& node, std::string path) const {
  YamlMap m(node, file_, std::move(path));
  m.origins_ = origins_;
  return m;
}

}  // namespace dronesim
