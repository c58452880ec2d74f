// SPDX-License-Identifier: MIT
/// @file
/// @brief Tests of io/link_spec.hpp: Link specs.
#include "io/link_spec.hpp"

#include <gtest/gtest.h>

namespace director::io {
namespace {

LinkSpec parsed(std::string_view text) {
  std::string error;
  auto spec = LinkSpec::parse(text, &error);
  EXPECT_TRUE(spec) << text << ": " << error;
  return spec.value_or(LinkSpec{});
}

std::string errorOf(std::string_view text) {
  std::string error;
  EXPECT_FALSE(LinkSpec::parse(text, &error)) << text;
  return error;
}

TEST(LinkSpec, ParsesEveryForm) {
  EXPECT_EQ(parsed("pty"), (LinkSpec{LinkSpec::Kind::Pty, "", "", 0}));
  EXPECT_EQ(parsed("pty:/tmp/fob0"), (LinkSpec{LinkSpec::Kind::Pty, "/tmp/fob0", "", 0}));
  EXPECT_EQ(parsed("tcp:127.0.0.1:4001"), (LinkSpec{LinkSpec::Kind::Tcp, "", "127.0.0.1", 4001}));
  EXPECT_EQ(parsed("tcp:localhost:0"), (LinkSpec{LinkSpec::Kind::Tcp, "", "localhost", 0}));
  EXPECT_EQ(parsed("tcp:[::1]:4001"), (LinkSpec{LinkSpec::Kind::Tcp, "", "::1", 4001}));
  EXPECT_EQ(parsed("serial:/dev/ttyUSB0"),
            (LinkSpec{LinkSpec::Kind::Serial, "/dev/ttyUSB0", "", 0}));
  EXPECT_EQ(parsed("serial:/tmp/fob0"), (LinkSpec{LinkSpec::Kind::Serial, "/tmp/fob0", "", 0}));
  EXPECT_EQ(parsed("/dev/ttyUSB0"), (LinkSpec{LinkSpec::Kind::Serial, "/dev/ttyUSB0", "", 0}));
  EXPECT_EQ(parsed("/dev/serial/by-id/usb-FTDI_FT232R_USB_UART_A50285BI-if00-port0").kind,
            LinkSpec::Kind::Serial);
  EXPECT_EQ(parsed("rfc2217:ser2net.lab:4001"),
            (LinkSpec{LinkSpec::Kind::Rfc2217, "", "ser2net.lab", 4001}));
  EXPECT_EQ(parsed("rfc2217:[::1]:4001"), (LinkSpec{LinkSpec::Kind::Rfc2217, "", "::1", 4001}));
  EXPECT_EQ(parsed("rfc2217-server:0.0.0.0:0"),
            (LinkSpec{LinkSpec::Kind::Rfc2217Server, "", "0.0.0.0", 0}));
  const LinkSpec usb = parsed("usb:0403:6001");
  EXPECT_EQ(usb.kind, LinkSpec::Kind::Usb);
  EXPECT_EQ(usb.usb, (UsbId{"0403", "6001", ""}));
  EXPECT_EQ(parsed("usb:0403:6001:A50285BI").usb, (UsbId{"0403", "6001", "A50285BI"}));
  EXPECT_EQ(parsed("usb:10C4:EA60").usb, (UsbId{"10c4", "ea60", ""}));  // sysfs writes lower case
}

TEST(LinkSpec, RoundTripsThroughText) {
  for (const char* text :
       {"pty", "pty:/tmp/fob0", "tcp:127.0.0.1:4001", "tcp:[::1]:9", "serial:/dev/ttyUSB0",
        "rfc2217:127.0.0.1:4001", "rfc2217:[::1]:2217", "rfc2217-server:0.0.0.0:4001",
        "usb:0403:6001", "usb:0403:6001:A50285BI"}) {
    EXPECT_EQ(parsed(text).toString(), text);
  }
  EXPECT_EQ(parsed("/dev/ttyS0").toString(), "serial:/dev/ttyS0");
}

TEST(LinkSpec, BadSpecsSayWhatIsWrong) {
  EXPECT_NE(errorOf("").find("empty"), std::string::npos);
  EXPECT_NE(errorOf("bluetooth:3").find("expected pty"), std::string::npos);
  EXPECT_NE(errorOf("usb:3").find("4 hex digits each"), std::string::npos);
  EXPECT_NE(errorOf("usb:0403").find("4 hex digits each"), std::string::npos);
  EXPECT_NE(errorOf("usb:0403:60g1").find("4 hex digits each"), std::string::npos);
  EXPECT_NE(errorOf("usb:0403:6001:").find("nothing after the last colon"), std::string::npos);
  EXPECT_NE(errorOf("rfc2217:4001").find("rfc2217: needs HOST:PORT"), std::string::npos);
  EXPECT_NE(errorOf("rfc2217-server:h:99999").find("not a TCP port"), std::string::npos);
  EXPECT_NE(errorOf("pty:").find("link path"), std::string::npos);
  EXPECT_NE(errorOf("serial:").find("device path"), std::string::npos);
  EXPECT_NE(errorOf("tcp:4001").find("HOST:PORT"), std::string::npos);
  EXPECT_NE(errorOf("tcp::4001").find("host"), std::string::npos);
  EXPECT_NE(errorOf("tcp:localhost:70000").find("not a TCP port"), std::string::npos);
  EXPECT_NE(errorOf("tcp:localhost:40a").find("not a TCP port"), std::string::npos);
  EXPECT_NE(errorOf("tcp:localhost:").find("not a TCP port"), std::string::npos);
  EXPECT_NE(errorOf("tcp:::1:4001").find("brackets"), std::string::npos);
  EXPECT_NE(errorOf("tcp:[::1]4001").find("[ADDRESS]:PORT"), std::string::npos);
  EXPECT_NE(errorOf("ttyUSB0").find("'ttyUSB0'"), std::string::npos);
}

TEST(LinkSpec, OpeningTheWrongSideIsAClearError) {
  RealtimeRunner runner;
  Status status;
  EXPECT_FALSE(openHostLink(runner, parsed("pty"), link::serial8N1(9600), status));
  EXPECT_EQ(status.code(), Errc::InvalidArgument);
  EXPECT_NE(status.reason().find("link <unit> <path>"), std::string::npos);
  EXPECT_FALSE(openDeviceLink(runner, parsed("/dev/ttyUSB0"), link::serial8N1(9600), status));
  EXPECT_EQ(status.code(), Errc::Unsupported);
  EXPECT_FALSE(openDeviceLink(runner, parsed("usb:0403:6001"), link::serial8N1(9600), status));
  EXPECT_EQ(status.code(), Errc::Unsupported);
}

}  // namespace
}  // namespace director::io
