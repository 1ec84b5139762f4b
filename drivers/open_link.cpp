#include <fmt/format.h>

#include "drivers/protocol/machine_uri.h"
#include "drivers/link.h"
#include "drivers/modbus_link.h"
#include "drivers/serial_line_link.h"

namespace cloudrp::drivers {

std::unique_ptr<Link> open_link(std::string_view uri, const LinkOptions& options) {
  std::string why;
  const auto u = protocol::parse_machine_uri(uri, &why);
  if (!u) throw LinkError(LinkErrc::bad_uri, fmt::format("bad machine URI '{}': {}", uri, why));
  if (u->scheme == protocol::UriScheme::tcp && u->port == 0)
    throw LinkError(LinkErrc::bad_uri, fmt::format("bad machine URI '{}': port 0", uri));
  if (options.response_timeout_ms <= 0 || options.retries < 0)
    throw LinkError(LinkErrc::bad_uri, fmt::format("{}: bad link options (timeout {} ms, "
                                                   "{} retries)", uri,
                                                   options.response_timeout_ms, options.retries));
  switch (u->scheme) {
    case protocol::UriScheme::tcp:
    case protocol::UriScheme::rtu: return open_modbus_link(*u, options);
    case protocol::UriScheme::serial: return open_serial_line_link(*u, options);
  }
  throw LinkError(LinkErrc::bad_uri, fmt::format("bad machine URI '{}'", uri));
}

}  // namespace cloudrp::drivers
