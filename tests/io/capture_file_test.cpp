// SPDX-License-Identifier: MIT
/// @file
/// @brief Tests of io/capture_file.hpp: Byte captures on disk.
#include "io/capture_file.hpp"

#include <unistd.h>

#include <gtest/gtest.h>

#include "io/file.hpp"

namespace director::io {
namespace {
namespace fs = std::filesystem;

class CaptureFileTest : public ::testing::Test {
 protected:
  void TearDown() override { fs::remove(path); }
  fs::path path =
      fs::temp_directory_path() / ("director-capture-" + std::to_string(::getpid()) + ".cap");
};

capture::Event bytesEvent(std::int64_t ns, link::Direction d, bytes::Bytes data) {
  return {Instant{Duration{ns}}, capture::EventKind::Bytes, d, std::move(data)};
}

TEST_F(CaptureFileTest, RoundTripsHeaderAndEvents) {
  const capture::Header header{{"device", "flock"}, {"link", "pty:/tmp/fob0"}};
  std::vector<capture::Event> events{
      bytesEvent(1000, link::Direction::HostToDevice, {0x4F, 0x01}),
      {Instant{Duration{1500}}, capture::EventKind::ModemControl, link::Direction::HostToDevice,
       bytes::Bytes{'R', 'T', 'S', '=', '0'}},
      bytesEvent(2000, link::Direction::DeviceToHost, {0x03, 0x43, 0xFF}),
      {Instant{Duration{9000}}, capture::EventKind::Hangup, link::Direction::DeviceToHost,
       bytes::Bytes{'b', 'y', 'e'}},
  };
  Status status;
  auto sink = CaptureFileSink::create(path, header, status);
  ASSERT_TRUE(status) << status.toString();
  for (const auto& e : events) sink->record(e);
  EXPECT_EQ(sink->eventsWritten(), events.size());
  // Readable while the writer is still open: every event is already on disk.
  auto whileOpen = readCaptureFile(path, status);
  ASSERT_TRUE(whileOpen) << status.toString();
  EXPECT_EQ(whileOpen->events, events);
  ASSERT_TRUE(sink->close());

  auto capture = readCaptureFile(path, status);
  ASSERT_TRUE(capture) << status.toString();
  EXPECT_EQ(capture->header, header);
  EXPECT_EQ(capture->events, events);
  EXPECT_FALSE(capture->problem);
}

TEST_F(CaptureFileTest, TornTailKeepsEveryCompleteEvent) {
  Status status;
  {
    auto sink = CaptureFileSink::create(path, {{"device", "glove"}}, status);
    ASSERT_TRUE(status);
    for (int i = 0; i < 5; ++i)
      sink->record(
          bytesEvent(i * 100, link::Direction::DeviceToHost, {static_cast<std::uint8_t>(i)}));
  }
  // A writer killed mid-frame: the last frame is cut short.
  const auto size = fs::file_size(path);
  fs::resize_file(path, size - 3);
  auto capture = readCaptureFile(path, status);
  ASSERT_TRUE(capture) << status.toString();
  ASSERT_EQ(capture->events.size(), 4u);
  EXPECT_EQ(capture->events[3].data, bytes::Bytes{3});
  ASSERT_TRUE(capture->problem);
}

TEST_F(CaptureFileTest, ErrorsAreValues) {
  Status status;
  EXPECT_FALSE(CaptureFileSink::create("/nonexistent-dir/x.cap", {}, status));
  EXPECT_EQ(status.code(), Errc::IoError);
  EXPECT_FALSE(readCaptureFile("/nonexistent-dir/x.cap", status));
  EXPECT_EQ(status.code(), Errc::IoError);
  ASSERT_TRUE(writeTextFileAtomic(path, "not a capture\n"));
  EXPECT_FALSE(readCaptureFile(path, status));
  EXPECT_EQ(status.code(), Errc::InvalidArgument);
  EXPECT_NE(status.reason().find("DIRECTOR-CAPTURE"), std::string::npos);
}

}  // namespace
}  // namespace director::io
