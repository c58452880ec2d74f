// SPDX-License-Identifier: MIT
/// @file
/// @brief The MAT export read back by an independent reader (SciPy's loadmat, python3-scipy):
///        one struct per recorded part with its values, channel names and units, the time base,
///        the header, NaN where a record did not carry a part, and bad input refused.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/bms/values.hpp"
#include "core/body/layout.hpp"
#include "server/mat_export.hpp"
#include "server/recording_file.hpp"
#include "tests/core/bms/synthetic.hpp"
#include "tests/support/temp_file.hpp"

namespace director::server {
namespace {

namespace fs = std::filesystem;
using bms::testing::expectedValues;

bytes::Bytes calibration(body::PartMask mask) {
  bms::Calibration c;
  c.config = {mask, 100'000, bms::Mode::Stream};
  c.limits = bms::calibrationLimits(bms::testing::testInfo().ranges, mask);
  return bms::encode(c);
}

bms::DataRecord data(std::uint32_t n, body::PartMask mask, body::PartMask stale = 0) {
  bms::DataRecord d;
  d.frameSequence = n;
  d.recordSequence = n;
  d.mask = mask;
  d.stale = stale;
  d.modelUpdatedAt = Instant{std::chrono::milliseconds(10 * n)};
  d.sentAt = d.modelUpdatedAt;
  d.values = expectedValues(n, mask);
  return d;
}

nlohmann::json readWithScipy(const fs::path& mat) {
  const std::string command = std::string(DIRECTOR_PYTHON3) + " " + DIRECTOR_SOURCE_DIR +
                              "/tests/server/read_mat.py " + mat.string();
  FILE* pipe = ::popen(command.c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  std::string text;
  char buf[4096];
  for (std::size_t n; pipe && (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) text.append(buf, n);
  const int rc = pipe ? ::pclose(pipe) : -1;
  EXPECT_EQ(rc, 0) << command;
  return nlohmann::json::parse(text, nullptr, false);
}

TEST(MatExport, ScipyReadsEveryPartWithNamesUnitsAndValues) {
  const fs::path rec = testing::tempFile("mat", "session.bodydata");
  const fs::path mat = testing::tempFile("mat", "session.mat");
  {
    Status status;
    auto w = RecordingWriter::create(rec, {{"rig", "thesis"}, {"subject", "ada"}, {"created-by", "t"}},
                                     status);
    ASSERT_TRUE(status) << status.toString();
    const body::PartMask both = body::kMaskRA | body::kMaskEYE;
    ASSERT_TRUE(w->append(Instant{}, calibration(both)));
    for (std::uint32_t n = 1; n <= 3; ++n)
      ASSERT_TRUE(w->append(Instant{}, bms::encode(data(n, both, n == 2 ? body::kMaskEYE : 0))));
    // The client narrows to the arm: the eye is absent (NaN) from here on.
    ASSERT_TRUE(w->append(Instant{}, calibration(body::kMaskRA)));
    ASSERT_TRUE(w->append(Instant{}, bms::encode(data(4, body::kMaskRA))));
    ASSERT_TRUE(w->close());
  }
  MatExportSummary summary;
  const Status s = exportMat(rec, mat, bms::Level::Raw, &summary);
  ASSERT_TRUE(s) << s.toString();
  EXPECT_EQ(summary.rows, 4u);

  const nlohmann::json got = readWithScipy(mat);
  ASSERT_FALSE(got.is_discarded());
  EXPECT_NE(got["header"].get<std::string>().find("MATLAB 5.0 MAT-file"), std::string::npos);
  EXPECT_EQ(got["variables"], nlohmann::json({"EYE", "RA", "info", "time"}));
  EXPECT_EQ(got["time"]["shape"], nlohmann::json({4, 1}));
  ASSERT_EQ(got["time"]["values"].size(), 4u);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(got["time"]["values"][i].get<double>(), 0.01 * i, 1e-12) << i;

  const auto& ra = got["parts"]["RA"];
  const std::size_t k = body::fieldCount(body::kMaskRA);
  EXPECT_EQ(ra["fields"], nlohmann::json({"values", "names", "units", "stale"}));
  EXPECT_EQ(ra["shape"], nlohmann::json({4, static_cast<int>(k)}));
  EXPECT_EQ(ra["dtype"], "float64");
  ASSERT_EQ(ra["names"].size(), k);
  std::size_t i = 0;
  bms::forEachField(body::kMaskRA, [&](body::Part part, const body::Field& f) {
    EXPECT_EQ(ra["names"][i].get<std::string>(), body::fieldName(part, f));
    const std::string unit = ra["units"][i].get<std::string>();
    EXPECT_EQ(unit, f.kind == body::FieldKind::Position ? "cm"
                    : f.kind == body::FieldKind::Angle    ? "deg"
                                                          : "1")
        << body::fieldName(part, f);
    ++i;
  });
  for (std::uint32_t n = 1; n <= 4; ++n) {
    const auto want = bms::dequantizeValues(body::kMaskRA, expectedValues(n, body::kMaskRA));
    for (std::size_t j = 0; j < k; ++j)
      EXPECT_DOUBLE_EQ(ra["values"][n - 1][j].get<double>(), want[j]) << n << " " << j;
  }
  const auto& eye = got["parts"]["EYE"];
  EXPECT_EQ(eye["names"][3], body::fieldName(body::Part::Eye, body::partLayout(body::Part::Eye)[3]));
  EXPECT_EQ(eye["units"][3], "deg");
  EXPECT_TRUE(eye["values"][3][0].is_null());  // not carried by the last record: NaN
  EXPECT_EQ(eye["stale"], nlohmann::json({0.0, 1.0, 0.0, 0.0}));
  EXPECT_EQ(got["info"]["rig"], "thesis");
  EXPECT_EQ(got["info"]["subject"], "ada");
  EXPECT_EQ(got["info"]["created_by"], "t");
  EXPECT_EQ(got["info"]["level"], "raw");

  // Velocity: per-second units.
  ASSERT_TRUE(exportMat(rec, mat, bms::Level::Velocity, &summary));
  const nlohmann::json v = readWithScipy(mat);
  EXPECT_EQ(v["parts"]["RA"]["units"][0], "cm/s");
  EXPECT_EQ(v["info"]["level"], "velocity");
}

TEST(MatExport, RefusesWhatIsNotARecording) {
  const fs::path bad = testing::tempFile("mat", "not.bodydata");
  std::ofstream(bad) << "time,value\n0,1\n";
  MatExportSummary summary;
  const Status s = exportMat(bad, testing::tempFile("mat", "x.mat"), bms::Level::Raw, &summary);
  EXPECT_EQ(s.code(), Errc::InvalidArgument);
  EXPECT_NE(s.reason().find("DIRECTOR-BODYDATA"), std::string::npos) << s.reason();
}

}  // namespace
}  // namespace director::server
