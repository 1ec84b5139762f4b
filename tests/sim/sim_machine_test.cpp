// The simulated machine as a RegisterDevice: the register map it serves, the writes it
// refuses, and the state it keeps on disk across a restart.
#include "sim/sim_machine.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include <fstream>
#include <set>
#include <sstream>
#include <nlohmann/json.hpp>

#include "drivers/in_process_link.h"
#include "drivers/machine_client.h"
#include "drivers/protocol/crc32.h"
#include "drivers/protocol/durable_io.h"
#include "sim/commit_journal.h"
#include "tests/drivers/job_fixture.h"
#include "tests/support/sim_harness.h"

namespace cloudrp::sim {
namespace {

using namespace cloudrp::testing;
using protocol::DeviceException;
using protocol::MachineState;
namespace reg = protocol::reg;

config::MachineProfile variable() {
  return config::load_profile(SimProcess::profile_path("sim-variable"));
}

SimOptions opts(const TempDir& d, int layer_ms = 1) {
  SimOptions o;
  o.state_dir = d.path / "state";
  o.layer_time_ms = layer_ms;
  return o;
}

TEST(SimMachine, ServesTheIdentityFromTheProfile) {
  TempDir d;
  SimMachine m(variable(), opts(d));
  const auto r = m.read(1, 0, reg::identity_count);
  ASSERT_EQ(r.exception, DeviceException::none);
  EXPECT_EQ(r.values[0], 0x5250);
  EXPECT_EQ(r.values[1], 0x0103);
  EXPECT_TRUE(r.values[2] & protocol::cap::variable_thickness);
  EXPECT_EQ(protocol::get_u32(&r.values[3]), 20u);
  EXPECT_EQ(protocol::get_u32(&r.values[5]), 1000u);
  EXPECT_EQ(protocol::get_u32(&r.values[7]), 1u);
  EXPECT_EQ(protocol::get_u32(&r.values[9]), 250000u);
  EXPECT_EQ(protocol::get_u32(&r.values[13]), 300000u);
  EXPECT_EQ(r.values[15], 0);
  EXPECT_EQ(protocol::get_u32(&r.values[16]), 0u);
  EXPECT_EQ(r.values[18], 0);
}

TEST(SimMachine, UnmappedAndWrongWayAccessGetsException2) {
  TempDir d;
  SimMachine m(variable(), opts(d));
  EXPECT_EQ(m.read(1, reg::readable_end, 1).exception, DeviceException::illegal_data_address);
  EXPECT_EQ(m.read(1, 45, 10).exception, DeviceException::illegal_data_address);  // spans out
  EXPECT_EQ(m.read(1, reg::command, 1).exception, DeviceException::illegal_data_address);
  EXPECT_EQ(m.read(1, 60000, 5).exception, DeviceException::illegal_data_address);
  EXPECT_EQ(m.read(1, 0, 0).exception, DeviceException::illegal_data_value);
  const std::uint16_t one = 1;
  EXPECT_EQ(m.write(1, 0, std::span(&one, 1)), DeviceException::illegal_data_address);
  EXPECT_EQ(m.write(1, reg::command + 1, std::span(&one, 1)), DeviceException::illegal_data_address);
  EXPECT_EQ(m.write(1, 9999, std::span(&one, 1)), DeviceException::illegal_data_address);
  // A malformed command is refused with its reason in the result registers.
  EXPECT_EQ(m.write(1, reg::command, std::span(&one, 1)), DeviceException::device_failure);
  const auto r = m.read(1, reg::result_code, 4);
  EXPECT_EQ(r.values[0], static_cast<std::uint16_t>(protocol::Result::bad_command));
  EXPECT_EQ(r.values[3], 1);  // the opcode it answers
  // Results belong to the connection that wrote.
  EXPECT_EQ(m.read(2, reg::result_code, 4).values[3], 0xFFFF);
}

TEST(SimMachine, ComesBackFromItsStateDirectory) {
  TempDir d;
  const auto layers = ring_payloads(6, 0.1);
  {
    SimMachine m(variable(), opts(d, 5));
    auto link = drivers::open_in_process_link(m);
    drivers::MachineClient c(*link);
    c.begin_job(42, 7, 6);
    for (std::uint32_t i = 0; i < 4; ++i) c.send_layer(i, layers[i]);
    c.wait_for_completed(2, 30000);
    c.pause();
  }  // the machine is switched off: layers 2, 3 may be committed but not built
  SimMachine m(variable(), opts(d, 5));
  auto link = drivers::open_in_process_link(m);
  drivers::MachineClient c(*link);
  drivers::MachineStatus s = c.status();
  const auto log = read_lines(d.path / "state" / "build-log.jsonl");
  EXPECT_EQ(s.job_id, 42u);
  EXPECT_EQ(s.state, MachineState::paused);
  EXPECT_EQ(s.pause_cause, protocol::PauseCause::command);  // held as it was switched off
  EXPECT_EQ(s.layers_completed, log.size());
  EXPECT_GE(s.layers_completed, 2u);
  EXPECT_EQ(s.last_committed, 3u);  // what it acknowledged survived
  const drivers::JobStart js = c.begin_job(42, 7, 6);
  EXPECT_TRUE(js.resumed);
  c.resume();
  EXPECT_TRUE(c.send_layer(3, layers[3]).duplicate);
  c.send_layer(4, layers[4]);
  c.send_layer(5, layers[5]);
  EXPECT_EQ(c.wait_for_completed(6, 30000).state, MachineState::done);
  const auto all = read_lines(d.path / "state" / "build-log.jsonl");
  ASSERT_EQ(all.size(), 6u);
  for (std::size_t i = 0; i < all.size(); ++i)
    EXPECT_EQ(nlohmann::json::parse(all[i])["layer"], i);
}

// Every write that changes a job — each command, a chunk — carries the owner token and is
// refused (not_owner) with another one, changing nothing; and no register shows the token.
TEST(SimMachine, EveryJobChangingWriteNeedsTheOwnersTokenWhichNoRegisterShows) {
  TempDir d;
  SimMachine m(variable(), opts(d, 3600000));  // nothing is built during the test
  const std::uint64_t token = 0x0123456789abcdefull, other = 0x0123456789abcdeeull;
  const auto layers = ring_payloads(3, 0.1);
  auto link = drivers::open_in_process_link(m);
  drivers::MachineClient owner(*link);
  owner.begin_job(42, token, 3);
  owner.send_layer(0, layers[0]);
  // The worker thread takes layer 0 up on its own time (register 33 goes from "none" to
  // 0): wait for it, so that no register moves between the images compared below.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (protocol::get_u32(&m.read(9, reg::building, 2).values[0]) != 0u &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(protocol::get_u32(&m.read(9, reg::building, 2).values[0]), 0u);
  const auto image = [&] { return m.read(9, 0, reg::readable_end).values; };
  const auto before = image();
  for (std::size_t i = 0; i + 4 <= before.size(); ++i) EXPECT_NE(protocol::get_u64(&before[i]), token) << i;
  EXPECT_EQ(protocol::get_u32(&before[reg::owner_fingerprint]), protocol::owner_fingerprint(token));

  auto with = [](protocol::Opcode op, std::uint64_t tok, std::vector<std::uint16_t> tail) {
    std::vector<std::uint16_t> w{static_cast<std::uint16_t>(op), 0, 0, 0, 0};
    protocol::put_u64(&w[1], tok);
    w.insert(w.end(), tail.begin(), tail.end());
    return w;
  };
  const std::vector<std::uint16_t> words = protocol::encode_payload(layers[1]);
  std::vector<std::uint16_t> commit_tail(6);
  protocol::put_u32(&commit_tail[0], 1);
  protocol::put_u32(&commit_tail[2], static_cast<std::uint32_t>(words.size()));
  protocol::put_u32(&commit_tail[4], protocol::crc32_words(words));
  std::vector<std::uint16_t> begin_same(6), begin_other(6);
  protocol::put_u64(&begin_same[0], 42);
  protocol::put_u32(&begin_same[4], 3);
  protocol::put_u64(&begin_other[0], 43);
  protocol::put_u32(&begin_other[4], 3);
  const std::vector<std::vector<std::uint16_t>> commands{
      with(protocol::Opcode::begin_job, other, begin_same),
      with(protocol::Opcode::begin_job, other, begin_other),
      with(protocol::Opcode::commit_layer, other, commit_tail),
      with(protocol::Opcode::pause, other, {}),
      with(protocol::Opcode::resume, other, {}),
      with(protocol::Opcode::abort, other, {}),
      with(protocol::Opcode::clear_fault, other, {})};
  std::vector<std::uint16_t> chunk(protocol::kChunkHeader);
  protocol::put_u64(&chunk[0], other);
  protocol::put_u32(&chunk[4], 1);
  chunk.insert(chunk.end(), words.begin(), words.begin() + 10);
  const auto refused = [&](std::uint16_t address, const std::vector<std::uint16_t>& w) {
    EXPECT_EQ(m.write(9, address, w), DeviceException::device_failure) << "opcode " << w[0];
    EXPECT_EQ(m.read(9, reg::result_code, 1).values[0], static_cast<std::uint16_t>(protocol::Result::not_owner))
        << "opcode " << w[0];
  };
  for (const bool paused : {false, true}) {
    if (paused) owner.pause();
    const auto held = image();
    const SimMachine::Snapshot s0 = m.snapshot();
    for (const auto& c : commands) refused(reg::command, c);
    refused(reg::chunk, chunk);
    const SimMachine::Snapshot s1 = m.snapshot();
    EXPECT_EQ(s1.state, s0.state);
    EXPECT_EQ(s1.committed, s0.committed);
    EXPECT_EQ(s1.job_id, 42u);
    EXPECT_EQ(s1.owner, token);
    auto after = image();
    auto again = held;
    // Only this connection's result registers changed.
    for (std::uint16_t r = reg::result_code; r <= reg::result_opcode; ++r) after[r] = again[r] = 0;
    EXPECT_EQ(after, again);
  }
  // The owner's chunk was not disturbed by the intruder's: layer 1 goes through.
  owner.resume();
  owner.send_layer(1, layers[1]);
  EXPECT_EQ(m.snapshot().committed, 2u);
}

std::uint16_t pause_register(SimMachine& m) {
  const auto r = m.read(1, reg::pause_cause, 1);
  EXPECT_EQ(r.exception, DeviceException::none);
  return r.values.empty() ? 0xFFFF : r.values[0];
}

TEST(SimMachine, Register44TellsWhyTheJobIsPaused) {
  TempDir d;
  SimOptions o = opts(d, 1);
  o.error_at = 3;
  SimMachine m(variable(), o);
  auto link = drivers::open_in_process_link(m);
  drivers::MachineClient c(*link);
  EXPECT_EQ(pause_register(m), 0);  // idle
  EXPECT_EQ(m.panel_pause(), "nothing to pause (idle)");
  const auto layers = ring_payloads(6, 0.1);
  c.begin_job(42, 7, 6);
  c.pause();
  EXPECT_EQ(pause_register(m), 1);  // a controller's pause command
  EXPECT_EQ(c.status().pause_cause, protocol::PauseCause::command);
  c.resume();
  EXPECT_EQ(pause_register(m), 0);
  EXPECT_EQ(c.status().pause_cause, protocol::PauseCause::none);
  EXPECT_EQ(m.panel_pause(), "paused at the panel");
  EXPECT_EQ(m.snapshot().state, MachineState::paused);
  EXPECT_EQ(pause_register(m), 2);
  c.pause();  // a controller's pause over a panel hold leaves it the panel's
  EXPECT_EQ(pause_register(m), 2);
  EXPECT_EQ(m.panel_resume(), "resumed at the panel (receiving)");
  EXPECT_EQ(pause_register(m), 0);
  EXPECT_EQ(m.panel_pause(), "paused at the panel");
  c.resume();  // the owner may release a panel hold (the operator ran send --resume)
  EXPECT_EQ(m.snapshot().state, MachineState::receiving);
  EXPECT_EQ(pause_register(m), 0);
  for (std::uint32_t i = 0; i < 4; ++i) c.send_layer(i, layers[i]);
  c.wait_for([](const drivers::MachineStatus& s) { return s.state == MachineState::fault; }, 30000);
  EXPECT_EQ(m.panel_resume(), "nothing to resume (fault: clear the fault first)");
  EXPECT_EQ(pause_register(m), 0);
  c.clear_fault();
  EXPECT_EQ(pause_register(m), 4);  // paused after a cleared fault
  c.resume();
  EXPECT_EQ(c.wait_for_completed(4, 30000).pause_cause, protocol::PauseCause::none);
}

// Three layers committed to a machine that builds nothing (60 s per layer): it has
// started layer 0 when the power goes.
void commit_three(const TempDir& d, const std::vector<protocol::LayerPayload>& layers) {
  SimMachine m(variable(), opts(d, 60000));
  auto link = drivers::open_in_process_link(m);
  drivers::MachineClient c(*link);
  c.begin_job(42, 7, 4);
  for (std::uint32_t i = 0; i < 3; ++i) c.send_layer(i, layers[i]);
  EXPECT_EQ(c.status().state, MachineState::building);
  // The build thread has recorded layer 0's start before the power goes.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (read_lines(d.path / "state" / "build-starts.jsonl").empty() &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_EQ(read_lines(d.path / "state" / "build-starts.jsonl").size(), 1u);
}

TEST(SimMachine, ARestartMidLayerHoldsTheJobInterruptedAndKeepsAPanelHold) {
  TempDir d;
  const auto layers = ring_payloads(4, 0.1);
  commit_three(d, layers);  // power cut while building layer 0: its start is on disk, its end is not
  {
    SimMachine m(variable(), opts(d, 60000));
    EXPECT_EQ(m.snapshot().state, MachineState::paused);
    EXPECT_EQ(m.snapshot().pause_cause, protocol::PauseCause::interrupted);
    EXPECT_EQ(pause_register(m), 5);
    EXPECT_EQ(m.snapshot().completed, 0u);  // layer 0 is the one cut in half
    EXPECT_EQ(m.panel_pause(), "paused at the panel");  // the operator holds it now
  }  // power cut while held at the panel
  SimMachine m(variable(), opts(d, 1));
  EXPECT_EQ(m.snapshot().pause_cause, protocol::PauseCause::panel);  // still the operator's
  EXPECT_EQ(m.panel_resume(), "resumed at the panel (building)");
  auto link = drivers::open_in_process_link(m);
  drivers::MachineClient c(*link);
  EXPECT_EQ(c.wait_for_completed(3, 30000).layers_completed, 3u);
}

TEST(SimMachine, ARestartBetweenLayersHoldsTheJobAsRestart) {
  TempDir d;
  const auto layers = ring_payloads(4, 0.1);
  commit_three(d, layers);
  // As if the power went before layer 0's start reached the disk: nothing half built.
  std::ofstream(d.path / "state" / "build-starts.jsonl", std::ios::trunc);
  SimMachine m(variable(), opts(d, 60000));
  EXPECT_EQ(m.snapshot().state, MachineState::paused);
  EXPECT_EQ(m.snapshot().pause_cause, protocol::PauseCause::restart);
  EXPECT_EQ(pause_register(m), 3);
}

TEST(SimMachine, ATornLastLogLineIsCutAndTheLayerBuiltAgain) {
  TempDir d;
  const auto layers = ring_payloads(3, 0.1);
  {
    SimMachine m(variable(), opts(d, 1));
    auto link = drivers::open_in_process_link(m);
    drivers::MachineClient c(*link);
    c.begin_job(42, 7, 3);
    c.pause();
    for (std::uint32_t i = 0; i < 3; ++i) c.send_layer(i, layers[i]);
  }
  // Power cut while layer 0's line was being written.
  std::ofstream(d.path / "state" / "build-log.jsonl", std::ios::app) << R"({"job":"000000000000002a","ru)";
  SimMachine m(variable(), opts(d, 1));
  auto link = drivers::open_in_process_link(m);
  drivers::MachineClient c(*link);
  EXPECT_EQ(c.status().layers_completed, 0u);
  c.begin_job(42, 7, 3);
  c.resume();
  c.wait_for_completed(3, 30000);
  const auto log = read_lines(d.path / "state" / "build-log.jsonl");
  ASSERT_EQ(log.size(), 3u);
  for (const auto& l : log) EXPECT_TRUE(nlohmann::json::accept(l)) << l;
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The files in the state directory, by name.
std::set<std::string> state_files(const TempDir& d) {
  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(d.path / "state")) names.insert(e.path().filename());
  return names;
}

TEST(SimMachine, StateIsOneJournalPerJobAndASnapshotNotRewrittenPerLayer) {
  TempDir d;
  const auto layers = ring_payloads(12, 0.1);
  SimMachine m(variable(), opts(d, 1));
  auto link = drivers::open_in_process_link(m);
  drivers::MachineClient c(*link);
  c.begin_job(42, 7, 12);
  const auto snapshot_inode = [&] {  // machine.json is replaced by rename when rewritten
    struct stat st {};
    EXPECT_EQ(::stat((d.path / "state" / "machine.json").c_str(), &st), 0);
    return st.st_ino;
  };
  const auto before = snapshot_inode();
  for (std::uint32_t i = 0; i < 10; ++i) c.send_layer(i, layers[i]);
  c.wait_for_completed(10, 30000);
  EXPECT_EQ(snapshot_inode(), before);  // ten commits and builds, no snapshot rewritten
  EXPECT_EQ(state_files(d), (std::set<std::string>{"build-log.jsonl", "build-starts.jsonl", "cloudrp.lock", "job-000000000000002a-1.journal",
                                                   "machine.json", "store-id"}));
  // Every commit is in the journal with its payload: one record each.
  const auto bytes = read_file(d.path / "state" / "job-000000000000002a-1.journal");
  const ScannedJournal j = scan_journal(bytes);
  ASSERT_EQ(j.commits.size(), 10u);
  EXPECT_EQ(j.good_end, bytes.size());
  for (std::uint32_t i = 0; i < 10; ++i)
    EXPECT_EQ(journal_payload(bytes, j.payload_at[i], j.commits[i].words), protocol::encode_payload(layers[i]));
  // A new run of the job replaces the journal.
  c.abort();
  c.begin_job(42, 7, 12);
  EXPECT_EQ(state_files(d), (std::set<std::string>{"build-log.jsonl", "build-starts.jsonl", "cloudrp.lock", "job-000000000000002a-2.journal",
                                                   "machine.json", "store-id"}));
}

TEST(SimMachine, ATornJournalTailIsCutAndThatCommitNeverCounted) {
  TempDir d;
  const auto layers = ring_payloads(5, 0.1);
  {
    SimMachine m(variable(), opts(d, 60000));  // builds nothing
    auto link = drivers::open_in_process_link(m);
    drivers::MachineClient c(*link);
    c.begin_job(42, 7, 5);
    for (std::uint32_t i = 0; i < 3; ++i) c.send_layer(i, layers[i]);
  }
  // Power cut while layer 3's record was being written: half of it reached the disk.
  const auto file = d.path / "state" / "job-000000000000002a-1.journal";
  const auto w3 = protocol::encode_payload(layers[3]);
  const std::string rec = encode_commit_record({3, protocol::crc32_words(w3),
                                                static_cast<std::uint32_t>(w3.size()), 0}, w3);
  const auto good = std::filesystem::file_size(file);
  std::ofstream(file, std::ios::app | std::ios::binary) << rec.substr(0, rec.size() / 2);
  {
    SimMachine m(variable(), opts(d, 60000));
    auto link = drivers::open_in_process_link(m);
    drivers::MachineClient c(*link);
    const drivers::MachineStatus s = c.status();
    EXPECT_EQ(s.last_committed, 2u);  // the torn record is no commit
    EXPECT_EQ(std::filesystem::file_size(file), good);
    c.begin_job(42, 7, 5);
    EXPECT_FALSE(c.send_layer(3, layers[3]).duplicate);  // committed afresh, once
  }
  SimMachine m(variable(), opts(d, 1));
  auto link = drivers::open_in_process_link(m);
  drivers::MachineClient c(*link);
  EXPECT_EQ(c.status().last_committed, 3u);
  c.begin_job(42, 7, 5);
  c.resume();
  c.send_layer(4, layers[4]);
  EXPECT_EQ(c.wait_for_completed(5, 30000).state, MachineState::done);
  const auto log = read_lines(d.path / "state" / "build-log.jsonl");
  ASSERT_EQ(log.size(), 5u);
  for (std::size_t i = 0; i < log.size(); ++i) EXPECT_EQ(nlohmann::json::parse(log[i])["layer"], i);
}

TEST(SimMachine, ACommitThatCouldNotBeWrittenIsTakenBackAndLaterOnesSurvive) {
  TempDir d;
  const auto layers = ring_payloads(4, 0.1);
  const auto file = d.path / "state" / "job-000000000000002a-1.journal";
  {
    SimMachine m(variable(), opts(d, 60000));  // builds nothing: only the journal grows
    auto link = drivers::open_in_process_link(m);
    drivers::MachineClient c(*link);
    c.begin_job(42, 7, 4);
    c.send_layer(0, layers[0]);
    c.send_layer(1, layers[1]);
    const auto good = std::filesystem::file_size(file);
    // The disk fills up in the middle of layer 2's record: part of it is written.
    ::signal(SIGXFSZ, SIG_IGN);
    rlimit old{};
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
    rlimit tight = old;
    tight.rlim_cur = good + 100;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &tight), 0);
    protocol::Result refused = protocol::Result::ok;
    try {
      c.send_layer(2, layers[2]);
    } catch (const drivers::DeviceError& e) {
      refused = e.result();
    }
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &old), 0);
    EXPECT_EQ(refused, protocol::Result::storage);
    EXPECT_EQ(std::filesystem::file_size(file), good);  // the torn part was taken back
    EXPECT_EQ(c.status().state, MachineState::fault);
    c.clear_fault();
    c.resume();
    EXPECT_FALSE(c.send_layer(2, layers[2]).duplicate);
    c.send_layer(3, layers[3]);
  }
  SimMachine m(variable(), opts(d, 1));
  auto link = drivers::open_in_process_link(m);
  drivers::MachineClient c(*link);
  EXPECT_EQ(c.status().last_committed, 3u);  // every acknowledged commit, after the failure too
  c.begin_job(42, 7, 4);
  c.resume();
  EXPECT_EQ(c.wait_for_completed(4, 30000).state, MachineState::done);
}

