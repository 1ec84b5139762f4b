// modbus_link.h — the Modbus backends of Link (TCP and RTU), over libmodbus.
//
// libmodbus frames and transports (its own backend table behind the opaque modbus_t);
// this file adds the policy: response timeout and retries from LinkOptions, a flush
// after a corrupt frame, a reconnect after a timeout on TCP (so a late answer cannot be
// taken for the next one) or a dropped connection, and errors mapped to LinkErrc with
// libmodbus's message. Every job-protocol write is idempotent, so resending is safe.
#pragma once

#include <memory>

#include "drivers/protocol/machine_uri.h"
#include "drivers/link.h"

namespace cloudrp::drivers {

// Connects before returning; throws LinkError(connect).
std::unique_ptr<Link> open_modbus_link(const protocol::MachineUri& uri, const LinkOptions& options);

}  // namespace cloudrp::drivers
