// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements sample_format.hpp: Body samples as text, CSV (named columns) or JSON lines.
#include "server/sample_format.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "core/bms/values.hpp"

namespace director::server {
namespace {

std::string number(double v) {
  if (std::isnan(v)) return "";
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

std::string staleParts(body::PartMask stale) {
  std::string text = bms::partList(stale);
  for (char& c : text) {
    if (c == ',') c = '+';
  }
  return text;
}

std::string milliseconds(Duration d) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", toSeconds(d) * 1e3);
  return text;
}

/// `v` to `digits` significant digits, for JSON: derivatives of 0.1-unit
/// integers print as 10 rather than 10.000000000000853 (the same precision
/// as the text and CSV forms).
double tidy(double v, int digits = 6) {
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return std::strtod(text, nullptr);
}

std::string seconds(Instant t) {
  char text[40];
  std::snprintf(text, sizeof text, "%.9f", toSeconds(t));
  return text;
}

}  // namespace

std::optional<SampleFormat> parseSampleFormat(std::string_view name) {
  if (name == "text") return SampleFormat::Text;
  if (name == "csv") return SampleFormat::Csv;
  if (name == "json") return SampleFormat::Json;
  return std::nullopt;
}

std::string csvHeader(body::PartMask mask, bool latency) {
  std::string line = "record,frame,timestamp,time_of_day,updated_s,cause,stale";
  if (latency) line += ",latency_ms";
  bms::forEachField(mask, [&](body::Part part, const body::Field& f) {
    line += ',';
    line += body::fieldName(part, f);
  });
  return line;
}

std::optional<std::string> SampleFormatter::calibration(const bms::Calibration& c) {
  switch (format_) {
    case SampleFormat::Csv:
      if (csvMask_) {
        if (*csvMask_ == c.config.mask) return std::string{};
        return std::nullopt;  // one CSV, one set of columns
      }
      csvMask_ = c.config.mask;
      return csvHeader(c.config.mask, latency_);
    case SampleFormat::Json: {
      nlohmann::json limits = nlohmann::json::object();
      std::size_t i = 0;
      bms::forEachField(c.config.mask, [&](body::Part part, const body::Field& f) {
        if (i >= c.limits.size()) return;
        const double bias = body::fieldBias(f);
        const double lo = bms::dequantize(c.limits[i].min, bias);
        const double hi = bms::dequantize(c.limits[i].max, bias);
        limits[body::fieldName(part, f)] = {std::isnan(lo) ? nlohmann::json() : nlohmann::json(lo),
                                            std::isnan(hi) ? nlohmann::json() : nlohmann::json(hi)};
        ++i;
      });
      nlohmann::json j = {{"type", "calibration"},
                          {"configuration", c.configSequence},
                          {"parts", bms::partList(c.config.mask)},
                          {"rate_hz", bms::toHz(c.config.rateMilliHz)},
                          {"mode", bms::modeName(c.config.mode)},
                          {"limits", limits}};
      return j.dump();
    }
    case SampleFormat::Text: {
      std::string text = "# calibration " + std::to_string(c.configSequence) + ": " +
                         bms::partList(c.config.mask) + ", " +
                         std::string(bms::modeName(c.config.mode));
      if (c.config.mode == bms::Mode::Stream)
        text += " at " + number(bms::toHz(c.config.rateMilliHz)) + " Hz";
      std::size_t i = 0;
      bms::forEachField(c.config.mask, [&](body::Part part, const body::Field& f) {
        if (i >= c.limits.size() || f.kind == body::FieldKind::Normal ||
            f.kind == body::FieldKind::Approach) {
          ++i;
          return;
        }
        const double bias = body::fieldBias(f);
        text += "\n#   " + body::fieldName(part, f) + " " +
                number(bms::dequantize(c.limits[i].min, bias)) + " .. " +
                number(bms::dequantize(c.limits[i].max, bias));
        ++i;
      });
      return text;
    }
  }
  return std::string{};
}

std::string SampleFormatter::sample(const bms::BodySample& s,
                                    std::optional<Duration> latency) const {
  const bms::DataRecord& r = s.record;
  const auto& values = s.values(level_);
  const char* cause = r.cause == bms::Cause::Poll ? "poll" : "stream";
  switch (format_) {
    case SampleFormat::Csv: {
      std::string line = std::to_string(r.recordSequence) + "," + std::to_string(r.frameSequence) +
                         "," + std::to_string(r.timestamp) + "," +
                         bms::formatTimeOfDay(r.timestamp) + "," + seconds(r.modelUpdatedAt) + "," +
                         cause + "," + staleParts(r.stale);
      if (latency_) line += "," + (latency ? milliseconds(*latency) : std::string{});
      const std::size_t n = body::fieldCount(r.mask);
      for (std::size_t i = 0; i < n; ++i)
        line += "," + (i < values.size() ? number(values[i]) : std::string{});
      return line;
    }
    case SampleFormat::Json: {
      nlohmann::json v = nlohmann::json::object();
      std::size_t i = 0;
      bms::forEachField(r.mask, [&](body::Part part, const body::Field& f) {
        const bool have = i < values.size() && !std::isnan(values[i]);
        v[body::fieldName(part, f)] = have ? nlohmann::json(tidy(values[i])) : nlohmann::json();
        ++i;
      });
      nlohmann::json stale = nlohmann::json::array();
      for (std::size_t p = 0; p < body::kPartCount; ++p) {
        if (r.stale & body::maskOf(static_cast<body::Part>(p)))
          stale.push_back(body::partName(static_cast<body::Part>(p)));
      }
      nlohmann::json j = {{"type", "sample"},
                          {"record", r.recordSequence},
                          {"frame", r.frameSequence},
                          {"timestamp", r.timestamp},
                          {"time_of_day", bms::formatTimeOfDay(r.timestamp)},
                          {"updated_s", std::strtod(seconds(r.modelUpdatedAt).c_str(), nullptr)},
                          {"cause", cause},
                          {"stale", stale},
                          {"level", bms::levelName(level_)}};
      if (latency_)
        j["latency_ms"] =
            latency ? nlohmann::json(tidy(toSeconds(*latency) * 1e3)) : nlohmann::json();
      j["values"] = values.empty() ? nlohmann::json() : v;
      return j.dump();
    }
    case SampleFormat::Text: {
      std::string line = "#" + std::to_string(r.recordSequence) + " frame " +
                         std::to_string(r.frameSequence) + " " + bms::formatTimeOfDay(r.timestamp) +
                         " " + cause;
      if (r.stale) line += " stale " + staleParts(r.stale);
      if (latency) line += " latency " + milliseconds(*latency) + " ms";
      if (values.empty()) {
        line += " (no " + std::string(bms::levelName(level_)) + " yet)";
        return line;
      }
      std::size_t i = 0;
      bms::forEachField(r.mask, [&](body::Part part, const body::Field& f) {
        line += "  " + body::fieldName(part, f) + "=" +
                (std::isnan(values[i]) ? std::string("nan") : number(values[i]));
        ++i;
      });
      return line;
    }
  }
  return {};
}

}  // namespace director::server
