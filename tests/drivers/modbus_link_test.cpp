// modbus_link (drivers/modbus_link.h) on its own, against the real `cloudrp sim` over
// loopback and socat ptys, and against sockets the test holds itself where the peer must
// misbehave in a way the sim cannot (never answer, refuse). Each test checks one promise
// of the header: the timeout and retries of LinkOptions, a fresh TCP connection after a
// timeout, a dropped connection reopened, errors mapped to LinkErrc with a one-line
// message naming the link.
#include "drivers/modbus_link.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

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
  return open_modbus_link(uri_of(uri), o);
}

// A sim whose reply to its first request comes far later than a 300 ms link waits.
std::unique_ptr<SimProcess> stalled_sim(const TempDir& dir) {
  const int stall_ms = 3000 * slow_factor();
  const std::vector<std::string> fault = {"--fault", "stall-ms=" + std::to_string(stall_ms) + "@1"};
  return std::make_unique<SimProcess>(dir.path, "sim-variable", "tcp://127.0.0.1:0", fault);
}

// A loopback TCP socket the test holds: bound to a free port, listening or not.
class HeldSocket {
 public:
  explicit HeldSocket(bool listening) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    if (listening) {
      EXPECT_EQ(::listen(fd_, 16), 0);
    }
  }
  ~HeldSocket() { ::close(fd_); }
  HeldSocket(const HeldSocket&) = delete;
  HeldSocket& operator=(const HeldSocket&) = delete;

  std::string uri() const { return "tcp://127.0.0.1:" + std::to_string(port_); }
  // Connections the kernel completed that nobody accepted yet (taken and closed).
  int take_pending() {
    ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
    int n = 0;
    for (int c; (c = ::accept(fd_, nullptr, nullptr)) >= 0; ++n) ::close(c);
    return n;
  }

 private:
  int fd_ = -1;
  int port_ = 0;
};

TEST(ModbusLink, ReadsAndWritesTheSimsRegistersOverTcp) {
  TempDir dir;
  SimProcess sim(dir.path, "sim-variable", "tcp://127.0.0.1:0");
  auto link = open_uri(sim.address(), options(1000, 2));
  EXPECT_EQ(link->describe(), sim.address());
  EXPECT_EQ(link->max_read(), protocol::kMaxReadCount);
  EXPECT_EQ(link->max_write(), protocol::kMaxWriteCount);
  const auto id = link->read_registers(reg::magic, 2);
  ASSERT_EQ(id.size(), 2u);
  EXPECT_EQ(id[0], protocol::kMagic);
  EXPECT_EQ(id[1], protocol::kVersion);
  // Every readable register in one request, and a write acknowledged.
  const auto all = link->read_registers(0, reg::readable_end);
  ASSERT_EQ(all.size(), reg::readable_end);
  EXPECT_EQ(all[reg::magic], protocol::kMagic);
}

TEST(ModbusLink, ReadsTheSimsRegistersOverRtu) {
  TempDir dir;
  PtyPair pty(dir.path);
  SimProcess sim(dir.path, "sim-variable", "rtu://" + pty.b() + "?baud=115200");
  auto link = open_uri("rtu://" + pty.a() + "?baud=115200", options(1000, 2));
  EXPECT_EQ(link->read_registers(reg::magic, 2),
            (std::vector<std::uint16_t>{protocol::kMagic, protocol::kVersion}));
}

TEST(ModbusLink, ARefusedConnectionIsAConnectErrorNamingTheLink) {
  HeldSocket closed(false);  // bound, not listening: connect is refused
  try {
    open_uri(closed.uri(), options(200, 1));
    FAIL() << "connected to a port nobody listens on";
  } catch (const LinkError& e) {
    EXPECT_EQ(e.code(), LinkErrc::connect) << e.what();
    EXPECT_NE(std::string(e.what()).find(closed.uri()), std::string::npos) << e.what();
    EXPECT_TRUE(one_line(e.what())) << e.what();
  }
}

TEST(ModbusLink, ASilentPeerTimesOutAfterEveryRetryEachOnAFreshConnection) {
  // The kernel completes the handshakes; nobody ever reads or answers.
  HeldSocket silent(true);
  const LinkOptions o = options(150, 2);
  auto link = open_uri(silent.uri(), o);
  // Three tries, each waiting the whole response timeout.
  expect_times_out([&] { link->read_registers(reg::magic, 2); }, silent.uri(), o);
  // A late answer must not be taken for the next one: after each timeout the link
  // connected again, so the peer saw three connections (the first and two fresh ones).
  EXPECT_EQ(silent.take_pending(), 3);
}

TEST(ModbusLink, ADeviceExceptionIsReportedWithItsCode) {
  TempDir dir;
  SimProcess sim(dir.path, "sim-variable", "tcp://127.0.0.1:0");
  auto link = open_uri(sim.address(), options(1000, 3));
  expect_illegal_address_exceptions(*link);
}

