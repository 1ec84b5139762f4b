#include "sim/server.h"

namespace cloudrp::sim {

std::unique_ptr<Server> start_server(const protocol::MachineUri& uri,
                                     protocol::RegisterDevice& device, FaultInjector& faults) {
  switch (uri.scheme) {
    case protocol::UriScheme::tcp: return start_modbus_tcp_server(uri, device, faults);
    case protocol::UriScheme::rtu: return start_modbus_rtu_server(uri, device, faults);
    case protocol::UriScheme::serial: return start_serial_line_server(uri, device, faults);
  }
  return nullptr;
}

}  // namespace cloudrp::sim
