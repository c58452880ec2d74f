// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements asl.hpp: ASL Eye-Trac "Serial Out" streaming records (spec eyetracker.md §3).
#include "drivers/eyetracker/asl.hpp"

namespace director::eye {

void aslPack(bytes::ByteSpan logical, bytes::Bytes& out) {
  for (std::size_t groupStart = 0; groupStart < logical.size(); groupStart += kAslGroupSize) {
    const std::size_t groupEnd = std::min(groupStart + kAslGroupSize, logical.size());
    std::uint8_t collector = 0;
    for (std::size_t i = groupStart; i < groupEnd; ++i) {
      if (i == 0) {
        out.push_back(logical[0]);  // §3.2: the header goes in-band; collector bit 0 stays 0
        continue;
      }
      out.push_back(static_cast<std::uint8_t>(logical[i] & 0x7F));
      if (logical[i] & 0x80) collector |= static_cast<std::uint8_t>(1U << (i - groupStart));
    }
    out.push_back(collector);  // §3.2: bit j = top bit of the group's j-th byte
  }
}

bool aslUnpack(bytes::ByteSpan wire, std::span<std::uint8_t> logical) {
  if (wire.size() != aslWireLength(logical.size()) || wire.empty()) return false;
  if (wire[0] != kAslSyncByte) return false;  // §3.3 byte 0
  std::size_t w = 0;
  for (std::size_t groupStart = 0; groupStart < logical.size(); groupStart += kAslGroupSize) {
    const std::size_t groupEnd = std::min(groupStart + kAslGroupSize, logical.size());
    const std::size_t collectorAt = w + (groupEnd - groupStart);
    const std::uint8_t collector = wire[collectorAt];
    // Bits owned by a data byte of this group (not the header's slot 0).
    auto owned = static_cast<std::uint8_t>((1U << (groupEnd - groupStart)) - 1U);
    if (groupStart == 0) owned = static_cast<std::uint8_t>(owned & ~1U);
    // §3.3 sanity: (b7 & 0x81) == 0 and b11 < 0x08, and bit 7 never set.
    if ((collector & ~owned) != 0) return false;
    for (std::size_t i = groupStart; i < groupEnd; ++i, ++w) {
      if (i == 0) {
        logical[0] = wire[w];
        continue;
      }
      if (wire[w] & 0x80) return false;  // §3.2: only the header has bit 7 set
      const bool top = (collector >> (i - groupStart)) & 1U;
      logical[i] = static_cast<std::uint8_t>(wire[w] | (top ? 0x80 : 0x00));
    }
    ++w;  // the collector
  }
  return true;
}

void encodeAslRecord(const AslRecord& record, bytes::Bytes& out) {
  std::array<std::uint8_t, kAslLogicalLength> logical{};
  logical[0] = kAslSyncByte;
  for (const AslFieldInfo& field : kAslFields) {
    const auto value = static_cast<std::uint32_t>(field.get(record));
    if (field.size == 2) {  // §3.2: 16-bit items big-endian in the logical record
      logical[field.logicalOffset] = static_cast<std::uint8_t>(value >> 8);
      logical[field.logicalOffset + 1] = static_cast<std::uint8_t>(value);
    } else {
      logical[field.logicalOffset] = static_cast<std::uint8_t>(value);
    }
  }
  aslPack(logical, out);
}

bytes::Bytes encodeAslRecord(const AslRecord& record) {
  bytes::Bytes out;
  out.reserve(kAslRecordLength);
  encodeAslRecord(record, out);
  return out;
}

std::optional<AslRecord> decodeAslRecord(bytes::ByteSpan wire) {
  std::array<std::uint8_t, kAslLogicalLength> logical{};
  if (!aslUnpack(wire, logical)) return std::nullopt;
  AslRecord record;
  for (const AslFieldInfo& field : kAslFields) {
    std::int32_t value = 0;
    if (field.size == 2) {
      const std::uint16_t raw = bytes::getU16BE(logical, field.logicalOffset);
      value = field.isSigned ? static_cast<std::int16_t>(raw) : raw;  // §3.3 types
    } else {
      value = logical[field.logicalOffset];
    }
    field.set(record, value);
  }
  return record;
}

// --- decoder ----------------------------------------------------------------------

void AslDecoder::emit(std::vector<AslFrame>& out) {
  out.push_back(AslFrame{candidate_, window_.at(0), window_.at(kAslRecordLength - 1)});
  consumeRecord(kAslRecordLength);
}

void AslDecoder::process(std::vector<AslFrame>& out, std::size_t& appended) {
  const auto& w = window_;
  while (w.size() > 0) {
    if (w[0] != kAslSyncByte) {
      dropLock();  // §3.5 step 1: scan for 0x80
      discardFront(1);
      continue;
    }
    // §3.2: only a header has bit 7 set, so one inside the record ends it:
    // the record lost bytes (a dropped byte shows up here as soon as the
    // next record's header arrives) or this is garbage. Only the newest
    // byte can be new since the last pass.
    const std::size_t newest = w.size() - 1;
    if (newest >= 1 && newest < kAslRecordLength && (w[newest] & 0x80)) {
      loseLockOrReject();
      discardFront(newest);
      continue;
    }
    if (w.size() < kAslRecordLength) return;
    // §3.5 step 2: the collectors' unused bits are zero. Checked once, when
    // the twelfth byte arrives; the decoded record waits for delivery.
    if (w.size() == kAslRecordLength) {
      const auto record = decodeAslRecord(w.span(kAslRecordLength));
      if (!record) {
        loseLockOrReject();
        discardFront(1);
        continue;
      }
      candidate_ = *record;
    }
    if (locked_ && !options_.confirmEveryRecord) {
      emit(out);
      ++appended;
      continue;
    }
    // §3.5 step 3: the next 0x80 exactly 12 bytes later.
    if (w.size() < kAslRecordLength + 1) return;
    if (w[kAslRecordLength] == kAslSyncByte) {
      acquireLock();
      emit(out);
      ++appended;
      continue;
    }
    loseLockOrReject();
    discardFront(1);
  }
}

}  // namespace director::eye
