// The job protocol end to end in one process: MachineClient over the in-process link
// against the simulated machine (the same SimMachine every transport serves).
#include "drivers/machine_client.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>

#include "config/machine_profile.h"
#include "drivers/in_process_link.h"
#include "drivers/protocol/crc32.h"
#include "sim/faulty_device.h"
#include "sim/sim_machine.h"
#include "tests/drivers/job_fixture.h"
#include "tests/support/sim_harness.h"

namespace cloudrp::drivers {
namespace {

using protocol::MachineState;
using protocol::Result;
using ::testing::HasSubstr;
using namespace cloudrp::testing;

config::MachineProfile profile(const std::string& name) {
  return config::load_profile(SimProcess::profile_path(name));
}

struct Rig {
  explicit Rig(const std::string& prof = "sim-variable", int layer_ms = 5, int queue = 8,
               std::int64_t error_at = -1)
      : prof_(profile(prof)) {
    sim::SimOptions o;
    o.state_dir = dir.path / "state";
    o.layer_time_ms = layer_ms;
    o.queue_capacity = static_cast<std::uint16_t>(queue);
    o.error_at = error_at;
    machine = std::make_unique<sim::SimMachine>(prof_, o);
    link = open_in_process_link(*machine);
  }
  TempDir dir;
  config::MachineProfile prof_;
  std::unique_ptr<sim::SimMachine> machine;
  std::unique_ptr<Link> link;
};

Result refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const DeviceError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    return e.result();
  }
  ADD_FAILURE() << "no DeviceError";
  return Result::ok;
}

TEST(MachineClient, IdentifyReportsTheProfile) {
  Rig rig("sim-fixed");
  MachineClient m(*rig.link);
  const MachineIdentity id = m.identify();
  EXPECT_EQ(id.magic, protocol::kMagic);
  EXPECT_EQ(id.version, 0x0103);
  EXPECT_FALSE(id.variable());
  EXPECT_EQ(id.min_thickness_um, 200u);
  EXPECT_EQ(id.max_thickness_um, 200u);
  EXPECT_EQ(id.envelope_um[2], 200000u);
  EXPECT_TRUE(id.capabilities & protocol::cap::simulated);
  const MachineStatus s = m.status();
  EXPECT_EQ(s.state, MachineState::idle);
  EXPECT_FALSE(s.has_committed);
  EXPECT_EQ(s.chunk_words, protocol::kChunkData);
}

TEST(MachineClient, ADeviceThatIsNotAnRpMachineIsRefused) {
  class Zeros : public protocol::RegisterDevice {
    protocol::ReadReply read(std::uint64_t, std::uint16_t, std::uint16_t n) override {
      return {protocol::DeviceException::none, std::vector<std::uint16_t>(n, 0)};
    }
    protocol::DeviceException write(std::uint64_t, std::uint16_t,
                                    std::span<const std::uint16_t>) override {
      return protocol::DeviceException::none;
    }
  } zeros;
  auto link = open_in_process_link(zeros, "plc");
  try {
    MachineClient(*link).identify();
    FAIL();
  } catch (const DeviceError& e) {
    EXPECT_THAT(e.what(), HasSubstr("inproc://plc: not an RP machine"));
  }
}

// A protocol 1.0 machine: the sim with version 1.0 and no register 44 (exception 2).
class Version10 : public protocol::RegisterDevice {
 public:
  explicit Version10(protocol::RegisterDevice& d) : d_(d) {}
  protocol::ReadReply read(std::uint64_t c, std::uint16_t a, std::uint16_t n) override {
    if (a + n > protocol::reg::pause_cause) return {protocol::DeviceException::illegal_data_address, {}};
    auto r = d_.read(c, a, n);
    if (a <= protocol::reg::version && a + n > protocol::reg::version)
      r.values[protocol::reg::version - a] = 0x0100;
    return r;
  }
  protocol::DeviceException write(std::uint64_t c, std::uint16_t a,
                                  std::span<const std::uint16_t> v) override {
    return d_.write(c, a, v);
  }

