// serial_line_link (drivers/serial_line_link.h) on its own, against the real `cloudrp sim`
// over socat pty pairs: the sync on open, a silent device timing out after the retries,
// corrupt replies resent, a restarted device (which lost the numbering) synced again,
// device exceptions reported with their code.
#include "drivers/serial_line_link.h"

#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "drivers/protocol/register_map.h"
#include "tests/drivers/link_test_support.h"
#include "tests/support/sim_harness.h"

namespace cloudrp::drivers {
namespace {

using namespace cloudrp::testing;
using namespace cloudrp::drivers::testing;
namespace reg = protocol::reg;

std::unique_ptr<Link> open_uri(const std::string& uri, const LinkOptions& o) {
  return open_serial_line_link(uri_of(uri), o);
}

struct Rig {
  explicit Rig(std::vector<std::string> faults = {}) : pty(dir.path) {
    sim = std::make_unique<SimProcess>(dir.path, "sim-variable", server(), faults);
  }
  std::string server() const { return "serial://" + pty.b() + "?baud=115200"; }
  std::string client() const { return "serial://" + pty.a() + "?baud=115200"; }
  TempDir dir;
  PtyPair pty;
  std::unique_ptr<SimProcess> sim;
};

TEST(SerialLineLink, ReadsAndWritesTheSimsRegisters) {
  Rig rig;
  auto link = open_uri(rig.client(), options(1000, 2));
  EXPECT_NE(link->describe().find(rig.pty.a()), std::string::npos) << link->describe();
  EXPECT_EQ(link->read_registers(reg::magic, 2),
            (std::vector<std::uint16_t>{protocol::kMagic, protocol::kVersion}));
  const auto all = link->read_registers(0, reg::readable_end);
  ASSERT_EQ(all.size(), reg::readable_end);
  EXPECT_EQ(all[reg::magic], protocol::kMagic);
  EXPECT_GE(link->max_read(), reg::readable_end);
  EXPECT_GE(link->max_write(), 1);
}

TEST(SerialLineLink, ASilentDeviceTimesOutTheSyncAfterTheRetries) {
  TempDir dir;
  PtyPair pty(dir.path);  // nobody on the machine's end
  const LinkOptions o = options(150, 2);
  expect_times_out([&] { open_uri("serial://" + pty.a(), o); }, pty.a(), o);
}

TEST(SerialLineLink, AMissingDeviceIsAConnectErrorNamingIt) {
  TempDir dir;
  const std::string dev = (dir.path / "no-such-tty").string();
  try {
    open_uri("serial://" + dev, options(150, 0));
    FAIL();
  } catch (const LinkError& e) {
    EXPECT_EQ(e.code(), LinkErrc::connect) << e.what();
    EXPECT_NE(std::string(e.what()).find(dev), std::string::npos) << e.what();
    EXPECT_TRUE(one_line(e.what())) << e.what();
  }
}

TEST(SerialLineLink, CorruptRepliesAreResentUntilAGoodOneArrives) {
  Rig rig({"--fault", "corrupt-every=2"});
  {
    auto link = open_uri(rig.client(), options(1000, 3));
    for (int i = 0; i < 6; ++i)
      EXPECT_EQ(link->read_registers(reg::magic, 1).front(), protocol::kMagic) << i;
  }
  rig.sim->child().stop();
  EXPECT_GE(injected(rig.sim->log(), "corrupt"), 3) << rig.sim->log();
}

TEST(SerialLineLink, ARestartedDeviceIsSyncedAgainAndAnswers) {
  Rig rig;
  auto link = open_uri(rig.client(), options(1000, 3));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(link->read_registers(reg::magic, 1).front(), protocol::kMagic);
  // The machine restarts on the same line: it no longer knows the link's numbering.
  rig.sim.reset();
  rig.sim = std::make_unique<SimProcess>(rig.dir.path, "sim-variable", rig.server());
  EXPECT_EQ(link->read_registers(reg::magic, 2),
            (std::vector<std::uint16_t>{protocol::kMagic, protocol::kVersion}));
  link->reconnect();
  EXPECT_EQ(link->read_registers(reg::magic, 1).front(), protocol::kMagic);
}

TEST(SerialLineLink, ADeviceExceptionIsReportedWithItsCode) {
  Rig rig;
  auto link = open_uri(rig.client(), options(1000, 3));
  expect_illegal_address_exceptions(*link);
}

}  // namespace
}  // namespace cloudrp::drivers
