// serial_line_link.h — the host side of the serial line protocol
// (drivers/protocol/serial_line.h) as a Link.
//
// One line in flight at a time. On open (and reconnect) the link syncs with a fresh
// random nonce, then numbers requests N1, N2, ... It advances only when it holds a
// valid reply for the current N; a missing or corrupt reply, or "rs N<cur|cur+1>",
// resends the same line byte for byte (the device replays its cached reply if it had
// executed it). Any other "rs" means the device lost the numbering (it restarted):
// the link syncs again and sends the request as N1 — safe because every job-protocol
// write is idempotent. Retries from LinkOptions bound all of this per request.
#pragma once

#include <memory>

#include "drivers/protocol/machine_uri.h"
#include "drivers/link.h"

namespace cloudrp::drivers {

// Opens the device and syncs; throws LinkError(connect | timeout).
std::unique_ptr<Link> open_serial_line_link(const protocol::MachineUri& uri,
                                            const LinkOptions& options);

}  // namespace cloudrp::drivers