 private:
  protocol::RegisterDevice& d_;
};

TEST(MachineClient, ReadsThePauseCauseWhereTheProtocolHasIt) {
  Rig rig;
  MachineClient m(*rig.link);
  m.begin_job(0xABC, 42, 3);
  m.pause();
  EXPECT_EQ(m.status().pause_cause, protocol::PauseCause::command);
  rig.machine->panel_pause();
  EXPECT_EQ(MachineClient(*rig.link).status().pause_cause, protocol::PauseCause::panel);  // no identify first
  // A 1.0 machine does not say, and its status still reads.
  Version10 old(*rig.machine);
  auto link10 = open_in_process_link(old, "old");
  MachineClient c10(*link10);
  EXPECT_EQ(c10.identify().version, 0x0100);
  const MachineStatus s = c10.status();
  EXPECT_EQ(s.state, MachineState::paused);
  EXPECT_FALSE(s.pause_cause.has_value());
  EXPECT_FALSE(MachineClient(*link10).status().pause_cause.has_value());
}

// A protocol 1.1 machine: version 1.1, and registers 27..30 show the owner's token itself.
class Version11 : public protocol::RegisterDevice {
 public:
  Version11(protocol::RegisterDevice& d, std::uint64_t token) : d_(d), token_(token) {}
  protocol::ReadReply read(std::uint64_t c, std::uint16_t a, std::uint16_t n) override {
    if (a + n > protocol::reg::store_id) return {protocol::DeviceException::illegal_data_address, {}};
    auto r = d_.read(c, a, n);
    std::uint16_t image[protocol::reg::readable_end] = {};
    image[protocol::reg::version] = 0x0101;
    protocol::put_u64(&image[protocol::reg::owner_fingerprint], token_);
    for (std::uint16_t i = 0; i < r.values.size(); ++i) {
      const int at = a + i;
      if (at == protocol::reg::version || (at >= 27 && at <= 30)) r.values[i] = image[at];
    }
    return r;
  }
  protocol::DeviceException write(std::uint64_t c, std::uint16_t a,
                                  std::span<const std::uint16_t> v) override {
    return d_.write(c, a, v);
  }

 private:
  protocol::RegisterDevice& d_;
  std::uint64_t token_;
};

TEST(MachineClient, TheStatusShowsTheOwnersFingerprintNeverItsToken) {
  Rig rig;
  const std::uint64_t token = 0x5eed5eed12345678ull;
  MachineClient m(*rig.link);
  EXPECT_EQ(m.status().owner_fingerprint, 0u);  // no job
  m.begin_job(0xABC, token, 3);
  // Nothing the machine serves holds the token, in any 4 consecutive registers.
  const auto w = rig.link->read_registers(0, protocol::reg::readable_end);
  for (std::size_t i = 0; i + 4 <= w.size(); ++i) EXPECT_NE(protocol::get_u64(&w[i]), token) << "at " << i;
  EXPECT_EQ(protocol::get_u32(&w[protocol::reg::owner_fingerprint]), protocol::owner_fingerprint(token));
  EXPECT_EQ(protocol::get_u32(&w[protocol::reg::reserved_29]), 0u);
  const MachineStatus s = m.status();
  EXPECT_TRUE(s.owned_by(token));
  EXPECT_FALSE(s.owned_by(token + 1));
  EXPECT_FALSE(s.owned_by(0));
  // A 1.1 machine shows the token; the client keeps only its fingerprint, the same way.
  Version11 old(*rig.machine, token);
  auto link11 = open_in_process_link(old, "old");
  MachineClient c11(*link11);
  EXPECT_EQ(c11.identify().version, 0x0101);
  const MachineStatus s11 = c11.status();
  EXPECT_EQ(s11.owner_fingerprint, protocol::owner_fingerprint(token));
  EXPECT_TRUE(s11.owned_by(token));
  EXPECT_FALSE(s11.owned_by(token ^ 1));
  EXPECT_FALSE(s11.store_id.has_value());  // 1.2's registers are not read from it
  EXPECT_TRUE(s.store_id.has_value());
  EXPECT_EQ(s.jobs_begun, 1u);
}

