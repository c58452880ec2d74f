// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements recording.hpp: Body-data recordings (docs/bodydata-format.md).
#include "core/bms/recording.hpp"

#include <algorithm>

#include "core/bms/values.hpp"

namespace director::bms {

bytes::Bytes encodeRecordingStart(const framing::TextHeader& header) {
  bytes::Bytes out(kRecordingMagic.begin(), kRecordingMagic.end());
  framing::appendFrame(out, framing::encodeTextHeader(header));
  return out;
}

void appendEntry(bytes::Bytes& out, Instant receivedAt, bytes::ByteSpan message) {
  bytes::Bytes payload;
  payload.reserve(kEntryPrefix + message.size());
  bytes::putU64LE(payload, static_cast<std::uint64_t>(receivedAt.time_since_epoch().count()));
  payload.insert(payload.end(), message.begin(), message.end());
  framing::appendFrame(out, payload);
}

void RecordingDecoder::feed(bytes::ByteSpan data) {
  if (stopped_) return;
  if (start_ > 0) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  buffer_.insert(buffer_.end(), data.begin(), data.end());
}

RecordingDecoder::Step RecordingDecoder::stop(Step step, std::string why) {
  stopped_ = step;
  if (!why.empty()) problem_ = std::move(why);
  buffer_.clear();
  start_ = 0;
  return step;
}

RecordingDecoder::Step RecordingDecoder::next(RecordingEntry& entry) {
  if (stopped_) return *stopped_;
  bytes::ByteSpan pending = bytes::ByteSpan(buffer_).subspan(start_);
  if (!magicSeen_) {
    const std::size_t n = std::min(pending.size(), kRecordingMagic.size());
    if (!std::equal(pending.begin(), pending.begin() + static_cast<std::ptrdiff_t>(n),
                    kRecordingMagic.begin())) {
      return stop(Step::Error,
                  "not a Director body-data recording (missing \"DIRECTOR-BODYDATA 1\" magic)");
    }
    if (n < kRecordingMagic.size()) {
      if (!finished_) return Step::NeedMore;
      return stop(Step::Error, "file ends inside the \"DIRECTOR-BODYDATA 1\" magic line");
    }
    magicSeen_ = true;
    start_ += n;
    offset_ += n;
    pending = pending.subspan(n);
  }
  for (;;) {
    framing::FrameReader reader(pending, header_ ? kMaxEntryPayload : kMaxHeaderPayload);
    bytes::ByteSpan payload;
    const auto result = reader.next(payload);
    if (result == framing::FrameReader::Result::End) {
      if (!finished_) return Step::NeedMore;
      if (!header_) return stop(Step::Error, "recording has no header frame");
      return stop(Step::End, "");
    }
    if (result == framing::FrameReader::Result::TornTail) {
      if (!finished_) return Step::NeedMore;
      const std::string where =
          "torn tail at offset " + std::to_string(offset_) + ": " + reader.problem();
      if (!header_) return stop(Step::Error, "recording header is incomplete (" + where + ")");
      torn_ = true;
      return stop(Step::End,
                  where + " (a writer was stopped mid-record; every complete record was read)");
    }
    if (result == framing::FrameReader::Result::Corrupt) {
      return stop(Step::Error,
                  "damaged at offset " + std::to_string(offset_) + ": " + reader.problem());
    }
    const std::size_t frameSize = reader.offset();
    const std::uint64_t frameAt = offset_;
    start_ += frameSize;
    offset_ += frameSize;
    pending = pending.subspan(frameSize);
    if (!header_) {
      header_ = framing::parseTextHeader(payload);
      continue;
    }
    if (payload.size() < kEntryPrefix + kHeaderSize) {
      return stop(Step::Error,
                  "entry at offset " + std::to_string(frameAt) + " is too short to hold a message");
    }
    auto decoded = decodeServerMessage(payload.subspan(kEntryPrefix));
    if (auto* error = std::get_if<DecodeError>(&decoded)) {
      return stop(Step::Error, "entry at offset " + std::to_string(frameAt) + ": " + error->reason);
    }
    entry.receivedAt = Instant{Duration{static_cast<std::int64_t>(bytes::getU64LE(payload, 0))}};
    entry.message = std::move(std::get<ServerMessage>(decoded));
    ++entries_;
    return Step::Entry;
  }
}

body::BodyFrame frameOf(const DataRecord& record) {
  body::BodyFrame frame = nanFrame();
  applyValues(record.mask, record.values, frame);
  frame.sequence = record.frameSequence;
  frame.updatedAt = record.modelUpdatedAt;
  frame.stale = record.stale;
  return frame;
}

RecordedFrames framesFromRecording(bytes::ByteSpan file, Status& status) {
  RecordedFrames out;
  RecordingDecoder decoder;
  decoder.feed(file);
  decoder.finish();
  RecordingEntry entry;
  std::optional<std::uint32_t> lastSequence;
  for (;;) {
    const auto step = decoder.next(entry);
    if (step != RecordingDecoder::Step::Entry) {
      if (step == RecordingDecoder::Step::Error) {
        status = {Errc::InvalidArgument, decoder.problem().value_or("not a recording")};
        return {};
      }
      out.problem = decoder.problem();
      break;
    }
    if (std::holds_alternative<ErrorMessage>(entry.message)) break;  // the session ended there
    const auto* record = std::get_if<DataRecord>(&entry.message);
    if (record == nullptr) continue;
    if (lastSequence && *lastSequence == record->frameSequence) continue;  // a repeated POLL answer
    if (!out.frames.empty() && record->modelUpdatedAt <= out.frames.back().updatedAt) continue;
    lastSequence = record->frameSequence;
    out.parts |= record->mask;
    out.frames.push_back(frameOf(*record));
  }
  if (out.frames.empty()) {
    status = {Errc::InvalidArgument, "the recording holds no body data"};
    return {};
  }
  status = Status::ok();
  return out;
}

}  // namespace director::bms
