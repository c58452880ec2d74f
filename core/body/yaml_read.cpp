// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements yaml_read.hpp: Reading YAML text into plain types with errors that name the
///        line, the column and the field ("line 12, column 7.
#include "core/body/yaml_read.hpp"

#include <cmath>
#include <vector>

#include "core/body/text.hpp"
#include "core/text.hpp"

namespace director::body::yaml {

namespace {

std::string position(const YAML::Mark& mark) {
  return text::printf("line %d, column %d", mark.line + 1, mark.column + 1);
}

/// Nodes a document may have, counting each use of an alias: a file's
/// worth at one node per two bytes. More is an alias bomb ("billion
/// laughs") or an alias that contains itself.
constexpr std::size_t kMaxNodes = 2'000'000;

/// yaml-cpp keeps every pair of a map, a repeated key too, and lookups see
/// the first: a repeated key is a mistake that would be ignored silently,
/// so it is refused, naming both lines. Walks the tree without recursion.
Status refuseRepeatedKeys(const YAML::Node& root) {
  std::vector<YAML::Node> pending{root};
  std::size_t visited = 0;
  while (!pending.empty()) {
    if (++visited > kMaxNodes) {
      return {Errc::InvalidArgument,
              position(root.Mark()) + ": the document expands to more than " +
                  std::to_string(kMaxNodes) +
                  " nodes (an alias that contains itself, or aliases of aliases)"};
    }
    const YAML::Node node = pending.back();
    pending.pop_back();
    if (node.IsSequence()) {
      for (const auto& item : node) pending.push_back(item);
    } else if (node.IsMap()) {
      std::vector<std::pair<std::string, YAML::Mark>> seen;
      for (auto it = node.begin(); it != node.end(); ++it) {
        if (it->first.IsScalar()) {
          const std::string& key = it->first.Scalar();
          for (const auto& [earlier, mark] : seen) {
            if (earlier == key) {
              return {Errc::InvalidArgument,
                      position(it->first.Mark()) + ": " + ::director::text::printable(key, 80) +
                          ": the key is repeated (first at line " + std::to_string(mark.line + 1) +
                          "); each key may appear once"};
            }
          }
          seen.emplace_back(key, it->first.Mark());
        }
        pending.push_back(it->second);
      }
    }
  }
  return Status::ok();
}

}  // namespace

Status load(std::string_view text, YAML::Node* root) {
  try {
    *root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    // yaml-cpp throws on syntax errors; we report them as values.
    return {Errc::InvalidArgument,
            position(e.mark) + ": " + ::director::text::printable(e.msg, 200)};
  }
  return refuseRepeatedKeys(*root);
}

bool Reader::fail(const YAML::Node& node, std::string_view field, std::string_view message) {
  if (!error_.empty()) return false;
  std::string where;
  if (node.IsDefined()) {
    const YAML::Mark mark = node.Mark();
    if (!mark.is_null())
      where = text::printf("line %d, column %d: ", mark.line + 1, mark.column + 1);
  }
  error_ = where + std::string(field) + (field.empty() ? "" : ": ") + std::string(message);
  return false;
}

Status Reader::status() const {
  return ok() ? Status::ok() : Status(Errc::InvalidArgument, error_);
}

std::optional<YAML::Node> Reader::get(const YAML::Node& map, std::string_view key) {
  if (!map.IsDefined() || !map.IsMap()) return std::nullopt;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
  }
  return std::nullopt;
}

bool Reader::onlyKeys(const YAML::Node& map, std::string_view where,
                      std::initializer_list<std::string_view> known) {
  if (!isMap(map, where)) return false;
  const std::vector<std::string_view> names(known);
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
    bool found = false;
    for (std::string_view k : names) found = found || k == key;
    if (!found) {
      const std::string hint = text::closest(key, names.data(), names.size());
      return fail(
          it->first, where,
          "unknown field '" + key + "'" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
    }
  }
  return true;
}

bool Reader::isMap(const YAML::Node& node, std::string_view field) {
  if (node.IsDefined() && node.IsMap()) return true;
  return fail(node, field, "expected a map of fields");
}