TEST(SimMachine, AStateDirectoryOfTheOlderFormatIsRefusedNotMisread) {
  TempDir d;
  std::filesystem::create_directories(d.path / "state");
  std::ofstream(d.path / "state" / "commits.jsonl") << "{}\n";
  try {
    SimMachine m(variable(), opts(d));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("commits.jsonl"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fresh --state-dir"), std::string::npos) << e.what();
  }
}

TEST(SimMachine, ADamagedStateFileIsAnErrorNamingIt) {
  TempDir d;
  std::filesystem::create_directories(d.path / "state");
  std::ofstream(d.path / "state" / "machine.json") << "{not json";
  try {
    SimMachine m(variable(), opts(d));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("machine.json"), std::string::npos) << e.what();
  }
}

TEST(SimMachine, AnotherRunOfTheSameJobIdStartsAfresh) {
  TempDir d;
  SimMachine m(variable(), opts(d, 1));
  auto link = drivers::open_in_process_link(m);
  drivers::MachineClient c(*link);
  const auto layers = ring_payloads(2, 0.1);
  c.begin_job(42, 7, 2);
  c.send_layer(0, layers[0]);
  c.wait_for_completed(1, 30000);
  c.abort();
  EXPECT_FALSE(c.begin_job(42, 7, 2).resumed);
  EXPECT_EQ(c.status().layers_completed, 0u);
  EXPECT_FALSE(c.send_layer(0, layers[0]).duplicate);
}

}  // namespace
}  // namespace cloudrp::sim

