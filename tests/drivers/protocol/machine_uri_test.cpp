#include "drivers/protocol/machine_uri.h"

#include <gtest/gtest.h>

namespace cloudrp::protocol {
namespace {

TEST(MachineUri, ParsesTcp) {
  const auto u = parse_machine_uri("tcp://127.0.0.1:1502");
  ASSERT_TRUE(u);
  EXPECT_EQ(u->scheme, UriScheme::tcp);
  EXPECT_EQ(u->host, "127.0.0.1");
  EXPECT_EQ(u->port, 1502);
  EXPECT_EQ(u->to_string(), "tcp://127.0.0.1:1502");
  EXPECT_TRUE(parse_machine_uri("tcp://localhost:0"));
}

TEST(MachineUri, ParsesRtuWithDefaultsAndOptions) {
  auto u = parse_machine_uri("rtu:///tmp/pty-a");
  ASSERT_TRUE(u);
  EXPECT_EQ(u->device, "/tmp/pty-a");
  EXPECT_EQ(u->baud, 19200);
  EXPECT_EQ(u->parity, 'N');
  EXPECT_EQ(u->slave, 1);
  u = parse_machine_uri("rtu:///dev/ttyUSB0?baud=115200&parity=e&slave=17&stop=2");
  ASSERT_TRUE(u);
  EXPECT_EQ(u->baud, 115200);
  EXPECT_EQ(u->parity, 'E');
  EXPECT_EQ(u->slave, 17);
  EXPECT_EQ(u->stop_bits, 2);
}

TEST(MachineUri, ParsesSerial) {
  const auto u = parse_machine_uri("serial:///tmp/b?baud=57600");
  ASSERT_TRUE(u);
  EXPECT_EQ(u->scheme, UriScheme::serial);
  EXPECT_EQ(u->baud, 57600);
  EXPECT_EQ(parse_machine_uri("serial:///tmp/b")->baud, 115200);
}

TEST(MachineUri, RejectsMalformedWithAReason) {
  const char* bad[] = {
      "",  "tcp://", "tcp://host", "tcp://host:", "tcp://host:65536", "tcp://host:12a",
      "tcp://:1502", "tcp://ho st:1", "tcp://h:1/path", "ftp://h:1", "127.0.0.1:1502",
      "rtu://", "rtu:///dev/x?baud=1234", "rtu:///dev/x?parity=X", "rtu:///dev/x?slave=0",
      "rtu:///dev/x?slave=248", "rtu:///dev/x?baud", "rtu:///dev/x?speed=9600",
      "rtu:///dev/x?baud=9600&baud=9600", "serial:///dev/x?slave=1", "serial://?baud=9600",
  };
  for (const char* s : bad) {
    std::string why;
    EXPECT_FALSE(parse_machine_uri(s, &why)) << s;
    EXPECT_FALSE(why.empty()) << s;
  }
}

}  // namespace
}  // namespace cloudrp::protocol
