// server.h — the simulated machine on a wire: start a server transport for a URI.
//
//   tcp://HOST:PORT   Modbus TCP (modbus_tcp_server.cpp): one thread per connection, at
//                     most 64 at once; PORT 0 picks a free port. HOST as given (the sim's
//                     command line binds 127.0.0.1 unless told otherwise).
//   rtu://DEVICE?...  Modbus RTU on a serial device or pty (modbus_rtu_server.cpp)
//   serial://DEVICE   the serial line protocol (serial_line_server.cpp)
// Every transport calls the same RegisterDevice; frame faults (corrupt, drop) come from
// the FaultInjector. The server runs on its own threads until destroyed. Servers never
// die of what they receive: garbage, malformed frames and vanished peers close (TCP)
// or skip (serial) that input only.
// Throws std::runtime_error naming the URI when it cannot bind or open.
#pragma once

#include <memory>
#include <string>

#include "drivers/protocol/machine_uri.h"
#include "drivers/protocol/register_device.h"
#include "sim/fault_plan.h"

namespace cloudrp::sim {

class Server {
 public:
  virtual ~Server() = default;
  // The address clients use, e.g. "tcp://127.0.0.1:40123" (the bound port).
  virtual std::string address() const = 0;
};

std::unique_ptr<Server> start_server(const protocol::MachineUri& uri,
                                     protocol::RegisterDevice& device, FaultInjector& faults);

std::unique_ptr<Server> start_modbus_tcp_server(const protocol::MachineUri& uri,
                                                protocol::RegisterDevice& device,
                                                FaultInjector& faults);
std::unique_ptr<Server> start_modbus_rtu_server(const protocol::MachineUri& uri,
                                                protocol::RegisterDevice& device,
                                                FaultInjector& faults);
std::unique_ptr<Server> start_serial_line_server(const protocol::MachineUri& uri,
                                                 protocol::RegisterDevice& device,
                                                 FaultInjector& faults);

}  // namespace cloudrp::sim
