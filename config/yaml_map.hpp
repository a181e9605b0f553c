// Bad-input reporting and checked YAML field access, shared by every file the program reads
// (scenes, models, linear systems). Every error is one line "FILE:LINE:COL: FIELD: what is
// wrong" (line and column 1-based).
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace dronesim {

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, int line, int col, const std::string& field, const std::string& what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& field() const { return field_; }
  /// What is wrong, without the location and field (as given, not escaped).
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string field_;
  std::string message_;
};

/// Input files (scenes, models, linear systems, recordings) larger than this are refused.
inline constexpr std::uintmax_t kMaxInputBytes = 16u << 20;

/// Throws InputError (FILE:1:1: file: ...) unless `path` is a regular file (not a device or a
/// pipe) of at most max_bytes; a missing file is left to the reader to report.
void check_input_file(const std::string& path, std::uintmax_t max_bytes);

/// Loads a YAML file (one document, a regular file within kMaxInputBytes); unreadable files,
/// syntax errors, duplicate keys and second documents become InputError.
YAML::Node load_yaml_file(const std::string& path);

/// A YAML mapping read with checks: every value the right type, finite, and within its bounds;
/// no key twice. The keys a reader asks about (has, number, map, get, ...) are the valid ones:
/// finish() rejects any other key in the file, naming the nearest valid one ("did you mean
/// 'position'?"), so there are no separate lists of allowed keys to keep in step with the code.
/// `path` names the map in messages ("drones[0].controller").
class YamlMap {
 public:
  YamlMap(const YAML::Node& node, std::string file, std::string path);

  bool has(std::string_view key) const;
  /// The raw value, for lists and other shapes; absent, a valid node of type Undefined (so
  /// IsSequence(), IsMap() and size() answer false / 0 instead of throwing).
  YAML::Node get(std::string_view key) const;
  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  std::string field(std::string_view key) const;

  double number(std::string_view key, std::optional<double> fallback = std::nullopt) const;
  double positive(std::string_view key, std::optional<double> fallback = std::nullopt) const;
  double non_negative(std::string_view key, std::optional<double> fallback = std::nullopt) const;
  int positive_int(std::string_view key, std::optional<int> fallback = std::nullopt) const;
  bool boolean(std::string_view key, std::optional<bool> fallback = std::nullopt) const;
  std::string string(std::string_view key, std::optional<std::string> fallback = std::nullopt) const;
  Eigen::VectorXd vector(std::string_view key, int size, std::optional<Eigen::VectorXd> fallback = std::nullopt) const;
  Eigen::Vector3d vec3(std::string_view key, std::optional<Eigen::Vector3d> fallback = std::nullopt) const;
  /// A nested map (required; check has() first for an optional one).
  YamlMap map(std::string_view key) const;

  /// A finite number at an arbitrary node (e.g. a matrix entry), reported as `field`.
  double number_at(const YAML::Node& n, const std::string& field) const;

  /// Rejects the first key no reader asked about, with the nearest valid key if one is close.
  /// Call once the map has been read.
  void finish() const;

  /// Error at the value of `key` (or at this map when the key is absent).
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;
  /// Error at an arbitrary node.
  [[noreturn]] void fail_at(const YAML::Node& at, const std::string& field, const std::string& what) const;
  /// Where errors point for nodes copied from elsewhere in the file (a group's drones are made
  /// from copies of its keys, which have no place of their own): under `prefix`, the mark of
  /// the top-level key the field is in, else `group`. Maps read from this one inherit it.
  struct Origins {
    std::string prefix;
    std::map<std::string, YAML::Mark> keys;
    YAML::Mark group;
  };
  void located_by(std::shared_ptr<Origins> origins) { origins_ = std::move(origins); }
  /// A map inside this one (a list's entry): same file, the given field path, the same origins.
  YamlMap child(const YAML::Node& node, std::string path) const;

 private:
  YAML::Node required(std::string_view key) const;
  void ask(std::string_view key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  mutable std::vector<std::string> asked_;  ///< the keys readers asked about: the valid ones
  std::shared_ptr<const Origins> origins_;
};

/// The candidate nearest to `word` by edit distance, or "" when none is within a third of its
/// length (at least 1, at most 3 edits).
std::string nearest(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace dronesim