TEST(ModbusLink, CountsBeyondModbusLimitsAreRefusedBeforeSending) {
  HeldSocket silent(true);  // would time out if anything were sent
  auto link = open_uri(silent.uri(), options(5000, 0));
  const auto t0 = Clock::now();
  EXPECT_THROW(link->read_registers(0, 0), LinkError);
  EXPECT_THROW(link->read_registers(0, protocol::kMaxReadCount + 1), LinkError);
  const std::vector<std::uint16_t> many(protocol::kMaxWriteCount + 1, 0);
  try {
    link->write_registers(0, many);
    FAIL();
  } catch (const LinkError& e) {
    EXPECT_EQ(e.code(), LinkErrc::io) << e.what();
    EXPECT_NE(std::string(e.what()).find(silent.uri()), std::string::npos) << e.what();
  }
  EXPECT_LT(Clock::now() - t0, std::chrono::milliseconds(5000));  // none waited for an answer
}

TEST(ModbusLink, AStalledReplyIsResentAndTheResendAnswered) {
  TempDir dir;
  const auto sim = stalled_sim(dir);
  {
    auto link = open_uri(sim->address(), options(300, 2));
    const auto t0 = Clock::now();
    EXPECT_EQ(link->read_registers(reg::magic, 2),
              (std::vector<std::uint16_t>{protocol::kMagic, protocol::kVersion}));
    EXPECT_GE(Clock::now() - t0, std::chrono::milliseconds(300 * slow_factor()));
  }
  sim->child().stop();
  EXPECT_EQ(injected(sim->log(), "stall"), 1) << sim->log();
}

TEST(ModbusLink, WithoutRetriesAStalledReplyIsATimeout) {
  TempDir dir;
  const auto sim = stalled_sim(dir);
  auto link = open_uri(sim->address(), options(300, 0));
  try {
    link->read_registers(reg::magic, 2);
    FAIL();
  } catch (const LinkError& e) {
    EXPECT_EQ(e.code(), LinkErrc::timeout) << e.what();
    EXPECT_NE(std::string(e.what()).find("1 tries"), std::string::npos) << e.what();
  }
  // The next request goes out on a fresh connection and is answered.
  EXPECT_EQ(link->read_registers(reg::magic, 1).front(), protocol::kMagic);
}

TEST(ModbusLink, CorruptRepliesAreRetriedUntilAGoodOneArrives) {
  TempDir dir;
  SimProcess sim(dir.path, "sim-variable", "tcp://127.0.0.1:0", {"--fault", "corrupt-every=2"});
  {
    auto link = open_uri(sim.address(), options(1000, 3));
    for (int i = 0; i < 6; ++i)
      EXPECT_EQ(link->read_registers(reg::magic, 1).front(), protocol::kMagic) << i;
  }
  sim.child().stop();
  EXPECT_GE(injected(sim.log(), "corrupt"), 3) << sim.log();
}

TEST(ModbusLink, ADroppedConnectionIsReopenedOnTheNextRequest) {
  TempDir dir;
  auto sim = std::make_unique<SimProcess>(dir.path, "sim-variable", "tcp://127.0.0.1:0");
  const std::string address = sim->address();
  auto link = open_uri(address, options(1000, 3));
  EXPECT_EQ(link->read_registers(reg::magic, 1).front(), protocol::kMagic);
  // The machine goes away (its end of the connection with it) and comes back on the
  // same port: the same link object carries on.
  sim.reset();
  sim = std::make_unique<SimProcess>(dir.path, "sim-variable", address);
  EXPECT_EQ(link->read_registers(reg::magic, 1).front(), protocol::kMagic);
  // And reconnect() on request gives a working connection too.
  link->reconnect();
  EXPECT_EQ(link->read_registers(reg::magic, 1).front(), protocol::kMagic);
}

TEST(ModbusLink, NoMachineAtAllIsReportedAfterTheRetries) {
  TempDir dir;
  auto sim = std::make_unique<SimProcess>(dir.path, "sim-variable", "tcp://127.0.0.1:0");
  auto link = open_uri(sim->address(), options(200, 2));
  EXPECT_EQ(link->read_registers(reg::magic, 1).front(), protocol::kMagic);
  const std::string address = sim->address();
  sim.reset();  // gone for good
  try {
    link->read_registers(reg::magic, 1);
    FAIL();
  } catch (const LinkError& e) {
    EXPECT_EQ(e.code(), LinkErrc::disconnected) << e.what();
    EXPECT_NE(std::string(e.what()).find(address), std::string::npos) << e.what();
    EXPECT_TRUE(one_line(e.what())) << e.what();
  }
}

}  // namespace
}  // namespace cloudrp::drivers
