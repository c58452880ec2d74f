// SPDX-License-Identifier: MIT
/// @file
/// @brief Recordings on disk: the writer's output reads back; a file cut at every byte of its last
///        record, and a recorder process killed with SIGKILL mid-run, leave every complete record
///        readable and the end reported.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <filesystem>

#include "core/bms/values.hpp"
#include "server/recording_file.hpp"
#include "tests/core/bms/synthetic.hpp"
#include "tests/server/recording_support.hpp"
#include "tests/support/temp_file.hpp"

namespace director::server {
namespace {

namespace fs = std::filesystem;
using bms::testing::expectedValues;
using bms::testing::syntheticFrame;

using testing::calibrationMessage;
using testing::dataMessage;
using testing::kRecordingMask;

std::vector<std::uintmax_t> writeRecordingWithOffsets(const fs::path& path, std::uint32_t records) {
  return testing::writeTestRecording(path, records);
}

struct Read {
  std::vector<bms::RecordingEntry> entries;
  std::optional<std::string> problem;
  bool torn = false;
  bool damaged = false;
};

Read readRecording(const fs::path& path) {
  Status status;
  auto reader = RecordingReader::open(path, status);
  EXPECT_TRUE(status) << status.toString();
  Read r;
  if (!reader) return r;
  EXPECT_EQ(reader->header().at("rig"), "thesis");
  bms::RecordingEntry e;
  while (reader->next(e)) r.entries.push_back(e);
  r.problem = reader->problem();
  r.torn = reader->tornTail();
  r.damaged = reader->damaged();
  return r;
}

void expectRecords(const Read& r, std::size_t dataRecords) {
  ASSERT_EQ(r.entries.size(), dataRecords + 1);
  EXPECT_EQ(bms::encode(r.entries[0].message), calibrationMessage());
  for (std::size_t i = 1; i < r.entries.size(); ++i) {
    EXPECT_EQ(bms::encode(r.entries[i].message), dataMessage(static_cast<std::uint32_t>(i))) << i;
  }
}

TEST(RecordingFile, WhatIsWrittenReadsBack) {
  const fs::path path = testing::tempFile("recording", "round-trip.bodydata");
  writeRecordingWithOffsets(path, 500);  // larger than one read chunk
  const Read r = readRecording(path);
  expectRecords(r, 500);
  EXPECT_FALSE(r.problem);
  fs::remove(path);
}

TEST(RecordingFile, CutAtEveryByteOfTheLastRecordLosesOnlyThatRecord) {
  const fs::path whole = testing::tempFile("recording", "whole.bodydata");
  const auto ends = writeRecordingWithOffsets(whole, 6);
  const fs::path cut = testing::tempFile("recording", "cut.bodydata");
  for (std::uintmax_t size = ends[ends.size() - 2]; size <= ends.back(); ++size) {
    fs::copy_file(whole, cut, fs::copy_options::overwrite_existing);
    fs::resize_file(cut, size);
    const Read r = readRecording(cut);
    const bool complete = size == ends.back();
    expectRecords(r, complete ? 6 : 5);
    EXPECT_FALSE(r.damaged) << size;
    EXPECT_EQ(r.torn, !complete && size != ends[ends.size() - 2]) << size;
    if (r.torn) {
      EXPECT_NE(r.problem->find("torn tail"), std::string::npos) << *r.problem;
    }
  }
  fs::remove(whole);
  fs::remove(cut);
}

TEST(RecordingFile, NotARecordingIsRefusedWithAReason) {
  const fs::path path = testing::tempFile("recording", "not.bodydata");
  {
    Status status;
    ASSERT_TRUE(RecordingWriter::create(path, {}, status));
  }
  fs::resize_file(path, 5);
  Status status;
  EXPECT_FALSE(RecordingReader::open(path, status));
  EXPECT_EQ(status.code(), Errc::InvalidArgument);
  EXPECT_FALSE(RecordingReader::open(testing::tempFile("recording", "missing.bodydata"), status));
  EXPECT_EQ(status.code(), Errc::IoError);
  EXPECT_FALSE(RecordingWriter::create("/nonexistent-dir/x.bodydata", {}, status));
  EXPECT_EQ(status.code(), Errc::IoError);
  fs::remove(path);
}

TEST(RecordingFile, ARecorderKilledWithSigkillLeavesEveryCompleteRecord) {
  const fs::path path = testing::tempFile("recording", "killed.bodydata");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The recorder: writes records as fast as it can until killed, telling
    // the parent once 200 are on disk.
    ::close(ready[0]);
    Status status;
    auto writer = RecordingWriter::create(path, {{"rig", "thesis"}}, status);
    if (!writer || !writer->append(Instant{}, calibrationMessage())) ::_exit(2);
    for (std::uint32_t n = 1;; ++n) {
      if (!writer->append(Instant{std::chrono::milliseconds(10 * n + 1)}, dataMessage(n)))
        ::_exit(3);
      if (n == 200) {
        const char byte = 1;
        if (::write(ready[1], &byte, 1) != 1) ::_exit(4);
      }
    }
  }
  ::close(ready[1]);
  char byte = 0;
  ssize_t got;
  do {
    got = ::read(ready[0], &byte, 1);  // blocks until the child has written 200 records
  } while (got < 0 && errno == EINTR);
  ::close(ready[0]);
  ASSERT_EQ(got, 1) << "the recorder died before writing 200 records";
  ASSERT_EQ(::kill(child, SIGKILL), 0);  // mid-run: wherever it is
  int wstatus = 0;
  ASSERT_EQ(::waitpid(child, &wstatus, 0), child);
  ASSERT_TRUE(WIFSIGNALED(wstatus));
  EXPECT_EQ(WTERMSIG(wstatus), SIGKILL);

  const Read r = readRecording(path);
  ASSERT_GE(r.entries.size(), 201U);
  expectRecords(r, r.entries.size() - 1);  // every entry read is intact and in order
  EXPECT_FALSE(r.damaged) << r.problem.value_or("");
  fs::remove(path);
}

}  // namespace
}  // namespace director::server
