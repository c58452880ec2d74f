// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements link.hpp: The byte-link contract between a host end and a device end.
#include "core/link/link.hpp"

#include <algorithm>
#include <array>
#include <charconv>

namespace director::link {

Duration LineSettings::characterTime() const {
  return Duration{static_cast<std::int64_t>(bitsPerCharacter()) * kNsPerSecond / baud};
}

Instant LineSettings::charactersEnd(Instant start, std::int64_t count) const {
  return nthTick(start, count * bitsPerCharacter(), kNsPerSecond, baud);
}

std::string LineSettings::toString() const {
  const char parityLetter = parity == Parity::None ? 'N' : parity == Parity::Even ? 'E' : 'O';
  std::string text = std::to_string(baud);
  text += ' ';
  text += static_cast<char>('0' + dataBits);
  text += parityLetter;
  text += static_cast<char>('0' + stopBits);
  return text;
}

std::optional<LineSettings> LineSettings::parse(std::string_view text) {
  LineSettings s;
  const auto space = text.find(' ');
  const std::string_view baudText = text.substr(0, space);
  const auto [end, error] = std::from_chars(baudText.data(), baudText.data() + baudText.size(), s.baud);
  if (error != std::errc{} || end != baudText.data() + baudText.size() || s.baud == 0) {
    return std::nullopt;
  }
  if (space == std::string_view::npos) return s;
  const std::string_view frame = text.substr(space + 1);
  if (frame.size() != 3) return std::nullopt;
  if (frame[0] < '5' || frame[0] > '8') return std::nullopt;
  s.dataBits = static_cast<std::uint8_t>(frame[0] - '0');
  switch (frame[1]) {
    case 'N': s.parity = Parity::None; break;
    case 'E': s.parity = Parity::Even; break;
    case 'O': s.parity = Parity::Odd; break;
    default: return std::nullopt;
  }
  if (frame[2] != '1' && frame[2] != '2') return std::nullopt;
  s.stopBits = static_cast<std::uint8_t>(frame[2] - '0');
  return s;
}

bool isStandardBaud(std::uint32_t baud) {
  static constexpr std::array<std::uint32_t, 27> kRates = {
      50,     75,     110,    134,    150,    200,     300,     600,     1200,
      1800,   2400,   4800,   9600,   19200,  38400,   57600,   115200,  230400,
      460800, 500000, 576000, 921600, 1000000, 1152000, 1500000, 2000000, 4000000};
  return std::find(kRates.begin(), kRates.end(), baud) != kRates.end();
}

std::string_view directionArrow(Direction d) {
  return d == Direction::HostToDevice ? "H>D" : "D>H";
}

}  // namespace director::link