bool Reader::isSequence(const YAML::Node& node, std::string_view field) {
  if (node.IsDefined() && node.IsSequence()) return true;
  return fail(node, field, "expected a list");
}

bool Reader::number(const YAML::Node& node, std::string_view field, double* out) {
  double v = 0.0;
  if (!node.IsDefined() || !node.IsScalar() || !YAML::convert<double>::decode(node, v) ||
      !std::isfinite(v)) {
    return fail(node, field, "expected a number");
  }
  *out = v;
  return true;
}

bool Reader::integer(const YAML::Node& node, std::string_view field, long long* out) {
  long long v = 0;
  if (!node.IsDefined() || !node.IsScalar() || !YAML::convert<long long>::decode(node, v)) {
    return fail(node, field, "expected a whole number");
  }
  *out = v;
  return true;
}

bool Reader::boolean(const YAML::Node& node, std::string_view field, bool* out) {
  bool v = false;
  if (!node.IsDefined() || !node.IsScalar() || !YAML::convert<bool>::decode(node, v)) {
    return fail(node, field, "expected true or false");
  }
  *out = v;
  return true;
}

bool Reader::string(const YAML::Node& node, std::string_view field, std::string* out) {
  if (!node.IsDefined() || !node.IsScalar())
    return fail(node, field, "expected a word or quoted text");
  *out = node.Scalar();
  return true;
}

bool Reader::numbers(const YAML::Node& node, std::string_view field, std::size_t n,
                     const char* shape, double* out) {
  if (!node.IsDefined() || !node.IsSequence() || node.size() != n)
    return fail(node, field, std::string("expected ") + shape);
  for (std::size_t i = 0; i < n; ++i) {
    if (!number(node[i], at(field, i), &out[i])) return false;
  }
  return true;
}

bool Reader::vec2(const YAML::Node& node, std::string_view field, Vec2* out) {
  Vec2 v;
  if (!numbers(node, field, 2, "[a, b]", v.data())) return false;
  *out = v;
  return true;
}

bool Reader::vec3(const YAML::Node& node, std::string_view field, Vec3* out) {
  Vec3 v;
  if (!numbers(node, field, 3, "[x, y, z]", v.data())) return false;
  *out = v;
  return true;
}

bool Reader::numberIn(const YAML::Node& node, std::string_view field, double min, double max,
                      double* out) {
  double v = 0.0;
  if (!number(node, field, &v)) return false;
  if (v < min || v > max) {
    return fail(node, field,
                text::printf("%s is outside %s..%s", text::number(v).c_str(),
                             text::number(min).c_str(), text::number(max).c_str()));
  }
  *out = v;
  return true;
}

bool Reader::optNumber(const YAML::Node& map, std::string_view key, std::string_view field,
                       double* out) {
  const auto n = get(map, key);
  return !n || number(*n, join(field, key), out);
}

bool Reader::optNumberIn(const YAML::Node& map, std::string_view key, std::string_view field,
                         double min, double max, double* out) {
  const auto n = get(map, key);
  return !n || numberIn(*n, join(field, key), min, max, out);
}

bool Reader::optString(const YAML::Node& map, std::string_view key, std::string_view field,
                       std::string* out) {
  const auto n = get(map, key);
  return !n || string(*n, join(field, key), out);
}

bool Reader::optBoolean(const YAML::Node& map, std::string_view key, std::string_view field,
                        bool* out) {
  const auto n = get(map, key);
  return !n || boolean(*n, join(field, key), out);
}

bool Reader::optVec3(const YAML::Node& map, std::string_view key, std::string_view field,
                     Vec3* out) {
  const auto n = get(map, key);
  return !n || vec3(*n, join(field, key), out);
}

bool Reader::require(const YAML::Node& map, std::string_view key, std::string_view field,
                     YAML::Node* out) {
  const auto n = get(map, key);
  if (!n) return fail(map, join(field, key), "missing");
  *out = *n;
  return true;
}

std::string join(std::string_view field, std::string_view key) {
  if (field.empty()) return std::string(key);
  return std::string(field) + "." + std::string(key);
}

std::string at(std::string_view field, std::size_t i) {
  return std::string(field) + "[" + std::to_string(i) + "]";
}

}  // namespace director::body::yaml