namespace cloudrp::sim {
namespace {

// A sync of the state directory that fails stops the job: the command is refused
// (storage), the machine goes into fault (storage failure) and says which file.
TEST(SimMachine, AFailedSyncStopsTheJobWithAStorageFault) {
  TempDir d;
  SimMachine m(variable(), opts(d, 3600000));
  auto link = drivers::open_in_process_link(m);
  drivers::MachineClient c(*link);
  const auto layers = ring_payloads(2, 0.1);
  c.begin_job(42, 7, 2);
  const fs::path journal = d.path / "state" / "job-000000000000002a-1.journal";
  protocol::inject_sync_failure_for_tests([&](const fs::path& p) { return p == journal ? EIO : 0; });
  ::testing::internal::CaptureStderr();
  try {
    c.send_layer(0, layers[0]);
    ADD_FAILURE() << "the commit was acknowledged though its sync failed";
  } catch (const drivers::DeviceError& e) {
    EXPECT_EQ(e.result(), protocol::Result::storage);
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  protocol::inject_sync_failure_for_tests(nullptr);
  EXPECT_NE(err.find(journal.string() + ": fdatasync failed: Input/output error"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  const auto s = c.status();
  EXPECT_EQ(s.state, MachineState::fault);
  EXPECT_EQ(s.error, protocol::MachineError::storage_failure);
  EXPECT_FALSE(s.has_committed);  // the record was taken back: nothing acknowledged
}

}  // namespace
}  // namespace cloudrp::sim
