#include "drones/input_error.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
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

std::string format_error(const std::string& file, int line, int col, const std::string& field,
                         const std::string& what) {
  return escaped(file) + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + escaped(field) + ": " +
         escaped(what);
}

}  // namespace

InputError::InputError(const std::string& file, int line, int col, const std::string& field, const std::string& what)
    : std::runtime_error(format_error(file, line, col, field, what)), field_(field), line_(line) {}

YAML::Node load_yaml_file(const std::string& path) {
  // Refused before reading: a device or pipe (/dev/zero reads forever) and oversized files.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    throw InputError(path, 1, 1, "file", "not a regular file");
  }
  if (!ec && std::filesystem::exists(status) && std::filesystem::file_size(path, ec) > kMaxInputBytes) {
    throw InputError(path, 1, 1, "file", "larger than the " + std::to_string(kMaxInputBytes >> 20) + " MiB limit for input files");
  }
  std::ifstream in(path);
  if (!in) throw InputError(path, 1, 1, "file", std::string("cannot read: ") + std::strerror(errno));
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, 1, 1, "file", "cannot read");
  try {
    // One document only: a second one (or text after "...") is not silently dropped.
    const std::vector<YAML::Node> docs = YAML::LoadAll(text.str());
    if (docs.size() > 1) {
      const YAML::Mark m = docs[1].Mark();
      throw InputError(path, m.line >= 0 ? m.line + 1 : 1, m.column >= 0 ? m.column + 1 : 1, "document",
                       "a second YAML document; a file holds one");
    }
    YAML::Node root = docs.empty() ? YAML::Node() : docs[0];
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

YamlMap::YamlMap(const YAML::Node& node, std::string file, std::string path,
                 std::initializer_list<std::string_view> keys)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.IsMap()) fail_at(node_, path_.empty() ? "document" : path_, "expected a mapping");
  std::vector<std::string> seen;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) fail_at(kv.first, field(key), "duplicate key");
    seen.push_back(key);
    bool known = false;
    for (std::string_view k : keys) known = known || k == key;
    if (!known) {
      std::string list;
      for (std::string_view k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
      fail_at(kv.first, field(key), "unknown key (expected one of: " + list + ")");
    }
  }
}

bool YamlMap::has(std::string_view key) const { return static_cast<bool>(node_[std::string(key)]); }

std::string YamlMap::field(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void YamlMap::fail_at(const YAML::Node& at, const std::string& field_name, const std::string& what) const {
  const YAML::Mark m = at.Mark();
  throw InputError(file_, m.line >= 0 ? m.line + 1 : 1, m.column >= 0 ? m.column + 1 : 1, field_name, what);
}

void YamlMap::fail(std::string_view key, const std::string& what) const {
  const YAML::Node n = node_[std::string(key)];
  fail_at(n ? n : node_, field(key), what);
}

YAML::Node YamlMap::required(std::string_view key) const {
  YAML::Node n = node_[std::string(key)];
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
  try {
    if (n.IsScalar()) return n.as<bool>();
  } catch (const YAML::Exception&) {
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

YamlMap YamlMap::map(std::string_view key, std::initializer_list<std::string_view> keys) const {
  return YamlMap(required(key), file_, field(key), keys);
}

}  // namespace dronesim
