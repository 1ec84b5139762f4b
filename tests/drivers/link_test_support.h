// link_test_support.h — what the tests of one Link backend (modbus_link_test.cpp,
// serial_line_link_test.cpp) share: a URI parsed or the test stops, LinkOptions scaled
// under the sanitizers, and what the sim says on exit it injected.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <string>

#include "drivers/link.h"
#include "drivers/protocol/machine_uri.h"
#include "drivers/protocol/register_map.h"
#include "tests/support/sim_harness.h"

namespace cloudrp::drivers::testing {

inline protocol::MachineUri uri_of(const std::string& text) {
  std::string why;
  const auto u = protocol::parse_machine_uri(text, &why);
  if (!u) throw std::runtime_error(text + ": " + why);
  return *u;
}

// A response timeout (scaled) and a number of resends.
inline LinkOptions options(int timeout_ms, int retries) {
  return {timeout_ms * cloudrp::testing::slow_factor(), retries};
}

inline bool one_line(const std::string& s) { return s.find('\n') == std::string::npos; }

// The count the sim printed on exit for `what` ("busy", "corrupt", "stall", "drop"),
// -1 if it printed none.
inline int injected(const std::string& sim_log, const std::string& what) {
  const auto at = sim_log.rfind(what + "=");
  return at == std::string::npos ? -1 : std::stoi(sim_log.substr(at + what.size() + 1));
}

// `op` must fail with LinkError(timeout) on one line naming `link` and the tries spent
// (retries + 1), after waiting the whole response timeout on each try (less a poll tick
// of 10 ms per try: a wait may end that much early).
template <class Op>
void expect_times_out(Op op, const std::string& link, const LinkOptions& o) {
  const int tries = o.retries + 1;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    op();
    ADD_FAILURE() << "a peer that never answers gave an answer";
  } catch (const LinkError& e) {
    EXPECT_EQ(e.code(), LinkErrc::timeout) << e.what();
    const std::string m = e.what();
    EXPECT_NE(m.find(link), std::string::npos) << m;
    EXPECT_NE(m.find(std::to_string(tries) + " tries"), std::string::npos) << m;
    EXPECT_TRUE(one_line(m)) << m;
  }
  EXPECT_GE(std::chrono::steady_clock::now() - t0,
            std::chrono::milliseconds(tries * (o.response_timeout_ms - 10)));
}

// `link` to an RP machine: a read beyond its registers and a write to a read-only one
// are the device's exception 2 (illegal data address), reported with that code on one
// line naming the link; the link still answers afterwards.
inline void expect_illegal_address_exceptions(Link& link) {
  try {
    link.read_registers(0x0F00, 16);  // beyond the readable registers
    ADD_FAILURE() << "a read beyond the registers was answered";
  } catch (const LinkError& e) {
    EXPECT_EQ(e.code(), LinkErrc::exception) << e.what();
    EXPECT_EQ(e.device_code(), 2) << e.what();
    const std::string m = e.what();
    EXPECT_NE(m.find(link.describe()), std::string::npos) << m;
    EXPECT_NE(m.find("device exception 2"), std::string::npos) << m;
    EXPECT_TRUE(one_line(m)) << m;
  }
  const std::uint16_t v[1] = {1};
  try {
    link.write_registers(protocol::reg::magic, v);  // identity registers are read-only
    ADD_FAILURE() << "a write to a read-only register was acknowledged";
  } catch (const LinkError& e) {
    EXPECT_EQ(e.code(), LinkErrc::exception) << e.what();
    EXPECT_EQ(e.device_code(), 2) << e.what();
  }
  EXPECT_EQ(link.read_registers(protocol::reg::magic, 1).front(), protocol::kMagic);
}

}  // namespace cloudrp::drivers::testing