TEST(MachineClient, BuildsAJobAndLogsEveryLayerOnce) {
  Rig rig;
  MachineClient m(*rig.link);
  const auto layers = ring_payloads(12, 0.05);
  const JobStart js = m.begin_job(0xABCDEF, 42, 12);
  EXPECT_FALSE(js.resumed);
  EXPECT_EQ(js.status.state, MachineState::receiving);
  for (std::uint32_t i = 0; i < 12; ++i) {
    const SendResult r = m.send_layer(i, layers[i]);
    EXPECT_FALSE(r.duplicate);
    EXPECT_EQ(r.crc, protocol::crc32_words(protocol::encode_payload(layers[i])));
  }
  const MachineStatus s = m.wait_for_completed(12, 30000);
  EXPECT_EQ(s.state, MachineState::done);
  EXPECT_EQ(s.last_committed, 11u);
  const auto log = read_lines(rig.dir.path / "state" / "build-log.jsonl");
  ASSERT_EQ(log.size(), 12u);
  for (std::size_t i = 0; i < log.size(); ++i) {
    const auto j = nlohmann::json::parse(log[i]);
    EXPECT_EQ(j["layer"], i);
    EXPECT_NEAR(j["z"].get<double>(), 0.05 * (i + 1), 1e-9);
    EXPECT_NEAR(j["thickness"].get<double>(), 0.05, 1e-9);
    EXPECT_EQ(j["loops"], 2);
    EXPECT_EQ(j["vertices"], 9);  // 4 + 5, closing vertex not counted
  }
}

TEST(MachineClient, AResentLayerIsRecognisedAndNotBuiltTwice) {
  Rig rig("sim-variable", 5);
  MachineClient m(*rig.link);
  const auto layers = ring_payloads(4, 0.1);
  m.begin_job(7, 9, 4);
  m.send_layer(0, layers[0]);
  m.send_layer(1, layers[1]);
  EXPECT_TRUE(m.send_layer(1, layers[1]).duplicate);  // the ack was lost, say
  EXPECT_TRUE(m.send_layer(0, layers[0]).duplicate);
  // Same index, other content: a conflict, never silently accepted.
  EXPECT_EQ(refusal([&] { m.send_layer(1, layers[2]); }), Result::conflict);
  m.send_layer(2, layers[2]);
  m.send_layer(3, layers[3]);
  m.wait_for_completed(4, 30000);
  EXPECT_EQ(read_lines(rig.dir.path / "state" / "build-log.jsonl").size(), 4u);
}

TEST(MachineClient, ACommitOutOfSequenceIsRefusedWithTheExpectedIndex) {
  Rig rig;
  MachineClient m(*rig.link);
  const auto layers = ring_payloads(5, 0.1);
  m.begin_job(7, 9, 5);
  m.send_layer(0, layers[0]);
  try {
    m.send_layer(2, layers[2]);
    FAIL();
  } catch (const DeviceError& e) {
    EXPECT_EQ(e.result(), Result::out_of_sequence);
    EXPECT_EQ(e.detail(), 1u);
    EXPECT_THAT(e.what(), HasSubstr("resend from layer 1"));
  }
  EXPECT_EQ(refusal([&] { m.send_layer(9, layers[4]); }), Result::out_of_sequence);
}

