// SPDX-License-Identifier: MIT
/// @file
/// @brief Every record layout against the golden bytes of docs/bms-protocol.md and
///        docs/bodydata-format.md: encode gives the document's bytes, decoding the document's
///        bytes (whole, and at every chunk size) gives the message back.
#include <gtest/gtest.h>

#include <cmath>

#include "core/bms/recording.hpp"
#include "core/bms/values.hpp"
#include "core/bms/wire.hpp"
#include "tests/core/bms/doc_vectors.hpp"
#include "tests/core/bms/synthetic.hpp"

namespace director::bms {
namespace {

using body::kMaskEYE;
using body::kMaskTOR;

constexpr Instant at(std::int64_t ns) {
  return Instant{Duration{ns}};
}
using testing::kMidnight;

const std::map<std::string, bytes::Bytes>& protocolVectors() {
  static const auto v = testing::docVectors("bms-protocol.md");
  return v;
}

Welcome welcomeVector() {
  Welcome w;
  w.sessionId = 1;
  w.maxRateMilliHz = 200'000;
  w.modelRateMilliHz = 100'000;
  w.available = body::kMaskAll;
  w.midnightAt = kMidnight;
  w.rig = "thesis";
  w.subject = "ab";
  return w;
}

Ranges eyeRanges() {
  Ranges r;
  r.setAllPositions({-91.44, 91.44});
  r.angleDeg[body::index(body::Dof::EyeElevation)] = {-40.0, 30.05};
  r.angleDeg[body::index(body::Dof::EyeAzimuth)] = {-60.0, 60.0};
  return r;
}

Calibration calibrationVector() {
  Calibration c;
  c.configSequence = 1;
  c.config = {kMaskEYE, 0, Mode::Polled};
  c.limits = calibrationLimits(eyeRanges(), kMaskEYE);
  return c;
}

DataRecord dataEyeVector() {
  body::BodyFrame frame;
  frame.sequence = 42;
  frame.updatedAt = at(1'234'567'891);
  frame.position(body::Point::EyeCenter) = {12.34, -5.25, 150.0};
  frame.angle(body::Dof::EyeElevation) = 2.5;
  frame.angle(body::Dof::EyeAzimuth) = std::nan("");
  DataRecord d;
  d.timestamp = timestampOf(frame.updatedAt, kMidnight);
  d.frameSequence = 42;
  d.recordSequence = 7;
  d.mask = kMaskEYE;
  d.cause = Cause::Poll;
  d.modelUpdatedAt = frame.updatedAt;
  d.sentAt = at(1'235'000'000);
  quantizeFrame(frame, kMaskEYE, d.values);
  return d;
}

DataRecord dataTorVector() {
  body::BodyFrame frame;
  frame.sequence = 142;
  frame.updatedAt = at(2'000'000'000);
  frame.position(body::Point::TorsoCenter) = {5000.0, -4000.0, 3276.7};
  frame.torsoEulerDeg = {1.25, -0.75, 180.0};
  frame.axes[body::index(body::Segment::Torso)].normal = {1.0, 0.0, -0.00012};
  frame.axes[body::index(body::Segment::Torso)].approach = {0.0, 0.70710678, 0.70710678};
  DataRecord d;
  d.timestamp = timestampOf(frame.updatedAt, kMidnight);
  d.frameSequence = 142;
  d.recordSequence = 8;
  d.mask = kMaskTOR;
  d.stale = kMaskTOR;
  d.cause = Cause::Stream;
  d.modelUpdatedAt = frame.updatedAt;
  d.sentAt = at(2'000'250'000);
  quantizeFrame(frame, kMaskTOR, d.values);
  return d;
}

const std::vector<std::pair<std::string, ClientMessage>>& clientCases() {
  static const std::vector<std::pair<std::string, ClientMessage>> cases = {
      {"hello_stream",
       Hello{1, {body::kMaskLA | body::kMaskRA | body::kMaskTOR, 50'000, Mode::Stream}}},
      {"hello_polled", Hello{1, {kMaskEYE, 0, Mode::Polled}}},
      {"configure", Configure{{kMaskEYE | body::kMaskHED, 100'000, Mode::Stream}}},
      {"poll", Poll{}},
  };
  return cases;
}

const std::vector<std::pair<std::string, ServerMessage>>& serverCases() {
  static const std::vector<std::pair<std::string, ServerMessage>> cases = {
      {"welcome", welcomeVector()},
      {"calibration_eye", calibrationVector()},
      {"data_eye", dataEyeVector()},
      {"data_tor", dataTorVector()},
      {"error_rate", ErrorMessage{ErrorCode::OutOfRange,
                                  "rate 500.000 Hz is above this server's maximum of 200.000 Hz"}},
  };
  return cases;
}

/// Decodes `bytes` fed in chunks of `chunk` bytes; expects exactly one message.
template <typename Message>
Message decodeInChunks(const bytes::Bytes& data, std::size_t chunk) {
  Decoder<Message> decoder;
  std::vector<Message> got;
  Message m;
  for (std::size_t i = 0; i < data.size(); i += chunk) {
    decoder.feed(bytes::ByteSpan(data).subspan(i, std::min(chunk, data.size() - i)));
    typename Decoder<Message>::Step step;
    while ((step = decoder.next(m)) == Decoder<Message>::Step::Message) got.push_back(m);
    EXPECT_NE(step, Decoder<Message>::Step::Error) << decoder.error()->reason;
  }
  EXPECT_EQ(got.size(), 1U) << "chunk " << chunk;
  EXPECT_EQ(decoder.buffered(), 0U);
  return got.empty() ? Message{} : got.front();
}

TEST(WireVectors, TheDocumentHasEveryVector) {
  for (const auto& [name, m] : clientCases()) EXPECT_TRUE(protocolVectors().count(name)) << name;
  for (const auto& [name, m] : serverCases()) EXPECT_TRUE(protocolVectors().count(name)) << name;
  EXPECT_EQ(protocolVectors().size(), clientCases().size() + serverCases().size());
}

TEST(WireVectors, ClientMessagesEncodeToTheDocumentsBytes) {
  for (const auto& [name, message] : clientCases()) {
    EXPECT_EQ(bytes::toHex(encode(message)), bytes::toHex(protocolVectors().at(name))) << name;
  }
}

TEST(WireVectors, ServerMessagesEncodeToTheDocumentsBytes) {
  for (const auto& [name, message] : serverCases()) {
    EXPECT_EQ(bytes::toHex(encode(message)), bytes::toHex(protocolVectors().at(name))) << name;
  }
}

TEST(WireVectors, ClientMessagesDecodeAtEveryChunkSize) {
  for (const auto& [name, message] : clientCases()) {
    const auto& data = protocolVectors().at(name);
    for (std::size_t chunk = 1; chunk <= data.size(); ++chunk) {
      EXPECT_EQ(decodeInChunks<ClientMessage>(data, chunk), message) << name << " chunk " << chunk;
    }
    EXPECT_EQ(std::get<ClientMessage>(decodeClientMessage(data)), message) << name;
  }
}

TEST(WireVectors, ServerMessagesDecodeAtEveryChunkSize) {
  for (const auto& [name, message] : serverCases()) {
    const auto& data = protocolVectors().at(name);
    for (std::size_t chunk = 1; chunk <= data.size(); ++chunk) {
      EXPECT_EQ(decodeInChunks<ServerMessage>(data, chunk), message) << name << " chunk " << chunk;
    }
    EXPECT_EQ(std::get<ServerMessage>(decodeServerMessage(data)), message) << name;
  }
}

TEST(WireVectors, AllVectorsBackToBackDecodeInOrder) {
  bytes::Bytes stream;
  for (const auto& [name, m] : serverCases()) {
    const auto& v = protocolVectors().at(name);
    stream.insert(stream.end(), v.begin(), v.end());
  }
  for (std::size_t chunk : {1U, 3U, 7U, 64U, 1000U}) {
    ClientSideDecoder decoder;
    std::vector<ServerMessage> got;
    ServerMessage m;
    for (std::size_t i = 0; i < stream.size(); i += chunk) {
      decoder.feed(bytes::ByteSpan(stream).subspan(i, std::min(chunk, stream.size() - i)));
      while (decoder.next(m) == ClientSideDecoder::Step::Message) got.push_back(m);
    }
    ASSERT_EQ(got.size(), serverCases().size());
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], serverCases()[i].second);
    EXPECT_EQ(decoder.bytesConsumed(), stream.size());
  }
}

TEST(WireVectors, TheDocumentedValuesAreWhatTheVectorsHold) {
  // § 4.3: the integers the prose names, and what they decode to.
  const auto eye = dataEyeVector();
  EXPECT_EQ(eye.timestamp, 3'600'123U);
  EXPECT_EQ(formatTimeOfDay(eye.timestamp), "10:00:01.23");
  EXPECT_EQ(eye.values, (std::vector<std::int16_t>{123, -53, 1500, 25, kNotANumber}));
  const auto tor = dataTorVector();
  EXPECT_EQ(tor.values, (std::vector<std::int16_t>{32767, -32767, 32767, 13, -8, 1800, 10000, 0, -1,
                                                   0, 7071, 7071}));
  const auto cal = calibrationVector();
  EXPECT_EQ(cal.limits,
            (std::vector<Limit>{{-915, 915}, {-915, 915}, {-915, 915}, {-400, 301}, {-600, 600}}));
}

TEST(WireVectors, RecordingVectorIsTheHeaderThenTheProtocolsMessages) {
  const auto v = testing::docVectors("bodydata-format.md");
  ASSERT_EQ(v.count("recording"), 1U);
  framing::TextHeader header{{"source", "127.0.0.1:7000"},
                             {"rig", "thesis"},
                             {"subject", "ab"},
                             {"midnight-at", "-36000000000000"},
                             {"created-by", "director record"}};
  bytes::Bytes file = encodeRecordingStart(header);
  appendEntry(file, at(1'200'000'000), protocolVectors().at("calibration_eye"));
  appendEntry(file, at(1'235'100'000), protocolVectors().at("data_eye"));
  EXPECT_EQ(bytes::toHex(file), bytes::toHex(v.at("recording")));

  RecordingDecoder decoder;
  decoder.feed(v.at("recording"));
  decoder.finish();
  RecordingEntry e;
  ASSERT_EQ(decoder.next(e), RecordingDecoder::Step::Entry);
  EXPECT_EQ(*decoder.header(), header);
  EXPECT_EQ(e.receivedAt, at(1'200'000'000));
  EXPECT_EQ(std::get<Calibration>(e.message), calibrationVector());
  ASSERT_EQ(decoder.next(e), RecordingDecoder::Step::Entry);
  EXPECT_EQ(std::get<DataRecord>(e.message), dataEyeVector());
  EXPECT_EQ(decoder.next(e), RecordingDecoder::Step::End);
  EXPECT_FALSE(decoder.problem());
}

}  // namespace
}  // namespace director::bms
