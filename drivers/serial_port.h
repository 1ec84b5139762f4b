// serial_port.h — open a serial device (or a pseudo-terminal) raw, for the serial line
// protocol's two ends. A driver (it opens an OS port), not protocol; the simulator's
// serial server (sim/serial_line_server.cpp) opens its end with it. termios directly: the same path serves a USB adapter and a socat
// pty, with no modem-line ioctls a pty would refuse.
//
// open_serial_port() returns a non-blocking file descriptor configured raw (8 data
// bits unless told, no echo, no flow control) at `baud`, or -1 with *why set.
#pragma once

#include <string>

namespace cloudrp::drivers {

struct SerialSettings {
  int baud = 115200;   // one of the standard rates (drivers/protocol/machine_uri.h)
  char parity = 'N';   // 'N', 'E', 'O'
  int data_bits = 8;   // 7 or 8
  int stop_bits = 1;   // 1 or 2
};

int open_serial_port(const std::string& device, const SerialSettings& s, std::string* why);

}  // namespace cloudrp::drivers