TEST(MachineClient, ASecondControllerCannotTakeOverButTheOwnerCanReattach) {
  Rig rig;
  auto link2 = open_in_process_link(*rig.machine, "second");
  MachineClient a(*rig.link), b(*link2);
  const auto layers = ring_payloads(3, 0.1);
  a.begin_job(100, 1, 3);
  a.send_layer(0, layers[0]);
  EXPECT_EQ(refusal([&] { b.begin_job(200, 2, 3); }), Result::not_owner);
  EXPECT_EQ(refusal([&] { b.begin_job(100, 2, 3); }), Result::not_owner);
  b.set_owner(2);
  EXPECT_EQ(refusal([&] { b.abort(); }), Result::not_owner);
  EXPECT_EQ(refusal([&] { b.send_layer(1, layers[1]); }), Result::not_owner);
  // The owner, on a new connection, resumes where it was.
  auto link3 = open_in_process_link(*rig.machine, "owner-again");
  MachineClient a2(*link3);
  const JobStart js = a2.begin_job(100, 1, 3);
  EXPECT_TRUE(js.resumed);
  EXPECT_EQ(js.status.next_index(), 1u);
  a2.send_layer(1, layers[1]);
  a2.send_layer(2, layers[2]);
  a2.wait_for_completed(3, 30000);
  // Once the job is done, anyone may begin a new one.
  EXPECT_FALSE(b.begin_job(200, 2, 1).resumed);
}

TEST(MachineClient, PauseHoldsTheBuildAndResumeContinues) {
  Rig rig("sim-variable", 30);
  MachineClient m(*rig.link);
  const auto layers = ring_payloads(4, 0.1);
  m.begin_job(5, 5, 4);
  m.pause();
  EXPECT_EQ(m.status().state, MachineState::paused);
  for (std::uint32_t i = 0; i < 4; ++i) m.send_layer(i, layers[i]);
  const MachineStatus held = m.status();
  EXPECT_EQ(held.state, MachineState::paused);
  EXPECT_EQ(held.layers_completed, 0u);
  EXPECT_EQ(held.queue_depth, 4u);
  m.pause();  // idempotent
  m.resume();
  EXPECT_EQ(m.wait_for_completed(4, 30000).state, MachineState::done);
}

TEST(MachineClient, AbortStopsTheJobAndFreesTheMachine) {
  Rig rig("sim-variable", 1000);
  MachineClient m(*rig.link);
  const auto layers = ring_payloads(3, 0.1);
  m.begin_job(5, 5, 3);
  m.send_layer(0, layers[0]);
  m.abort();
  m.abort();  // idempotent
  const MachineStatus s = m.status();
  EXPECT_EQ(s.state, MachineState::aborted);
  EXPECT_EQ(s.queue_depth, 0u);
  EXPECT_EQ(refusal([&] { m.send_layer(1, layers[1]); }), Result::wrong_state);
  auto link2 = open_in_process_link(*rig.machine, "other");
  MachineClient other(*link2);
  EXPECT_FALSE(other.begin_job(6, 6, 1).resumed);
}

TEST(MachineClient, AMachineErrorFaultsTheJobUntilCleared) {
  Rig rig("sim-variable", 5, 8, /*error_at=*/2);
  MachineClient m(*rig.link);
  const auto layers = ring_payloads(4, 0.1);
  m.begin_job(5, 5, 4);
  for (std::uint32_t i = 0; i < 4; ++i) {
    try {
      m.send_layer(i, layers[i]);
    } catch (const DeviceError& e) {
      EXPECT_EQ(e.result(), Result::faulted);
      break;
    }
  }
  try {
    m.wait_for_completed(4, 30000);
    FAIL();
  } catch (const DeviceError& e) {
    EXPECT_EQ(e.result(), Result::faulted);
    EXPECT_EQ(e.machine_error(), protocol::MachineError::recoater_jam);
    EXPECT_THAT(e.what(), HasSubstr("recoater jam"));
  }
  MachineStatus s = m.status();
  EXPECT_EQ(s.state, MachineState::fault);
  EXPECT_EQ(s.layers_completed, 2u);
  EXPECT_EQ(refusal([&] { m.resume(); }), Result::faulted);
  m.clear_fault();
  EXPECT_EQ(m.status().state, MachineState::paused);
  m.resume();
  for (std::uint32_t i = m.status().next_index(); i < 4; ++i) m.send_layer(i, layers[i]);
  s = m.wait_for_completed(4, 30000);
  EXPECT_EQ(s.state, MachineState::done);
  EXPECT_EQ(read_lines(rig.dir.path / "state" / "build-log.jsonl").size(), 4u);
}

