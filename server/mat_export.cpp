// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements mat_export.hpp: a body-data recording as a MATLAB v5 MAT file.
#include "server/mat_export.hpp"

#include <matio.h>

#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <memory>
#include <set>
#include <vector>

#include "core/bms/values.hpp"
#include "core/body/layout.hpp"
#include "server/recording_file.hpp"

namespace director::server {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct VarDeleter {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using Var = std::unique_ptr<matvar_t, VarDeleter>;

struct FileCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};

// One part's columns while reading: values row by row.
struct PartColumns {
  std::vector<body::Field> fields;
  std::vector<std::vector<double>> rows;  ///< one per DATA record (empty: not carried)
  std::vector<double> stale;
};

std::string unitOf(const body::Field& field, bms::Level level) {
  std::string unit;
  switch (field.kind) {
    case body::FieldKind::Position:
      unit = "cm";
      break;
    case body::FieldKind::Angle:
    case body::FieldKind::TorsoEuler:
      unit = "deg";
      break;
    case body::FieldKind::Normal:
    case body::FieldKind::Approach:
      unit = "1";
      break;
  }
  if (level == bms::Level::Velocity) unit += "/s";
  if (level == bms::Level::Acceleration) unit += "/s^2";
  return unit;
}

// A MATLAB name: letters, digits and _, starting with a letter, 63 at most.
std::string matlabName(const std::string& key) {
  std::string name;
  for (char c : key) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) name = "h_" + name;
  return name.substr(0, 63);
}

Var charVar(const char* name, const std::string& text) {
  std::size_t dims[2] = {1, text.size()};
  return Var(Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UTF8, 2, dims,
                           const_cast<char*>(text.data()), 0));
}

Var doubleVar(const char* name, std::size_t rows, std::size_t cols, std::vector<double>& data) {
  std::size_t dims[2] = {rows, cols};
  return Var(Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, data.data(), 0));
}

Var cellOfStrings(const char* name, const std::vector<std::string>& items) {
  std::size_t dims[2] = {1, items.size()};
  Var cell(Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0));
  for (std::size_t i = 0; i < items.size(); ++i) {
    Mat_VarSetCell(cell.get(), static_cast<int>(i), charVar(nullptr, items[i]).release());
  }
  return cell;
}

Var structVar(const char* name, const std::vector<std::pair<std::string, Var>>& fields) {
  std::vector<const char*> names;
  for (const auto& [n, v] : fields) names.push_back(n.c_str());
  std::size_t dims[2] = {1, 1};
  return Var(Mat_VarCreateStruct(name, 2, dims, names.data(),
                                 static_cast<unsigned>(names.size())));
}

Status writeVar(mat_t* mat, matvar_t* var, const std::filesystem::path& out) {
  if (var == nullptr || Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE) != 0)
    return {Errc::IoError, "cannot write a variable to " + out.string()};
  return Status::ok();
}

}  // namespace

Status exportMat(const std::filesystem::path& recording, const std::filesystem::path& out,
                 bms::Level level, MatExportSummary* summary) {
  Status status;
  auto reader = RecordingReader::open(recording, status);
  if (!reader) return status;

  std::array<PartColumns, body::kPartCount> parts;
  for (std::size_t p = 0; p < body::kPartCount; ++p) {
    const auto layout = body::partLayout(static_cast<body::Part>(p));
    parts[p].fields.assign(layout.begin(), layout.end());
  }
  std::vector<double> time;
  std::optional<Instant> first;
  body::PartMask carried = 0;
  bms::Differentiator differentiator;
  bms::RecordingEntry entry;
  while (reader->next(entry)) {
    if (std::holds_alternative<bms::Calibration>(entry.message)) {
      differentiator.reset();
      continue;
    }
    auto* d = std::get_if<bms::DataRecord>(&entry.message);
    if (d == nullptr) continue;
    const bms::BodySample s = differentiator.make(std::move(*d), entry.receivedAt);
    const auto& values = s.values(level);
    if (!first) first = s.record.modelUpdatedAt;
    time.push_back(toSeconds(s.record.modelUpdatedAt - *first));
    carried |= s.record.mask;
    std::size_t i = 0;
    for (std::size_t p = 0; p < body::kPartCount; ++p) {
      PartColumns& c = parts[p];
      const body::PartMask bit = body::maskOf(static_cast<body::Part>(p));
      std::vector<double> row;
      if ((s.record.mask & bit) != 0) {
        row.reserve(c.fields.size());
        for (std::size_t k = 0; k < c.fields.size(); ++k, ++i)
          row.push_back(i < values.size() ? values[i] : kNaN);
      }
      c.rows.push_back(std::move(row));
      c.stale.push_back((s.record.stale & bit) != 0 ? 1.0 : 0.0);
    }
  }
  if (reader->damaged()) return {Errc::InvalidArgument, *reader->problem()};
  if (time.empty())
    return {Errc::InvalidArgument, recording.string() + ": the recording holds no body data"};

  std::unique_ptr<mat_t, FileCloser> mat(Mat_CreateVer(out.c_str(), nullptr, MAT_FT_MAT5));
  if (!mat) return {Errc::IoError, "cannot create " + out.string()};
  const std::size_t n = time.size();
  if (Status s = writeVar(mat.get(), doubleVar("time", n, 1, time).get(), out); !s) return s;

  for (std::size_t p = 0; p < body::kPartCount; ++p) {
    const auto part = static_cast<body::Part>(p);
    if ((carried & body::maskOf(part)) == 0) continue;
    PartColumns& c = parts[p];
    const std::size_t k = c.fields.size();
    std::vector<double> values(n * k, kNaN);  // column-major
    for (std::size_t r = 0; r < n; ++r) {
      if (c.rows[r].empty()) continue;
      for (std::size_t j = 0; j < k; ++j) values[j * n + r] = c.rows[r][j];
    }
    std::vector<std::string> names, units;
    for (const body::Field& f : c.fields) {
      names.push_back(body::fieldName(part, f));
      units.push_back(unitOf(f, level));
    }
    const std::string varName = bms::partList(body::maskOf(part));
    std::vector<std::pair<std::string, Var>> fields;
    fields.emplace_back("values", doubleVar(nullptr, n, k, values));
    fields.emplace_back("names", cellOfStrings(nullptr, names));
    fields.emplace_back("units", cellOfStrings(nullptr, units));
    fields.emplace_back("stale", doubleVar(nullptr, n, 1, c.stale));
    Var var = structVar(varName.c_str(), fields);
    for (auto& [name, field] : fields)
      Mat_VarSetStructFieldByName(var.get(), name.c_str(), 0, field.release());
    if (Status s = writeVar(mat.get(), var.get(), out); !s) return s;
  }

  std::vector<std::pair<std::string, Var>> info;
  std::set<std::string> taken{"level", "source"};
  for (const auto& [key, value] : reader->header()) {
    std::string name = matlabName(key);
    while (!taken.insert(name).second) name = name.substr(0, 60) + "_";
    info.emplace_back(name, charVar(nullptr, value));
  }
  info.emplace_back("level", charVar(nullptr, std::string(bms::levelName(level))));
  info.emplace_back("source", charVar(nullptr, recording.string()));
  Var infoVar = structVar("info", info);
  for (auto& [name, field] : info)
    Mat_VarSetStructFieldByName(infoVar.get(), name.c_str(), 0, field.release());
  if (Status s = writeVar(mat.get(), infoVar.get(), out); !s) return s;

  if (summary) {
    summary->rows = n;
    summary->parts = carried;
    if (reader->tornTail()) summary->tornTail = reader->problem();
  }
  return Status::ok();
}

}  // namespace director::server
