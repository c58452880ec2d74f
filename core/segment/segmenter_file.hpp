// SPDX-License-Identifier: MIT
/// @file
/// @brief Segmenter files (docs/segmenter-file.md): a SegmenterConfig as
///        YAML text — the attention model, threshold, low-pass cut-off,
///        m·d² weights, masses, velocity span and segment lengths — as the
///        analyzer saves it and `director direct --segmenter`, scenarios'
///        `segmenter:` and `director live --segmenter` read it.
///
/// Pure text in and out (no file is opened here). Errors name the file,
/// the line, the column and the field: "tuned.yaml: line 4, column 12:
/// threshold: expected a number in [1e-09, 1e+09]". formatSegmenterFile()
/// writes every field, numbers in their shortest exact form, so
/// parse(format(c)) == c field for field.
#pragma once

#include <string>
#include <string_view>

#include "core/segment/segmenter.hpp"
#include "core/status.hpp"

namespace director::segment {

/// The format version the `segmenter:` key carries.
inline constexpr int kSegmenterFileVersion = 1;

/// Parses a segmenter file. Fields it leaves out keep the value `*out`
/// had (start from SegmenterConfig{} for the thesis's defaults); a bad
/// field leaves *out unchanged and returns InvalidArgument with the reason.
[[nodiscard]] Status parseSegmenterFile(std::string_view text, std::string_view fileName,
                                        SegmenterConfig* out);

/// The file for `config`: every field, with a comment header. `note`, if
/// not empty, becomes a comment line (e.g. where the settings came from).
[[nodiscard]] std::string formatSegmenterFile(const SegmenterConfig& config,
                                              std::string_view note = {});

/// A duration as the file writes it: seconds as count / 1e9, exact for
/// every whole number of milliseconds (toSeconds multiplies by 1e-9).
[[nodiscard]] double fileSeconds(Duration d);

/// True when every field of a and b is equal (threshold and minimum
/// length compared as given, unset ≠ set).
[[nodiscard]] bool sameSettings(const SegmenterConfig& a, const SegmenterConfig& b);

}  // namespace director::segment
