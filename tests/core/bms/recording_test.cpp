// SPDX-License-Identifier: MIT
/// @file
/// @brief Body-data recordings: every complete entry survives a writer killed at any byte of the
///        last record; damage is reported, not hidden.
#include <gtest/gtest.h>

#include "core/bms/recording.hpp"
#include "core/bms/values.hpp"

namespace director::bms {
namespace {

struct Built {
  bytes::Bytes file;
  std::vector<ServerMessage> messages;
  std::vector<std::size_t> entryEnds;  ///< file size after each entry
};

Built buildRecording(int records) {
  Built b;
  b.file = encodeRecordingStart({{"rig", "thesis"}, {"subject", "ab"}, {"source", "test"}});
  Calibration c;
  c.config = {body::kMaskEYE | body::kMaskTOR, 100'000, Mode::Stream};
  c.limits.assign(body::fieldCount(c.config.mask), Limit{-10, 10});
  b.messages.emplace_back(c);
  for (int i = 1; i <= records; ++i) {
    DataRecord d;
    d.frameSequence = static_cast<std::uint32_t>(i);
    d.recordSequence = static_cast<std::uint32_t>(i);
    d.mask = c.config.mask;
    d.modelUpdatedAt = Instant{std::chrono::milliseconds(10 * i)};
    d.values.assign(body::fieldCount(d.mask), static_cast<std::int16_t>(i));
    b.messages.emplace_back(d);
  }
  b.messages.emplace_back(ErrorMessage{ErrorCode::ShuttingDown, "end"});
  for (std::size_t i = 0; i < b.messages.size(); ++i) {
    appendEntry(b.file, Instant{std::chrono::milliseconds(10 * static_cast<int>(i) + 1)},
                encode(b.messages[i]));
    b.entryEnds.push_back(b.file.size());
  }
  return b;
}

struct ReadBack {
  std::vector<RecordingEntry> entries;
  RecordingDecoder::Step last = RecordingDecoder::Step::NeedMore;
  std::optional<std::string> problem;
  bool torn = false;
  std::optional<framing::TextHeader> header;
};

ReadBack readAll(bytes::ByteSpan data, std::size_t chunk) {
  RecordingDecoder decoder;
  ReadBack r;
  RecordingEntry e;
  for (std::size_t i = 0;; i += chunk) {
    if (i < data.size()) {
      decoder.feed(data.subspan(i, std::min(chunk, data.size() - i)));
    } else {
      decoder.finish();
    }
    while ((r.last = decoder.next(e)) == RecordingDecoder::Step::Entry) r.entries.push_back(e);
    if (r.last != RecordingDecoder::Step::NeedMore) break;
    if (i >= data.size()) {
      ADD_FAILURE() << "decoder wants more after finish()";
      break;
    }
  }
  r.problem = decoder.problem();
  r.torn = decoder.tornTail();
  r.header = decoder.header();
  return r;
}

TEST(Recording, RoundTripsAtEveryChunkSize) {
  const Built b = buildRecording(20);
  for (std::size_t chunk : {1U, 2U, 3U, 5U, 17U, 64U, 4096U}) {
    const ReadBack r = readAll(b.file, chunk);
    EXPECT_EQ(r.last, RecordingDecoder::Step::End);
    EXPECT_FALSE(r.problem) << *r.problem;
    ASSERT_EQ(r.entries.size(), b.messages.size());
    for (std::size_t i = 0; i < r.entries.size(); ++i) {
      EXPECT_EQ(r.entries[i].message, b.messages[i]);
      EXPECT_EQ(r.entries[i].receivedAt,
                Instant{std::chrono::milliseconds(10 * static_cast<int>(i) + 1)});
    }
    EXPECT_EQ(r.header->at("rig"), "thesis");
  }
}

TEST(Recording, AWriterKilledAtAnyByteOfTheLastRecordLosesOnlyThatRecord) {
  const Built b = buildRecording(5);
  const std::size_t lastStart = b.entryEnds[b.entryEnds.size() - 2];
  for (std::size_t cut = lastStart; cut <= b.file.size(); ++cut) {
    const ReadBack r = readAll(bytes::ByteSpan(b.file).first(cut), 7);
    const bool whole = cut == b.file.size();
    ASSERT_EQ(r.last, RecordingDecoder::Step::End)
        << "cut " << cut << ": " << r.problem.value_or("");
    ASSERT_EQ(r.entries.size(), b.messages.size() - (whole ? 0 : 1)) << "cut " << cut;
    for (std::size_t i = 0; i < r.entries.size(); ++i)
      EXPECT_EQ(r.entries[i].message, b.messages[i]);
    EXPECT_EQ(r.torn, !whole && cut != lastStart) << "cut " << cut;
    if (r.torn) {
      EXPECT_NE(r.problem->find("torn tail"), std::string::npos) << *r.problem;
    }
  }
}

TEST(Recording, EveryTruncationYieldsEveryCompleteEntry) {
  const Built b = buildRecording(3);
  const std::size_t headerEnd =
      kRecordingMagic.size() + framing::kFrameOverhead +
      framing::encodeTextHeader({{"rig", "thesis"}, {"subject", "ab"}, {"source", "test"}}).size();
  for (std::size_t cut = 0; cut <= b.file.size(); ++cut) {
    const ReadBack r = readAll(bytes::ByteSpan(b.file).first(cut), 1);
    std::size_t complete = 0;
    for (std::size_t end : b.entryEnds) complete += end <= cut ? 1 : 0;
    ASSERT_EQ(r.entries.size(), complete) << "cut " << cut;
    if (cut < headerEnd) {
      EXPECT_EQ(r.last, RecordingDecoder::Step::Error) << "cut " << cut;  // no usable header
    } else {
      EXPECT_EQ(r.last, RecordingDecoder::Step::End) << "cut " << cut;
    }
  }
}

TEST(Recording, DamageBeforeTheEndIsAnErrorAfterTheGoodEntries) {
  Built b = buildRecording(5);
  // Flip a value byte in the third entry (the second DATA).
  const std::size_t at = b.entryEnds[1] + 4 + kEntryPrefix + kHeaderSize + data_offset::kValues;
  b.file[at] ^= 0x40;
  const ReadBack r = readAll(b.file, 64);
  EXPECT_EQ(r.last, RecordingDecoder::Step::Error);
  EXPECT_EQ(r.entries.size(), 2U);
  EXPECT_NE(r.problem->find("CRC"), std::string::npos) << *r.problem;
  EXPECT_FALSE(r.torn);
}

TEST(Recording, AFileThatIsNotARecordingIsRefusedAtOnce) {
  const std::string text = "DIRECTOR-CAPTURE 1\n....";
  const ReadBack r =
      readAll(bytes::ByteSpan(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), 3);
  EXPECT_EQ(r.last, RecordingDecoder::Step::Error);
  EXPECT_NE(r.problem->find("not a Director body-data recording"), std::string::npos);
}

TEST(Recording, AnEntryThatIsNotAServerMessageIsDamage) {
  bytes::Bytes file = encodeRecordingStart({});
  appendEntry(file, Instant{}, encode(Poll{}));
  const ReadBack r = readAll(file, 1000);
  EXPECT_EQ(r.last, RecordingDecoder::Step::Error);
  EXPECT_NE(r.problem->find("entry at offset"), std::string::npos) << *r.problem;
}

}  // namespace
}  // namespace director::bms
