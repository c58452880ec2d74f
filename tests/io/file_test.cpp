// SPDX-License-Identifier: MIT
/// @file
/// @brief io::AppendOnlyFile: the writer under byte captures and body-data recordings.
#include "io/file.hpp"

#include <gtest/gtest.h>

#include "tests/support/temp_file.hpp"

namespace director::io {
namespace {
namespace fs = std::filesystem;

bytes::Bytes text(std::string_view s) {
  return {s.begin(), s.end()};
}

class AppendOnlyFileTest : public ::testing::Test {
 protected:
  void TearDown() override { fs::remove(path); }
  fs::path path = director::testing::tempFile("append", "frames.bin");
};

TEST_F(AppendOnlyFileTest, HeaderThenEachFrameInOrderAndReadableWhileOpen) {
  Status status;
  auto file = AppendOnlyFile::create(path, "recording", text("HEAD\n"), status);
  ASSERT_TRUE(file) << status.toString();
  EXPECT_TRUE(file->append(text("one;")));
  EXPECT_TRUE(file->append(text("two;")));
  EXPECT_EQ(file->framesWritten(), 2U);
  // No user-space buffer: what was appended is in the file before close.
  EXPECT_EQ(readTextFile(path, status), "HEAD\none;two;");
  EXPECT_TRUE(file->sync());
  EXPECT_TRUE(file->close());
  EXPECT_EQ(readTextFile(path, status), "HEAD\none;two;");
}

TEST_F(AppendOnlyFileTest, CreateTruncatesAnOldFile) {
  ASSERT_TRUE(writeTextFileAtomic(path, "an older and longer file"));
  Status status;
  auto file = AppendOnlyFile::create(path, "capture", text("H"), status);
  ASSERT_TRUE(file);
  ASSERT_TRUE(file->close());
  EXPECT_EQ(readTextFile(path, status), "H");
}

TEST_F(AppendOnlyFileTest, AfterCloseFramesAreRefusedAndCountedLost) {
  Status status;
  auto file = AppendOnlyFile::create(path, "capture", text("H"), status);
  ASSERT_TRUE(file);
  ASSERT_TRUE(file->close());
  const Status late = file->append(text("late"));
  EXPECT_EQ(late.code(), Errc::Closed);
  EXPECT_NE(late.reason().find("capture"), std::string::npos) << late.reason();
  EXPECT_EQ(file->framesLost(), 1U);
  EXPECT_EQ(readTextFile(path, status), "H");
}

TEST(AppendOnlyFile, CreateFailureNamesTheFileAndWhatItIs) {
  Status status;
  EXPECT_FALSE(AppendOnlyFile::create("/nonexistent-dir/x.bin", "recording", {}, status));
  EXPECT_EQ(status.code(), Errc::IoError);
  EXPECT_NE(status.reason().find("cannot create recording /nonexistent-dir/x.bin"),
            std::string::npos)
      << status.reason();
}

// /dev/full accepts open and refuses every write with ENOSPC: a disk that
// fills up mid-recording.
TEST(AppendOnlyFile, AFailedWriteIsKeptAndEveryLaterFrameIsLost) {
  Status status;
  EXPECT_FALSE(AppendOnlyFile::create("/dev/full", "capture", text("H"), status));
  EXPECT_NE(status.reason().find("cannot write capture /dev/full"), std::string::npos)
      << status.reason();

  auto file = AppendOnlyFile::create("/dev/full", "capture", {}, status);
  ASSERT_TRUE(file) << status.toString();
  const Status first = file->append(text("frame"));
  EXPECT_EQ(first.code(), Errc::IoError);
  EXPECT_NE(first.reason().find("No space left"), std::string::npos) << first.reason();
  EXPECT_EQ(file->append(text("next")).reason(), first.reason());
  EXPECT_EQ(file->framesWritten(), 0U);
  EXPECT_EQ(file->framesLost(), 2U);
  EXPECT_EQ(file->close().reason(), first.reason());
}

}  // namespace
}  // namespace director::io