TEST(MachineClient, AFullQueueIsWaitedOut) {
  Rig rig("sim-variable", 20, /*queue=*/2);
  MachineClient m(*rig.link);
  const auto layers = ring_payloads(6, 0.1);
  m.begin_job(5, 5, 6);
  for (std::uint32_t i = 0; i < 6; ++i) {
    m.send_layer(i, layers[i]);
    EXPECT_LE(m.status().queue_depth, 2u);
  }
  EXPECT_EQ(m.wait_for_completed(6, 30000).layers_completed, 6u);
}

TEST(MachineClient, LayersTheMachineCannotBuildAreRefused) {
  Rig rig("sim-fixed");
  MachineClient m(*rig.link);
  m.begin_job(5, 5, 3);
  // A fixed 0.2 mm machine refuses a 0.1 mm layer.
  EXPECT_EQ(refusal([&] { m.send_layer(0, ring_payloads(1, 0.1)[0]); }), Result::thickness);
  auto ok = ring_payloads(2, 0.2);
  m.send_layer(0, ok[0]);
  // z must rise.
  EXPECT_EQ(refusal([&] { m.send_layer(1, ok[0]); }), Result::z_order);
  // Above the envelope (200 mm).
  protocol::LayerPayload high = ok[1];
  high.z_top_nm = 250'000'000;
  EXPECT_EQ(refusal([&] { m.send_layer(1, high); }), Result::envelope);
}

TEST(MachineClient, BusyAnswersAreRetried) {
  TempDir dir;
  sim::SimOptions o;
  o.state_dir = dir.path / "state";
  o.layer_time_ms = 1;
  sim::SimMachine machine(profile("sim-variable"), o);
  sim::FaultPlan plan;
  plan.busy_every = 3;
  sim::FaultInjector faults(plan);
  sim::FaultyDevice dev(machine, faults);
  auto link = open_in_process_link(dev);
  MachineClient m(*link);
  const auto layers = ring_payloads(5, 0.1);
  m.identify();
  m.begin_job(1, 1, 5);
  for (std::uint32_t i = 0; i < 5; ++i) EXPECT_FALSE(m.send_layer(i, layers[i]).duplicate);
  m.wait_for_completed(5, 30000);
  EXPECT_EQ(read_lines(dir.path / "state" / "build-log.jsonl").size(), 5u);
}

TEST(MachineClient, ALargeLayerTravelsInManyChunks) {
  Rig rig;
  MachineClient m(*rig.link);
  protocol::LayerPayload p;
  p.z_top_nm = 100'000;
  p.thickness_nm = 100'000;
  std::vector<protocol::Vertex> loop;
  for (int i = 0; i < 5000; ++i)  // a 5000-gon
    loop.push_back({static_cast<std::int32_t>(50e6 + 40e6 * std::cos(i * 2 * std::numbers::pi / 5000)),
                    static_cast<std::int32_t>(50e6 + 40e6 * std::sin(i * 2 * std::numbers::pi / 5000))});
  p.loops.push_back(loop);
  m.begin_job(1, 1, 1);
  const SendResult r = m.send_layer(0, p);
  EXPECT_EQ(r.chunks, (protocol::encoded_words(p) + protocol::kChunkData - 1) / protocol::kChunkData);
  m.wait_for_completed(1, 30000);
  const auto j = nlohmann::json::parse(read_lines(rig.dir.path / "state" / "build-log.jsonl").at(0));
  EXPECT_EQ(j["vertices"], 5000);
}

}  // namespace
}  // namespace cloudrp::drivers
