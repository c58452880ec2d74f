// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements faults.hpp: Faults a link can inject.
#include "core/link/faults.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <utility>

namespace director::link {
namespace {

struct KindName {
  FaultKind kind;
  std::string_view name;
};
constexpr std::array<KindName, 6> kKindNames{{
    {FaultKind::DropBytes, "drop"},
    {FaultKind::FlipBits, "flip"},
    {FaultKind::InsertGarbage, "garbage"},
    {FaultKind::Truncate, "truncate"},
    {FaultKind::Stall, "stall"},
    {FaultKind::HangUp, "hangup"},
}};

}  // namespace

std::string_view faultKindName(FaultKind kind) {
  for (const auto& entry : kKindNames) {
    if (entry.kind == kind) return entry.name;
  }
  return "unknown";
}

std::optional<FaultKind> parseFaultKind(std::string_view name) {
  for (const auto& entry : kKindNames) {
    if (entry.name == name) return entry.kind;
  }
  return std::nullopt;
}

std::string Fault::describe() const {
  std::string text{faultKindName(kind)};
  text += ' ';
  text += directionArrow(direction);
  if (atByte) {
    text += " at byte " + std::to_string(*atByte);
  } else if (atInstant) {
    text += " at t=" + formatInstant(*atInstant);
  }
  switch (kind) {
    case FaultKind::DropBytes:
    case FaultKind::InsertGarbage: text += " count " + std::to_string(count); break;
    case FaultKind::FlipBits: {
      char mask[8];
      std::snprintf(mask, sizeof mask, "0x%02X", flipMask);
      text += " mask ";
      text += mask;
      break;
    }
    case FaultKind::Stall: text += " for " + formatDuration(stall); break;
    case FaultKind::Truncate:
    case FaultKind::HangUp: break;
  }
  if (!label.empty()) text += " (" + label + ")";
  return text;
}

void FaultInjector::add(const Fault& fault) { pending_.push_back(fault); }

void FaultInjector::setRandom(const RandomFaults& random) {
  random_ = random;
  rng_ = Rng(random.seed);
}

void FaultInjector::clear() {
  pending_.clear();
  random_.reset();
  active_ = {};
}

ByteVerdict FaultInjector::next(std::uint8_t value, std::uint64_t writeId, Instant now) {
  ByteVerdict verdict;
  verdict.value = value;
  const std::uint64_t index = index_++;

  // Effects still running from faults that fired on earlier bytes.
  if (active_.truncateWrite) {
    if (*active_.truncateWrite == writeId) {
      verdict.drop = true;
    } else {
      active_.truncateWrite.reset();
    }
  }
  if (active_.dropRemaining > 0) {
    verdict.drop = true;
    --active_.dropRemaining;
  }

  // Faults whose trigger is this byte, in the order they were added.
  for (auto it = pending_.begin(); it != pending_.end();) {
    const Fault& f = *it;
    const bool due = (f.atByte && *f.atByte <= index) || (f.atInstant && *f.atInstant <= now);
    if (!due) {
      ++it;
      continue;
    }
    FaultEvent event{f, now, index, 1};
    switch (f.kind) {
      case FaultKind::DropBytes:
        verdict.drop = true;
        active_.dropRemaining += f.count > 0 ? f.count - 1 : 0;
        event.bytesAffected = f.count;
        break;
      case FaultKind::FlipBits: verdict.value = static_cast<std::uint8_t>(verdict.value ^ f.flipMask); break;
      case FaultKind::InsertGarbage:
        for (std::uint32_t i = 0; i < f.count; ++i) verdict.insertBefore.push_back(rng_.byte());
        event.bytesAffected = f.count;
        break;
      case FaultKind::Truncate:
        verdict.drop = true;
        active_.truncateWrite = writeId;
        break;
      case FaultKind::Stall: verdict.stallBefore += f.stall; break;
      case FaultKind::HangUp: verdict.hangUp = true; break;
    }
    fired_.push_back(std::move(event));
    it = pending_.erase(it);
  }

  if (random_) {
    if (random_->insertProbability > 0 && rng_.chance(random_->insertProbability)) {
      verdict.insertBefore.push_back(rng_.byte());
    }
    if (random_->dropProbability > 0 && rng_.chance(random_->dropProbability)) verdict.drop = true;
    if (random_->flipProbability > 0 && rng_.chance(random_->flipProbability)) {
      verdict.value = static_cast<std::uint8_t>(verdict.value ^ (1U << rng_.uniformInt(0, 7)));
    }
  }
  return verdict;
}

}  // namespace director::link
