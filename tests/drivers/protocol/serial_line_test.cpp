#include "drivers/protocol/serial_line.h"

#include <gtest/gtest.h>

#include <map>
#include <random>

namespace cloudrp::protocol::serial_line {
namespace {

// A device that counts what it executes.
class CountingDevice : public RegisterDevice {
 public:
  ReadReply read(std::uint64_t, std::uint16_t address, std::uint16_t count) override {
    ++reads;
    if (address >= 100) return {DeviceException::illegal_data_address, {}};
    ReadReply r;
    for (std::uint16_t i = 0; i < count; ++i) r.values.push_back(regs[address + i]);
    return r;
  }
  DeviceException write(std::uint64_t, std::uint16_t address,
                        std::span<const std::uint16_t> v) override {
    ++writes;
    for (std::size_t i = 0; i < v.size(); ++i) regs[address + i] += v[i];  // NOT idempotent
    return DeviceException::none;
  }
  std::map<int, std::uint16_t> regs;
  int reads = 0, writes = 0;
};

std::string strip(std::string s) {
  if (!s.empty() && s.back() == '\n') s.pop_back();
  return s;
}

Request write_req(std::uint32_t seq, std::uint16_t addr, std::vector<std::uint16_t> v) {
  Request r;
  r.kind = Request::Kind::write;
  r.seq = seq;
  r.address = addr;
  r.values = std::move(v);
  return r;
}
Request read_req(std::uint32_t seq, std::uint16_t addr, std::uint16_t count) {
  Request r;
  r.seq = seq;
  r.address = addr;
  r.count = count;
  return r;
}

TEST(SerialLine, TheDocumentedExampleLines) {
  EXPECT_EQ(strip(format_request(read_req(1, 0, 19))).substr(0, 9), "N1 R 0 19");
  const std::string w = format_request(write_req(2, 128, {0x0003, 0xabcd}));
  EXPECT_EQ(w.substr(0, w.find(" *")), "N2 W 128 0003 abcd");
  EXPECT_EQ(w.back(), '\n');
  EXPECT_EQ(w.size(), std::string("N2 W 128 0003 abcd *12345678\n").size());
}

TEST(SerialLine, RequestsAndRepliesRoundTrip) {
  const Request w = write_req(77, 256, {1, 0xFFFF, 0x1234});
  const auto pw = parse_request(strip(format_request(w)));
  ASSERT_TRUE(pw);
  EXPECT_EQ(pw->kind, Request::Kind::write);
  EXPECT_EQ(pw->seq, 77u);
  EXPECT_EQ(pw->values, w.values);
  Request s;
  s.kind = Request::Kind::sync;
  s.nonce = 0xDEADBEEF;
  EXPECT_EQ(parse_request(strip(format_request(s)))->nonce, 0xDEADBEEFu);

  const Reply ok{Reply::Kind::ok, 9, {5, 6}, 0, {}, 0};
  const auto pok = parse_reply(strip(format_reply(ok)));
  ASSERT_TRUE(pok);
  EXPECT_EQ(pok->values, ok.values);
  const Reply ex{Reply::Kind::exception, 9, {}, 2, "illegal data address", 0};
  const auto pex = parse_reply(strip(format_reply(ex)));
  ASSERT_TRUE(pex);
  EXPECT_EQ(pex->code, 2);
  EXPECT_EQ(pex->text, "illegal data address");
  EXPECT_EQ(parse_reply(strip(format_reply({Reply::Kind::resend, 4, {}, 0, {}, 0})))->seq, 4u);
}

TEST(SerialLine, EverySingleByteCorruptionIsDetected) {
  const std::string line = strip(format_request(write_req(12, 256, {1, 2, 3, 4, 5})));
  for (std::size_t i = 0; i < line.size(); ++i)
    for (int bit = 0; bit < 8; ++bit) {
      std::string bad = line;
      bad[i] = static_cast<char>(bad[i] ^ (1 << bit));
      EXPECT_FALSE(parse_request(bad)) << i << ":" << bit;
    }
}

TEST(SerialLine, DeviceExecutesEachLineOnceAndInOrder) {
  CountingDevice dev;
  SerialLineDevice d(dev, 1);
  const std::string l1 = strip(format_request(write_req(1, 10, {5})));
  const std::string l2 = strip(format_request(write_req(2, 10, {7})));
  const std::string l3 = strip(format_request(write_req(3, 10, {1})));
  const std::string r1 = d.handle_line(l1);
  EXPECT_EQ(parse_reply(strip(r1))->kind, Reply::Kind::ok);
  // Duplicate of line 1 (the host lost the reply): same reply, not executed again.
  EXPECT_EQ(d.handle_line(l1), r1);
  EXPECT_EQ(dev.regs[10], 5);
  // A skip: line 3 before line 2 -> resend 2, nothing executed.
  auto rs = parse_reply(strip(d.handle_line(l3)));
  EXPECT_EQ(rs->kind, Reply::Kind::resend);
  EXPECT_EQ(rs->seq, 2u);
  EXPECT_EQ(dev.writes, 1);
  d.handle_line(l2);
  d.handle_line(l2);
  d.handle_line(l3);
  EXPECT_EQ(dev.regs[10], 13);
  EXPECT_EQ(dev.writes, 3);
  // An old line: resend next, nothing executed.
  EXPECT_EQ(parse_reply(strip(d.handle_line(l1)))->seq, 4u);
  EXPECT_EQ(dev.writes, 3);
}

TEST(SerialLine, GarbageAndCorruptLinesAskForAResend) {
  CountingDevice dev;
  SerialLineDevice d(dev, 1);
  for (const char* g : {"hello", "N1 W 10 5 *00000000", "\x01\x02\xff", "ok N1 *abcdefgh", "N1"}) {
    const auto r = parse_reply(strip(d.handle_line(g)));
    ASSERT_TRUE(r) << g;
    EXPECT_EQ(r->kind, Reply::Kind::resend);
    EXPECT_EQ(r->seq, 1u);
  }
  EXPECT_EQ(d.handle_line(""), "");
  EXPECT_EQ(parse_reply(strip(d.handle_line("x", /*overlong=*/true)))->kind, Reply::Kind::resend);
  EXPECT_EQ(dev.reads + dev.writes, 0);
}

TEST(SerialLine, AReusedNumberWithOtherContentIsRefusedNotExecuted) {
  CountingDevice dev;
  SerialLineDevice d(dev, 1);
  d.handle_line(strip(format_request(write_req(1, 10, {5}))));
  const auto r = parse_reply(strip(d.handle_line(strip(format_request(write_req(1, 10, {6}))))));
  EXPECT_EQ(r->kind, Reply::Kind::exception);
  EXPECT_EQ(dev.regs[10], 5);
}

TEST(SerialLine, OnlyANewSyncNonceRestartsNumbering) {
  CountingDevice dev;
  SerialLineDevice d(dev, 1);
  Request s;
  s.kind = Request::Kind::sync;
  s.nonce = 11;
  const std::string sync = strip(format_request(s));
  EXPECT_EQ(parse_reply(strip(d.handle_line(sync)))->kind, Reply::Kind::sync);
  d.handle_line(strip(format_request(write_req(1, 10, {1}))));
  d.handle_line(strip(format_request(write_req(2, 10, {1}))));
  // A stale copy of the same sync must not rewind the device: line 2 stays executed.
  d.handle_line(sync);
  EXPECT_EQ(d.last_executed(), 2u);
  d.handle_line(strip(format_request(write_req(2, 10, {1}))));
  EXPECT_EQ(dev.regs[10], 2);
  s.nonce = 12;
  d.handle_line(strip(format_request(s)));
  EXPECT_EQ(d.last_executed(), 0u);
}

TEST(SerialLine, ExceptionsAreRepliedAndCounted) {
  CountingDevice dev;
  SerialLineDevice d(dev, 1);
  const auto r = parse_reply(strip(d.handle_line(strip(format_request(read_req(1, 200, 2))))));
  EXPECT_EQ(r->kind, Reply::Kind::exception);
  EXPECT_EQ(r->code, 2);
  EXPECT_EQ(d.last_executed(), 1u);
  EXPECT_EQ(parse_reply(strip(d.handle_line(strip(format_request(read_req(2, 0, 0))))))->code, 3);
}

TEST(LineAssembler, SplitsAStreamAndDropsOverlongLines) {
  LineAssembler a;
  std::vector<std::pair<std::string, bool>> got;
  auto on = [&](std::string_view l, bool o) { got.emplace_back(std::string(l), o); };
  const std::string in = "ab\r\ncd\nef";
  for (char c : in) a.feed(std::span(&c, 1), on);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].first, "ab");
  EXPECT_EQ(got[1].first, "cd");
  std::string huge(kMaxLine * 3, 'x');
  huge += "\nok\n";
  got.clear();
  a.feed(huge, on);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_TRUE(got[0].second);
  EXPECT_EQ(got[1].first, "ok");
}

