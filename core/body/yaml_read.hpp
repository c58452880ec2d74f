// SPDX-License-Identifier: MIT
/// @file
/// @brief Reading YAML text into plain types with errors that name the line,
///        the column and the field ("line 12, column 7: keyframes[0].points:
///        expected a list of [t, value] pairs"). Used by the rig, the
///        calibration file and the motion-script parsers.
///
/// yaml-cpp reports problems by throwing and creates entries on lookups;
/// this wrapper never lets either escape: lookups walk the map, conversions
/// use YAML::convert<>::decode, and `load` turns a parser exception into a
/// Status.
#pragma once

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>

#include "core/body/geometry.hpp"
#include "core/status.hpp"

namespace director::body::yaml {

/// Parses `text` into a document; a syntax error becomes an InvalidArgument
/// Status "line N, column M: <yaml-cpp's message>".
[[nodiscard]] Status load(std::string_view text, YAML::Node* root);

/// Collects the first error, with the position of the node it concerns.
class Reader {
 public:
  /// Records an error at `at` (its line and column) unless one is recorded.
  /// Always returns false, so `return r.fail(...)` reads naturally.
  bool fail(const YAML::Node& at, std::string_view field, std::string_view message);
  [[nodiscard]] bool ok() const { return error_.empty(); }
  [[nodiscard]] Status status() const;
  [[nodiscard]] const std::string& error() const { return error_; }

  /// The value of `key` in `map`, if present (no entry is created).
  [[nodiscard]] static std::optional<YAML::Node> get(const YAML::Node& map, std::string_view key);
  /// Fails on the first key of `map` not in `known`, suggesting the nearest.
  bool onlyKeys(const YAML::Node& map, std::string_view where,
                std::initializer_list<std::string_view> known);
  bool isMap(const YAML::Node& node, std::string_view field);
  bool isSequence(const YAML::Node& node, std::string_view field);

  bool number(const YAML::Node& node, std::string_view field, double* out);
  bool integer(const YAML::Node& node, std::string_view field, long long* out);
  bool boolean(const YAML::Node& node, std::string_view field, bool* out);
  bool string(const YAML::Node& node, std::string_view field, std::string* out);
  bool vec2(const YAML::Node& node, std::string_view field, Vec2* out);
  bool vec3(const YAML::Node& node, std::string_view field, Vec3* out);
  /// A finite number in [min, max].
  bool numberIn(const YAML::Node& node, std::string_view field, double min, double max,
                double* out);

  /// Optional fields: absent leaves *out unchanged and succeeds.
  bool optNumber(const YAML::Node& map, std::string_view key, std::string_view field, double* out);
  bool optNumberIn(const YAML::Node& map, std::string_view key, std::string_view field, double min,
                   double max, double* out);
  bool optString(const YAML::Node& map, std::string_view key, std::string_view field,
                 std::string* out);
  bool optBoolean(const YAML::Node& map, std::string_view key, std::string_view field, bool* out);
  bool optVec3(const YAML::Node& map, std::string_view key, std::string_view field, Vec3* out);
  /// Required field: absent fails at the map's position.
  bool require(const YAML::Node& map, std::string_view key, std::string_view field,
               YAML::Node* out);

 private:
  // n numbers in a list, written to out[0..n) only if all are good.
  bool numbers(const YAML::Node& node, std::string_view field, std::size_t n, const char* shape,
               double* out);
  std::string error_;
};

/// "field.key" / "field[i]" for nested messages.
[[nodiscard]] std::string join(std::string_view field, std::string_view key);
[[nodiscard]] std::string at(std::string_view field, std::size_t i);

}  // namespace director::body::yaml
