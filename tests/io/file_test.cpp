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

TEST(ReadFile, ADirectoryOrAMissingFileNamesThePathAndTheReason) {
  const fs::path dir = director::testing::tempFile("file", "a-directory");
  fs::create_directories(dir);
  Status status;
  EXPECT_TRUE(readFile(dir, status, 100).empty());
  EXPECT_EQ(status.code(), Errc::InvalidArgument);
  EXPECT_EQ(status.reason(), dir.string() + " is a directory, not a file");
  EXPECT_LT(openForReading(dir, "recording", status), 0);
  EXPECT_EQ(status.reason(), "recording " + dir.string() + " is a directory, not a file");
  const fs::path missing = dir / "missing.yaml";
  (void)readTextFile(missing, status);
  EXPECT_EQ(status.code(), Errc::IoError);
  EXPECT_EQ(status.reason(), "cannot open " + missing.string() + ": No such file or directory");
}

TEST(ReadFile, AFileOverItsLimitIsRefusedAndAnEndlessOneIsReadOnlyToIt) {
  const fs::path path = director::testing::tempFile("file", "limit.txt");
  ASSERT_TRUE(writeTextFileAtomic(path, std::string(1000, 'x')));
  Status status;
  EXPECT_EQ(readFile(path, status, 1000).size(), 1000u);
  EXPECT_TRUE(status);
  EXPECT_TRUE(readFile(path, status, 999).empty());
  EXPECT_EQ(status.reason(),
            path.string() + " is 1000 bytes: larger than the 999 bytes this file may have");
  EXPECT_TRUE(readFile("/dev/zero", status, 1 << 20).empty());
  EXPECT_EQ(status.reason(), "/dev/zero holds more than the 1 MiB this file may have");
  fs::remove(path);
}

}  // namespace
}  // namespace director::io
