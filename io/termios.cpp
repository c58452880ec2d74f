// SPDX-License-Identifier: MIT
/// @file
/// @brief Implements termios.hpp: LineSettings to and from termios, shared by the pty device end
///        (which reads the host's settings through the master) and the serial-port host end (which
///        sets them).
#include "io/termios.hpp"

#include <array>
#include <cerrno>
#include <cstring>

namespace director::io {
namespace {

struct Speed {
  std::uint32_t baud;
  speed_t constant;
};

constexpr std::array<Speed, 31> kSpeeds{{
    {50, B50},
    {75, B75},
    {110, B110},
    {134, B134},
    {150, B150},
    {200, B200},
    {300, B300},
    {600, B600},
    {1200, B1200},
    {1800, B1800},
    {2400, B2400},
    {4800, B4800},
    {9600, B9600},
    {19200, B19200},
    {38400, B38400},
    {57600, B57600},
    {115200, B115200},
    {230400, B230400},
    {460800, B460800},
    {500000, B500000},
    {576000, B576000},
    {921600, B921600},
    {1000000, B1000000},
    {1152000, B1152000},
    {1500000, B1500000},
    {2000000, B2000000},
    {2500000, B2500000},
    {3000000, B3000000},
    {3500000, B3500000},
    {4000000, B4000000},
    {0, B0},
}};

}  // namespace

void makeRaw(termios& t) {
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS);
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
}

Status applyLineSettings(termios& t, const link::LineSettings& s) {
  const Speed* speed = nullptr;
  for (const Speed& candidate : kSpeeds) {
    if (candidate.baud == s.baud && s.baud != 0) speed = &candidate;
  }
  if (speed == nullptr) {
    return {Errc::InvalidArgument,
            std::to_string(s.baud) +
                " baud is not a standard rate termios can set (use 9600, 19200, 38400, 57600, "
                "115200, ...)"};
  }
  if (s.dataBits < 5 || s.dataBits > 8 || s.stopBits < 1 || s.stopBits > 2) {
    return {Errc::InvalidArgument, "bad character format " + s.toString()};
  }
  ::cfsetispeed(&t, speed->constant);
  ::cfsetospeed(&t, speed->constant);
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | PARODD | CSTOPB);
  switch (s.dataBits) {
    case 5:
      t.c_cflag |= CS5;
      break;
    case 6:
      t.c_cflag |= CS6;
      break;
    case 7:
      t.c_cflag |= CS7;
      break;
    default:
      t.c_cflag |= CS8;
      break;
  }
  if (s.parity != link::Parity::None) t.c_cflag |= PARENB;
  if (s.parity == link::Parity::Odd) t.c_cflag |= PARODD;
  if (s.stopBits == 2) t.c_cflag |= CSTOPB;
  // Receive with parity checking off at the termios level: a bad parity bit
  // still yields the byte (as cfmakeraw's IGNPAR-less default does).
  return Status::ok();
}

std::optional<link::LineSettings> lineSettingsOf(const termios& t) {
  const speed_t constant = ::cfgetospeed(&t);
  link::LineSettings s;
  bool known = false;
  for (const Speed& candidate : kSpeeds) {
    if (candidate.constant == constant && candidate.baud != 0) {
      s.baud = candidate.baud;
      known = true;
    }
  }
  if (!known) return std::nullopt;
  switch (t.c_cflag & CSIZE) {
    case CS5:
      s.dataBits = 5;
      break;
    case CS6:
      s.dataBits = 6;
      break;
    case CS7:
      s.dataBits = 7;
      break;
    default:
      s.dataBits = 8;
      break;
  }
  if ((t.c_cflag & PARENB) == 0) {
    s.parity = link::Parity::None;
  } else {
    s.parity = (t.c_cflag & PARODD) != 0 ? link::Parity::Odd : link::Parity::Even;
  }
  s.stopBits = (t.c_cflag & CSTOPB) != 0 ? 2 : 1;
  return s;
}

std::string errnoText(int error) {
  const char* name = ::strerrorname_np(error);
  return std::string(std::strerror(error)) + " (" + (name ? name : "?") + ")";
}

}  // namespace director::io
