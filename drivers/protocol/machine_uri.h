// machine_uri.h — the connection URI of a machine, parsed and checked. A link address,
// so it lives with the protocol: drivers/ opens a link to it, sim/ listens on it, and a
// machine profile (config/) carries one.
//
// Accepted forms (docs/protocol.md):
//   tcp://HOST:PORT                      Modbus TCP; HOST a name or dotted IPv4, PORT 0..65535
//                                        (0 only makes sense to a server: "pick a free port")
//   rtu://DEVICE?baud=B&parity=P&slave=S[&data=D&stop=T]
//                                        Modbus RTU on a serial device; defaults 19200 baud,
//                                        parity N, slave 1, 8 data bits, 1 stop bit
//   serial://DEVICE?baud=B               the serial line protocol; default 115200 baud
// DEVICE is everything between "//" and "?" (rtu:///dev/ttyUSB0 names /dev/ttyUSB0).
// Unknown schemes and unknown or repeated query keys are rejected.
//
// parse_machine_uri() never throws: it returns nullopt and says why in *why.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace cloudrp::protocol {

enum class UriScheme { tcp, rtu, serial };

struct MachineUri {
  UriScheme scheme = UriScheme::tcp;
  std::string host;          // tcp: host name or address
  std::uint16_t port = 0;    // tcp
  std::string device;        // rtu, serial: the device path
  int baud = 0;              // rtu, serial: bits per second
  char parity = 'N';         // rtu: 'N', 'E' or 'O'
  int data_bits = 8;         // rtu: 7 or 8
  int stop_bits = 1;         // rtu: 1 or 2
  int slave = 1;             // rtu: 1..247

  // Canonical text form, e.g. "rtu:///tmp/a?baud=19200&parity=N&slave=1".
  std::string to_string() const;
};

std::optional<MachineUri> parse_machine_uri(std::string_view text, std::string* why = nullptr);

const char* scheme_name(UriScheme s);

}  // namespace cloudrp::protocol
