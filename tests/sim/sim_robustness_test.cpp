// Acceptance: the simulator survives garbage bytes, malformed frames, clients that
// vanish mid-request and 20 clients at once, and answers unmapped reads with Modbus
// exceptions, not silence. Each test ends by checking the sim still serves correctly.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>

#include <atomic>
#include <barrier>
#include <random>
#include <thread>

#include "drivers/machine_client.h"
#include "sim/modbus_pdu.h"
#include "tests/support/sim_harness.h"

namespace cloudrp::testing {
namespace {

using drivers::LinkErrc;
using drivers::LinkError;

int connect_tcp(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  timeval tv{5 * slow_factor(), 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  return fd;
}

void send_bytes(int fd, const std::vector<std::uint8_t>& b) {
  [[maybe_unused]] ssize_t n = ::send(fd, b.data(), b.size(), MSG_NOSIGNAL);
}

std::vector<std::uint8_t> recv_some(int fd) {
  std::vector<std::uint8_t> b(300);
  const ssize_t n = ::recv(fd, b.data(), b.size(), 0);
  b.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  return b;
}

void expect_serves(const std::string& uri) {
  auto link = drivers::open_link(uri, {2000 * slow_factor(), 3});
  EXPECT_EQ(drivers::MachineClient(*link).identify().magic, protocol::kMagic);
}

TEST(SimRobustness, UnmappedReadsGetExceptionReplies) {
  TempDir dir;
  SimProcess sim(dir.path, "sim-variable", "tcp://127.0.0.1:0");
  auto link = drivers::open_link(sim.address(), {2000, 1});
  // the first address past the readable block (51 since 1.2), a read running past it, ...
  for (auto [addr, count] : {std::pair<int, int>{protocol::reg::readable_end, 1}, {45, 10}, {0x80, 1}, {0x100, 4}, {65000, 100}}) {
    try {
      link->read_registers(static_cast<std::uint16_t>(addr), static_cast<std::uint16_t>(count));
      ADD_FAILURE() << addr;
    } catch (const LinkError& e) {
      EXPECT_EQ(e.code(), LinkErrc::exception) << e.what();
      EXPECT_EQ(e.device_code(), 2) << e.what();
    }
  }
  const std::uint16_t v = 1;
  try {
    link->write_registers(0, std::span(&v, 1));  // read-only
    FAIL();
  } catch (const LinkError& e) {
    EXPECT_EQ(e.device_code(), 2);
  }
  // An unknown function, raw: exception 1, right transaction id.
  const int fd = connect_tcp(sim.port());
  send_bytes(fd, {0x12, 0x34, 0, 0, 0, 2, 1, 0x2B});
  EXPECT_EQ(recv_some(fd), (std::vector<std::uint8_t>{0x12, 0x34, 0, 0, 0, 3, 1, 0xAB, 1}));
  ::close(fd);
}

TEST(SimRobustness, GarbageBytesOnTcpDoNotKillIt) {
  TempDir dir;
  SimProcess sim(dir.path, "sim-variable", "tcp://127.0.0.1:0");
  std::mt19937 rng(11);
  // A well-behaved client stays connected throughout.
  auto steady = drivers::open_link(sim.address(), {2000 * slow_factor(), 3});
  for (int round = 0; round < 30; ++round) {
    const int fd = connect_tcp(sim.port());
    ASSERT_GE(fd, 0);
    std::vector<std::uint8_t> junk(1 + rng() % 600);
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
    if (round % 3 == 0) junk[2] = junk[3] = 0;  // looks like MBAP, length is anything
    send_bytes(fd, junk);
    recv_some(fd);  // an exception reply, or the sim hangs up on it
    ::close(fd);
    EXPECT_EQ(drivers::MachineClient(*steady).identify().magic, protocol::kMagic);
  }
  // Malformed frames with a valid header: exception 3, connection kept.
  const int fd = connect_tcp(sim.port());
  send_bytes(fd, {0, 1, 0, 0, 0, 4, 1, 0x03, 0, 0});  // read without a count
  EXPECT_EQ(recv_some(fd), (std::vector<std::uint8_t>{0, 1, 0, 0, 0, 3, 1, 0x83, 3}));
  send_bytes(fd, {0, 2, 0, 0, 0, 6, 1, 0x03, 0, 0, 0, 1});
  EXPECT_EQ(recv_some(fd).size(), 11u);
  ::close(fd);
  EXPECT_TRUE(sim.child().running());
  expect_serves(sim.address());
}

TEST(SimRobustness, TwentyClientsAtOnce) {
  TempDir dir;
  SimProcess sim(dir.path, "sim-variable", "tcp://127.0.0.1:0");
  constexpr int kClients = 20;
  std::barrier all_connected(kClients);
  std::atomic<int> good{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kClients; ++t)
    threads.emplace_back([&] {
      try {
        auto link = drivers::open_link(sim.address(), {5000 * slow_factor(), 3});
        drivers::MachineClient m(*link);
        m.identify();
        all_connected.arrive_and_wait();  // all 20 connections open at the same time
        for (int i = 0; i < 25; ++i) {
          const auto id = m.identify();
          const auto s = m.status();
          if (id.magic == protocol::kMagic && id.max_thickness_um == 1000 &&
              s.state == protocol::MachineState::idle)
            ++good;
        }
      } catch (const std::exception& e) {
        ADD_FAILURE() << e.what();
        all_connected.arrive_and_drop();
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(good.load(), kClients * 25);
  EXPECT_TRUE(sim.child().running());
}

TEST(SimRobustness, ClientsThatVanishMidRequest) {
  TempDir dir;
  SimProcess sim(dir.path, "sim-variable", "tcp://127.0.0.1:0", {"--layer-time-ms", "5"});
  // Half a frame, then gone.
  for (int i = 0; i < 10; ++i) {
    int fd = connect_tcp(sim.port());
    send_bytes(fd, {0, 9, 0, 0, 0, 6, 1, 0x03});
    ::close(fd);
    // A full request, gone before the answer (RST on close).
    fd = connect_tcp(sim.port());
    linger l{1, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_LINGER, &l, sizeof l);
    send_bytes(fd, {0, 9, 0, 0, 0, 6, 1, 0x03, 0, 0, 0, 19});
    ::close(fd);
  }
  // One that stalls half-way and stays: others are served meanwhile.
  const int stuck = connect_tcp(sim.port());
  send_bytes(stuck, {0, 9, 0, 0, 0, 6, 1});
  expect_serves(sim.address());
  // A controller vanishes mid-job; the same owner comes back and finishes.
  {
    auto link = drivers::open_link(sim.address(), {2000 * slow_factor(), 3});
    drivers::MachineClient m(*link);
    m.begin_job(5, 5, 2);
  }
  auto link = drivers::open_link(sim.address(), {2000 * slow_factor(), 3});
  drivers::MachineClient m(*link);
  EXPECT_TRUE(m.begin_job(5, 5, 2).resumed);
  ::close(stuck);
  EXPECT_TRUE(sim.child().running());
}

TEST(SimRobustness, GarbageOnTheSerialLinesDoesNotKillIt) {
  TempDir dir;
  PtyPair rtu(dir.path, "rtu"), line(dir.path, "line");
  SimProcess a(dir.path, "sim-variable", "rtu://" + rtu.b() + "?baud=115200", {}, "state-rtu");
  SimProcess b(dir.path, "sim-variable", "serial://" + line.b() + "?baud=115200", {}, "state-line");
  std::mt19937 rng(5);
  for (const std::string& dev : {rtu.a(), line.a()}) {
    const int fd = ::open(dev.c_str(), O_RDWR | O_NOCTTY);
    ASSERT_GE(fd, 0);
    for (int i = 0; i < 20; ++i) {
      std::string junk(1 + rng() % 700, 0);
      for (auto& c : junk) c = static_cast<char>(rng());
      if (i % 4 == 0) junk += "\n";
      [[maybe_unused]] ssize_t n = ::write(fd, junk.data(), junk.size());
    }
    ::close(fd);
  }
  expect_serves("rtu://" + rtu.a() + "?baud=115200");
  expect_serves("serial://" + line.a() + "?baud=115200");
  EXPECT_TRUE(a.child().running());
  EXPECT_TRUE(b.child().running());
}

// Modbus RTU function 16 (write multiple registers) of begin_job (owner 7, job 0xabcd,
// 3 layers) to the command block, addressed to `slave`, CRC appended.
std::vector<std::uint8_t> begin_job_frame(std::uint8_t slave) {
  const std::vector<std::uint16_t> words{1, 0, 0, 0, 7, 0, 0, 0, 0xabcd, 0, 3};
  std::vector<std::uint8_t> f{slave, 0x10, 0x00, 0x80, 0x00, static_cast<std::uint8_t>(words.size()),
                              static_cast<std::uint8_t>(2 * words.size())};
  for (std::uint16_t w : words) {
    f.push_back(static_cast<std::uint8_t>(w >> 8));
    f.push_back(static_cast<std::uint8_t>(w & 0xFF));
  }
  const std::uint16_t crc = sim::modbus_crc16(f);
  f.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  f.push_back(static_cast<std::uint8_t>(crc >> 8));
  return f;
}

TEST(SimRobustness, AnRtuBroadcastNeverChangesAJob) {
  TempDir dir;
  PtyPair rtu(dir.path, "rtu");
  SimProcess sim(dir.path, "sim-variable", "rtu://" + rtu.b() + "?baud=115200", {}, "state-rtu");
  const std::string uri = "rtu://" + rtu.a() + "?baud=115200";
  auto state = [&] {
    auto link = drivers::open_link(uri, {2000 * slow_factor(), 3});
    return drivers::MachineClient(*link).status();
  };
  const int fd = ::open(rtu.a().c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd, 0);
  const auto broadcast = begin_job_frame(0);
  ASSERT_EQ(::write(fd, broadcast.data(), broadcast.size()), static_cast<ssize_t>(broadcast.size()));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ::close(fd);
  const auto after = state();  // read after the broadcast, on the same line
  EXPECT_EQ(after.job_id, 0u) << "a broadcast began a job";
  EXPECT_EQ(after.state, drivers::MachineState::idle);
  // The same frame to the machine's own address (1) does begin the job: the bytes were right.
  const int fd1 = ::open(rtu.a().c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd1, 0);
  const auto addressed = begin_job_frame(1);
  ASSERT_EQ(::write(fd1, addressed.data(), addressed.size()), static_cast<ssize_t>(addressed.size()));
  std::vector<std::uint8_t> reply;  // function 16's answer: 8 bytes
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10 * slow_factor());
  while (reply.size() < 8 && std::chrono::steady_clock::now() < deadline) {
    pollfd p{fd1, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    std::uint8_t buf[64];
    const ssize_t n = ::read(fd1, buf, sizeof buf);
    if (n > 0) reply.insert(reply.end(), buf, buf + n);
  }
  ::close(fd1);
  ASSERT_EQ(reply.size(), 8u);
  EXPECT_EQ(reply[0], 1);
  EXPECT_EQ(reply[1], 0x10);
  const auto begun = state();
  EXPECT_EQ(begun.job_id, 0xabcdu);
  EXPECT_EQ(begun.state, drivers::MachineState::receiving);
  EXPECT_TRUE(sim.child().running());
}

TEST(SimRobustness, IdleConnectionsAtTheCapCannotLockTheOwnerOut) {
  // 64 connections (the cap) opened and left idle: the job's owner still gets in, and
  // the connection idle longest is the one closed for it.
  TempDir dir;
  SimProcess sim(dir.path, "sim-variable", "tcp://127.0.0.1:0");
  std::vector<int> idle;
  for (int i = 0; i < 64; ++i) {
    idle.push_back(connect_tcp(sim.port()));
    ASSERT_GE(idle.back(), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // accepted in this order
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // all accepted
  {
    auto link = drivers::open_link(sim.address(), {2000 * slow_factor(), 3});
    drivers::MachineClient m(*link);
    EXPECT_EQ(m.identify().magic, protocol::kMagic);
    EXPECT_FALSE(m.begin_job(0x77, 0x55, 2).resumed);
  }
  pollfd p{idle.front(), POLLIN, 0};
  ASSERT_EQ(::poll(&p, 1, 5000 * slow_factor()), 1) << "the oldest idle connection is still open";
  char c;
  EXPECT_EQ(::recv(idle.front(), &c, 1, 0), 0);  // closed by the sim
  for (int fd : idle) ::close(fd);
  EXPECT_TRUE(sim.child().running());
}

}  // namespace
}  // namespace cloudrp::testing
