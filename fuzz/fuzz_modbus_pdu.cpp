// fuzz_modbus_pdu — the Modbus request handler (sim::serve_modbus_pdu) in front of a real
// simulated machine (no build thread: layers are built only when the input says so).
// Input: records [flags][length][length bytes of PDU]; flags bits 0-1 pick one of four
// clients, bit 7 builds the next committed layer first.
// Properties: nothing crashes; every reply is the request's function code (or it | 0x80
// with a one-byte exception code 1, 2, 3, 4 or 6); a read's reply carries exactly the
// registers asked for; a write's reply echoes the request as Modbus says.
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "fuzz/fuzz_rig.h"
#include "sim/modbus_pdu.h"
#include "sim/sim_machine.h"

namespace {

void check_reply(std::span<const std::uint8_t> pdu, const std::vector<std::uint8_t>& reply) {
  if (reply.empty()) std::abort();
  const std::uint8_t fn = pdu.empty() ? 0 : pdu[0];
  if (reply[0] == (fn | 0x80)) {
    if (reply.size() != 2) std::abort();
    const std::uint8_t e = reply[1];
    if (e != 1 && e != 2 && e != 3 && e != 4 && e != 6) std::abort();
    return;
  }
  if (reply[0] != fn) std::abort();
  if (fn == 0x03) {
    const std::size_t count = (std::size_t{pdu[3]} << 8) | pdu[4];
    if (reply.size() != 2 + 2 * count || reply[1] != 2 * count) std::abort();
  } else if (fn == 0x06) {
    if (!std::equal(pdu.begin(), pdu.end(), reply.begin(), reply.end())) std::abort();
  } else if (fn == 0x10) {
    if (reply.size() != 5 || !std::equal(reply.begin(), reply.end(), pdu.begin())) std::abort();
  } else {
    std::abort();  // no other function is served
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 8192) return 0;
  static const std::filesystem::path dir = cloudrp::fuzzing::scratch_dir("pdu");
  std::error_code ec;
  std::filesystem::remove_all(dir / "state", ec);
  cloudrp::sim::SimOptions o;
  o.state_dir = dir / "state";
  o.build_thread = false;
  o.queue_capacity = 4;
  cloudrp::sim::SimMachine machine(cloudrp::fuzzing::sim_variable(), o);
  std::size_t at = 0;
  while (at + 2 <= size) {
    const std::uint8_t flags = data[at];
    const std::size_t n = std::min<std::size_t>(data[at + 1], size - at - 2);
    const std::span<const std::uint8_t> pdu(data + at + 2, n);
    at += 2 + n;
    if (flags & 0x80) machine.build_step();
    check_reply(pdu, cloudrp::sim::serve_modbus_pdu(machine, flags & 3u, pdu));
  }
  return 0;
}
