// SPDX-License-Identifier: MIT
/// @file
/// @brief A small appending JSON writer for the viewer's messages: one
///        string, no tree, numbers by std::to_chars at a fixed precision.
///
/// The frame message is written 60 times a second and shared by every
/// connection, so it is built straight into one buffer. Non-finite numbers
/// (a part a recording does not carry is NaN) are written as null.
/// Commas are the writer's business: a value written after another in the
/// same object or array gets its comma.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace director::viewer {

class JsonWriter {
 public:
  explicit JsonWriter(std::size_t reserve = 1024) { out_.reserve(reserve); }

  JsonWriter& beginObject() {
    separate();
    out_ += '{';
    first_.push_back(true);
    return *this;
  }
  JsonWriter& endObject() {
    out_ += '}';
    first_.pop_back();
    return *this;
  }
  JsonWriter& beginArray() {
    separate();
    out_ += '[';
    first_.push_back(true);
    return *this;
  }
  JsonWriter& endArray() {
    out_ += ']';
    first_.pop_back();
    return *this;
  }
  /// The key of the next value in an object.
  JsonWriter& key(std::string_view k) {
    separate();
    quoted(k);
    out_ += ':';
    afterKey_ = true;
    return *this;
  }
  JsonWriter& string(std::string_view s) {
    separate();
    quoted(s);
    return *this;
  }
  JsonWriter& boolean(bool b) {
    separate();
    out_ += b ? "true" : "false";
    return *this;
  }
  JsonWriter& null() {
    separate();
    out_ += "null";
    return *this;
  }
  JsonWriter& integer(std::int64_t v) {
    separate();
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out_.append(buf, r.ptr);
    return *this;
  }
  /// A number with `decimals` (0..8) digits after the point; null if not
  /// finite.
  JsonWriter& number(double v, int decimals) {
    static constexpr double kHalfUnit[] = {0.5, 5e-2, 5e-3, 5e-4, 5e-5, 5e-6, 5e-7, 5e-8, 5e-9};
    separate();
    if (!std::isfinite(v)) {
      out_ += "null";
      return *this;
    }
    decimals = decimals < 0 ? 0 : decimals > 8 ? 8 : decimals;
    if (std::abs(v) < kHalfUnit[decimals]) v = 0.0;  // no "-0.00"
    char buf[40];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
    out_.append(buf, r.ptr);
    return *this;
  }
  JsonWriter& vec3(const Eigen::Vector3d& v, int decimals) {
    beginArray();
    number(v.x(), decimals);
    number(v.y(), decimals);
    number(v.z(), decimals);
    return endArray();
  }
  /// Already-encoded JSON (e.g. a frameToJson line), inserted as a value.
  JsonWriter& raw(std::string_view json) {
    separate();
    out_ += json;
    return *this;
  }

  [[nodiscard]] std::string take() { return std::move(out_); }
  [[nodiscard]] const std::string& str() const { return out_; }

 private:
  void separate() {
    if (afterKey_) {
      afterKey_ = false;
      return;
    }
    if (first_.empty()) return;
    if (!first_.back()) out_ += ',';
    first_.back() = false;
  }
  void quoted(std::string_view s) {
    out_ += '"';
    for (const char c : s) {
      switch (c) {
        case '"':
          out_ += "\\\"";
          break;
        case '\\':
          out_ += "\\\\";
          break;
        case '\n':
          out_ += "\\n";
          break;
        case '\r':
          out_ += "\\r";
          break;
        case '\t':
          out_ += "\\t";
          break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            static constexpr char kHex[] = "0123456789abcdef";
            out_ += "\\u00";
            out_ += kHex[(c >> 4) & 0xF];
            out_ += kHex[c & 0xF];
          } else {
            out_ += c;
          }
      }
    }
    out_ += '"';
  }

  std::string out_;
  std::vector<bool> first_;
  bool afterKey_ = false;
};

}  // namespace director::viewer