TEST(SerialLine, RandomNoiseNeverExecutes) {
  CountingDevice dev;
  SerialLineDevice d(dev, 1);
  LineAssembler a;
  std::mt19937 rng(3);
  std::string noise(200000, 0);
  for (auto& c : noise) c = static_cast<char>(rng() % 4 == 0 ? '\n' : rng());
  a.feed(noise, [&](std::string_view l, bool o) { d.handle_line(l, o); });
  EXPECT_EQ(dev.reads + dev.writes, 0);
}

TEST(SerialLine, AStaleCopyOfAnOlderSyncCannotRewindTheNumbering) {
  // Host A syncs (nonce 21) and sends line 1; host B (a reopen) syncs (nonce 22) and sends
  // its line 1. A copy of A's sync, delayed on the wire, then arrives, followed by a copy
  // of B's line 1: if the old sync rewound the device, that line would run a second time.
  CountingDevice dev;
  SerialLineDevice d(dev, 1);
  Request a;
  a.kind = Request::Kind::sync;
  a.nonce = 21;
  Request b = a;
  b.nonce = 22;
  const std::string sync_a = strip(format_request(a)), sync_b = strip(format_request(b));
  EXPECT_EQ(parse_reply(strip(d.handle_line(sync_a)))->kind, Reply::Kind::sync);
  d.handle_line(strip(format_request(write_req(1, 10, {1}))));
  EXPECT_EQ(parse_reply(strip(d.handle_line(sync_b)))->kind, Reply::Kind::sync);
  const std::string b1 = strip(format_request(write_req(1, 11, {1})));
  d.handle_line(b1);
  const std::uint64_t executed = d.executed_count();
  ASSERT_EQ(executed, 2u);

  const auto stale = parse_reply(strip(d.handle_line(sync_a)));
  ASSERT_TRUE(stale.has_value());
  EXPECT_EQ(stale->kind, Reply::Kind::resend) << "the old sync was taken";
  EXPECT_EQ(stale->seq, 2u);  // the device still wants B's line 2
  EXPECT_EQ(d.last_executed(), 1u);
  d.handle_line(b1);  // the delayed copy of B's line 1: the cached reply, not run again
  EXPECT_EQ(d.executed_count(), executed);
  EXPECT_EQ(dev.regs[11], 1);
  // B's own sync, repeated, still does not reset; a new nonce does.
  EXPECT_EQ(parse_reply(strip(d.handle_line(sync_b)))->kind, Reply::Kind::sync);
  EXPECT_EQ(d.last_executed(), 1u);
  Request c = a;
  c.nonce = 23;
  EXPECT_EQ(parse_reply(strip(d.handle_line(strip(format_request(c)))))->kind, Reply::Kind::sync);
  EXPECT_EQ(d.last_executed(), 0u);
  // and then neither old one rewinds it
  d.handle_line(strip(format_request(write_req(1, 12, {1}))));
  for (const std::string* old : {&sync_a, &sync_b}) {
    EXPECT_EQ(parse_reply(strip(d.handle_line(*old)))->kind, Reply::Kind::resend);
    EXPECT_EQ(d.last_executed(), 1u);
  }
}

}  // namespace
}  // namespace cloudrp::protocol::serial_line
