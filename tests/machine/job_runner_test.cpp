// job_runner against the simulated machine in-process (sim::SimMachine behind the
// in-process link): streaming, reconciling journal and machine, faults in words,
// operator pause/abort. Link drops, killed controllers and killed machines are in the
// integration tests (send_recovery_test.cpp), which need real processes.
#include "machine/job_runner.h"

#include <gtest/gtest.h>

#include <random>

#include "config/machine_profile.h"
#include "drivers/in_process_link.h"
#include "drivers/machine_client.h"
#include "machine/build_plan.h"
#include "machine/job_error.h"
#include "machine/job_id.h"
#include "machine/spec_from_profile.h"
#include "sim/sim_machine.h"
#include "tests/machine/send_jobs.h"

using namespace cloudrp;
using namespace cloudrp::machine;
using namespace cloudrp::machine::testing;

namespace {

struct Bench {
  TempDir dir{"runner"};
  config::MachineProfile profile = config::load_profile(shipped_profile("sim-variable"));
  MachineSpec spec = spec_from_profile(profile);
  LayerStack job = variable_job(20);
  BuildPlan plan = build_plan(job, spec);
  std::uint64_t id = job_id(plan.layers, spec.name);
  std::uint64_t owner = 0x1122334455667788ull;

  std::unique_ptr<sim::SimMachine> machine(const std::string& sub, sim::SimOptions o = {}) {
    o.state_dir = dir.path / sub;
    o.layer_time_ms = o.layer_time_ms == 200 ? 1 : o.layer_time_ms;
    return std::make_unique<sim::SimMachine>(profile, o);
  }
  fs::path journal_file() const { return journal_path(dir.path / "state", id); }
  Journal new_journal() {
    return Journal::create(journal_file(), {id, owner, plan.layers.size(), "job.cli", "p.yaml", spec.name});
  }
  std::vector<BuiltLayer> log(const std::string& sub) const {
    return read_build_log(dir.path / sub / "build-log.jsonl");
  }
};

RunnerOptions quick() {
  RunnerOptions o;
  o.poll_ms = 2;
  o.backoff_first_ms = 5;
  o.give_up_s = 5;
  o.resume_command = "cloudrp send job.cli --profile p.yaml --resume";
  return o;
}

}  // namespace

TEST(JobRunner, StreamsEveryLayerOnceAndWaitsForTheBuild) {
  Bench b;
  auto m = b.machine("m");
  auto link = drivers::open_in_process_link(*m);
  Journal j = b.new_journal();
  std::size_t reports = 0;
  RunnerHooks h;
  h.progress = [&](const RunProgress& p) {
    EXPECT_LE(p.confirmed, p.total);
    ++reports;
  };
  const RunResult r = run_job(*link, b.plan, j, quick(), h);
  EXPECT_EQ(r.outcome, RunResult::Outcome::done);
  EXPECT_EQ(r.sent, b.plan.layers.size());
  EXPECT_EQ(r.duplicates, 0u);
  EXPECT_GE(reports, b.plan.layers.size());
  EXPECT_EQ(j.state().confirmed_count, b.plan.layers.size());
  EXPECT_EQ(read_journal(b.journal_file()).end, JournalState::End::done);
  EXPECT_TRUE(log_equals(b.log("m"), b.plan.layers));
}

TEST(JobRunner, ConfirmationsMissingFromTheJournalAreRecoveredFromTheMachine) {
  Bench b;
  auto m = b.machine("m");
  auto link = drivers::open_in_process_link(*m);
  {  // send 8 layers, then pause (the operator's request)
    Journal j = b.new_journal();
    RunnerHooks h;
    h.poll = [&] { return j.state().confirmed_count >= 8 ? OperatorRequest::pause : OperatorRequest::none; };
    EXPECT_EQ(run_job(*link, b.plan, j, quick(), h).outcome, RunResult::Outcome::paused);
  }
  // A controller that died before writing its last confirmations: the journal knows 5.
  {
    Journal j = b.new_journal();
    for (std::size_t i = 0; i < 5; ++i) j.confirm(i);
  }
  Journal j = Journal::reopen(b.journal_file());
  std::vector<std::string> notices;
  RunnerHooks h;
  h.notice = [&](const std::string& s) { notices.push_back(s); };
  RunnerOptions ro = quick();
  ro.resume_held = true;  // `send --resume`: the operator releases the pause they made
  const RunResult r = run_job(*link, b.plan, j, ro, h);
  EXPECT_EQ(r.outcome, RunResult::Outcome::done);
  EXPECT_EQ(r.recovered, 3u);
  EXPECT_EQ(r.sent, b.plan.layers.size() - 8);
  EXPECT_TRUE(log_equals(b.log("m"), b.plan.layers));
  bool resumed = false;
  for (const auto& s : notices) resumed |= s.find("resuming at layer 8") != std::string::npos;
  EXPECT_TRUE(resumed);
}

TEST(JobRunner, JournalAheadOfTheMachineStopsWithNothingSent) {
  Bench b;
  {
    auto m = b.machine("m1");
    auto link = drivers::open_in_process_link(*m);
    Journal j = b.new_journal();
    RunnerHooks h;
    h.poll = [&] { return j.state().confirmed_count >= 6 ? OperatorRequest::pause : OperatorRequest::none; };
    run_job(*link, b.plan, j, quick(), h);
  }
  // The machine comes back with no record (another state dir: it lost its state).
  auto m = b.machine("m2");
  auto link = drivers::open_in_process_link(*m);
  Journal j = Journal::reopen(b.journal_file());
  try {
    run_job(*link, b.plan, j, quick());
    FAIL() << "expected JobError";
  } catch (const JobError& e) {
    EXPECT_EQ(e.kind(), JobError::Kind::inconsistent);
    EXPECT_NE(std::string(e.what()).find("has no record of this job"), std::string::npos) << e.what();
  }
  EXPECT_EQ(m->snapshot().committed, 0u);
  EXPECT_TRUE(b.log("m2").empty());
}

TEST(JobRunner, MachineFaultInWordsThenResumeClearsIt) {
  Bench b;
  sim::SimOptions o;
  o.error_at = 7;
  o.error_code = 1;
  auto m = b.machine("m", o);
  auto link = drivers::open_in_process_link(*m);
  Journal j = b.new_journal();
  try {
    run_job(*link, b.plan, j, quick());
    FAIL() << "expected JobError";
  } catch (const JobError& e) {
    EXPECT_EQ(e.kind(), JobError::Kind::machine_fault);
    const std::string w = e.what();
    EXPECT_NE(w.find("recoater jam"), std::string::npos) << w;
    EXPECT_NE(w.find("clear the recoater"), std::string::npos) << w;
    EXPECT_NE(w.find("--resume"), std::string::npos) << w;
  }
  RunnerOptions ro = quick();
  ro.clear_fault = true;
  Journal again = Journal::reopen(b.journal_file());
  EXPECT_EQ(run_job(*link, b.plan, again, ro).outcome, RunResult::Outcome::done);
  EXPECT_TRUE(log_equals(b.log("m"), b.plan.layers));
}

TEST(JobRunner, OperatorAbortEndsTheJobOnTheMachineAndInTheJournal) {
  Bench b;
  auto m = b.machine("m");
  auto link = drivers::open_in_process_link(*m);
  Journal j = b.new_journal();
  RunnerHooks h;
  h.poll = [&] { return j.state().confirmed_count >= 4 ? OperatorRequest::abort : OperatorRequest::none; };
  EXPECT_EQ(run_job(*link, b.plan, j, quick(), h).outcome, RunResult::Outcome::aborted);
  EXPECT_EQ(read_journal(b.journal_file()).end, JournalState::End::aborted);
  EXPECT_EQ(m->snapshot().state, protocol::MachineState::aborted);
  EXPECT_LE(b.log("m").size(), 4u);
}

TEST(JobRunner, AnotherJobOnTheMachineIsRefused) {
  Bench b;
  sim::SimOptions o;
  o.layer_time_ms = 5000;  // the other job stays busy
  auto m = b.machine("m", o);
  auto link = drivers::open_in_process_link(*m);
  {
    drivers::MachineClient other(*link);
    other.begin_job(0xabcdefull, 0x99ull, 3);
  }
  auto mine = drivers::open_in_process_link(*m, "mine");
  Journal j = b.new_journal();
  try {
    run_job(*mine, b.plan, j, quick());
    FAIL() << "expected JobError";
  } catch (const JobError& e) {
    EXPECT_EQ(e.kind(), JobError::Kind::other_job);
    EXPECT_NE(std::string(e.what()).find("another job"), std::string::npos) << e.what();
  }
  EXPECT_EQ(j.state().confirmed_count, 0u);
}

namespace {

bool any_contains(const std::vector<std::string>& v, const std::string& what) {
  for (const auto& s : v)
    if (s.find(what) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(JobRunner, APanelPauseIsLeftToTheOperatorWhoIsToldHowToRelease) {
  Bench b;
  sim::SimOptions o;
  o.layer_time_ms = 5;
  auto m = b.machine("m", o);
  auto link = drivers::open_in_process_link(*m);
  Journal j = b.new_journal();
  RunnerOptions ro = quick();
  ro.queue_check_ms = 50;
  std::vector<std::string> notices;
  std::size_t held_reports = 0, built_when_held = 0;
  bool pressed = false, released = false;
  RunnerHooks h;
  h.notice = [&](const std::string& s) { notices.push_back(s); };
  h.progress = [&](const RunProgress& p) {
    if (!pressed && p.confirmed >= 4) {
      pressed = true;
      EXPECT_EQ(m->panel_pause(), "paused at the panel");
    }
    if (!p.held) return;
    // While the runner waits, the machine stays paused at the panel: nobody resumed it.
    const auto snap = m->snapshot();
    EXPECT_EQ(snap.state, protocol::MachineState::paused);
    EXPECT_EQ(snap.pause_cause, protocol::PauseCause::panel);
    if (held_reports++ == 0) built_when_held = snap.completed;
    EXPECT_EQ(snap.completed, built_when_held);  // and it builds nothing meanwhile
    if (held_reports == 40 && !released) {  // the operator presses resume at the machine
      released = true;
      EXPECT_EQ(m->panel_resume().rfind("resumed at the panel", 0), 0u);
    }
  };
  const RunResult r = run_job(*link, b.plan, j, ro, h);
  EXPECT_EQ(r.outcome, RunResult::Outcome::done);
  EXPECT_TRUE(released);
  EXPECT_GE(held_reports, 40u);
  EXPECT_TRUE(any_contains(notices, "paused at the machine (at the machine's panel"));
  EXPECT_TRUE(any_contains(notices, "press resume there or run `cloudrp send job.cli --profile "
                                    "p.yaml --resume --continue-held`"));
  EXPECT_TRUE(any_contains(notices, "the machine runs the job again"));
  std::size_t told = 0;
  for (const auto& s : notices) told += s.find("press resume there") != std::string::npos;
  EXPECT_EQ(told, 1u);  // once per hold
  EXPECT_TRUE(log_equals(b.log("m"), b.plan.layers));
}

TEST(JobRunner, APauseAfterTheMachinesRestartIsResumedByTheRunner) {
  Bench b;
  {  // the machine takes 8 layers and loses power before it has built them
    sim::SimOptions o;
    o.layer_time_ms = 60000;
    auto m = b.machine("m", o);
    auto link = drivers::open_in_process_link(*m);
    drivers::MachineClient c(*link);
    c.begin_job(b.id, b.owner, static_cast<std::uint32_t>(b.plan.layers.size()));
    Journal j = b.new_journal();
    for (std::uint32_t i = 0; i < 8; ++i) {
      c.send_layer(i, machine::make_payload(b.plan.layers.layers[i], b.plan.layers.z_bottom(i)));
      j.confirm(i);
    }
  }
  // The cut came before the machine started layer 0 (its start never reached the disk):
  // nothing was half built, so the restart is the runner's to resume.
  fs::remove(b.dir.path / "m" / "build-starts.jsonl");
  auto m = b.machine("m");
  EXPECT_EQ(m->snapshot().state, protocol::MachineState::paused);
  EXPECT_EQ(m->snapshot().pause_cause, protocol::PauseCause::restart);
  auto link = drivers::open_in_process_link(*m);
  Journal j = Journal::reopen(b.journal_file());
  std::vector<std::string> notices;
  RunnerHooks h;
  h.notice = [&](const std::string& s) { notices.push_back(s); };
  const RunResult r = run_job(*link, b.plan, j, quick(), h);  // no --resume
  EXPECT_EQ(r.outcome, RunResult::Outcome::done);
  EXPECT_TRUE(any_contains(notices, "the machine restarted"));
  EXPECT_FALSE(any_contains(notices, "press resume there"));
  EXPECT_TRUE(log_equals(b.log("m"), b.plan.layers));
}

TEST(JobRunner, HoldsOtherThanARestartWaitForTheOperatorOrForResume) {
  Bench b;
  sim::SimOptions o;
  o.layer_time_ms = 5;
  auto m = b.machine("m", o);
  auto link = drivers::open_in_process_link(*m);
  {  // paused by this controller's own pause (Ctrl-C, exit 3)
    Journal j = b.new_journal();
    RunnerHooks h;
    h.poll = [&] { return j.state().confirmed_count >= 6 ? OperatorRequest::pause : OperatorRequest::none; };
    EXPECT_EQ(run_job(*link, b.plan, j, quick(), h).outcome, RunResult::Outcome::paused);
  }
  EXPECT_EQ(m->snapshot().pause_cause, protocol::PauseCause::command);
  // A runner without --resume does not release it: it says so, waits, and stops when
  // the operator asks it to (here at once), leaving the hold as it was.
  {
    Journal j = Journal::reopen(b.journal_file());
    std::vector<std::string> notices;
    RunnerHooks h;
    h.notice = [&](const std::string& s) { notices.push_back(s); };
    h.poll = [&] { return any_contains(notices, "press resume there") ? OperatorRequest::pause
                                                                      : OperatorRequest::none; };
    EXPECT_EQ(run_job(*link, b.plan, j, quick(), h).outcome, RunResult::Outcome::paused);
    EXPECT_TRUE(any_contains(notices, "paused at the machine (paused by a controller's pause command"));
  }
  EXPECT_EQ(m->snapshot().state, protocol::MachineState::paused);
  EXPECT_EQ(m->snapshot().pause_cause, protocol::PauseCause::command);
  // A panel hold made while no controller runs: `send --resume` alone explains it and
  // leaves it; with the operator's word (--continue-held, or yes on a terminal) it goes.
  EXPECT_EQ(m->panel_pause(), "paused at the panel");
  RunnerOptions ro = quick();
  ro.resume_held = true;
  Journal j = Journal::reopen(b.journal_file());
  std::vector<std::string> notices;
  RunnerHooks h;
  h.notice = [&](const std::string& s) { notices.push_back(s); };
  int asked = 0;
  h.confirm = [&](const std::string&) { ++asked; return false; };  // the operator says no
  EXPECT_EQ(run_job(*link, b.plan, j, ro, h).outcome, RunResult::Outcome::paused);
  EXPECT_EQ(asked, 1);
  EXPECT_TRUE(any_contains(notices, "held at the machine's panel")) << notices.back();
  EXPECT_TRUE(any_contains(notices, "--continue-held")) << notices.back();
  EXPECT_EQ(m->snapshot().pause_cause, protocol::PauseCause::panel);
  h.confirm = [&](const std::string&) { ++asked; return true; };  // now yes
  EXPECT_EQ(run_job(*link, b.plan, j, ro, h).outcome, RunResult::Outcome::done);
  EXPECT_TRUE(any_contains(notices, "continuing at layer"));
  EXPECT_TRUE(log_equals(b.log("m"), b.plan.layers));
}

TEST(JobRunner, AJobBegunWithNoConfirmationYetIsNotBegunAgainOnAMachineWithoutIt) {
  // The journal lags the machine by one acknowledgement: a controller that began the job
  // and died before any confirmation reached its journal may have had layer 0 built. A
  // machine that then has no record of the job (it lost its state) is not given it again.
  Bench b;
  {
    auto m = b.machine("m1");
    auto link = drivers::open_in_process_link(*m);
    Journal j = b.new_journal();
    RunnerHooks h;
    h.poll = [] { return OperatorRequest::pause; };  // stop right after begin_job, before layer 0
    const RunResult r = run_job(*link, b.plan, j, quick(), h);
    ASSERT_EQ(r.outcome, RunResult::Outcome::paused);
    ASSERT_EQ(j.state().confirmed_count, 0u);
    EXPECT_TRUE(j.state().begun);
  }
  auto m = b.machine("m2");  // another state dir: the machine lost its record
  auto link = drivers::open_in_process_link(*m);
  Journal j = Journal::reopen(b.journal_file());
  EXPECT_TRUE(j.state().begun);
  try {
    run_job(*link, b.plan, j, quick());
    FAIL() << "expected JobError: the job was begun again on a machine that lost it";
  } catch (const JobError& e) {
    EXPECT_EQ(e.kind(), JobError::Kind::inconsistent);
    EXPECT_NE(std::string(e.what()).find("began the job on the machine, but the machine has no record of it"),
              std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(b.journal_file().string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(m->snapshot().job_id, 0u) << "begin_job was sent";
  EXPECT_TRUE(b.log("m2").empty());
}

TEST(JobRunner, TheIntentIsOnDiskBeforeTheMachineHearsOfTheJob) {
  Bench b;
  auto m = b.machine("m");
  auto link = drivers::open_in_process_link(*m);
  Journal j = b.new_journal();
  EXPECT_FALSE(j.state().begun);
  bool checked = false;
  RunnerHooks h;
  h.poll = [&] {  // asked first right after begin_job: the intent must be on disk by then
    if (!checked) {
      checked = true;
      const JournalState s = read_journal(b.journal_file());
      EXPECT_TRUE(s.begun) << "begin_job went before the intent was recorded";
      EXPECT_EQ(m->snapshot().job_id, b.id);
    }
    return OperatorRequest::none;
  };
  const RunResult r = run_job(*link, b.plan, j, quick(), h);
  EXPECT_EQ(r.outcome, RunResult::Outcome::done);
  EXPECT_TRUE(checked);
  // One intent record, before every confirmation.
  const std::string text = read_text(b.journal_file());
  const auto intent = text.find("\"intent\":\"begin\"");
  ASSERT_NE(intent, std::string::npos) << text;
  EXPECT_EQ(text.find("intent", intent + 10), std::string::npos) << text;
  EXPECT_LT(intent, text.find("{\"confirmed\":0,")) << text;
}

TEST(JobRunner, AJournalThatNeverBeganTheJobBeginsItOnResume) {
  // The controller died after writing the journal's header, before begin_job: the
  // machine was told nothing, so the resumed send begins the job and builds it all.
  Bench b;
  { Journal j = b.new_journal(); }
  auto m = b.machine("m");
  auto link = drivers::open_in_process_link(*m);
  Journal j = Journal::reopen(b.journal_file());
  EXPECT_FALSE(j.state().begun);
  const RunResult r = run_job(*link, b.plan, j, quick());
  EXPECT_EQ(r.outcome, RunResult::Outcome::done);
  EXPECT_TRUE(log_equals(b.log("m"), b.plan.layers));
}

// The intent records the machine's state storage and jobs begun (protocol 1.2). A machine
// that still shows both never made the begin durable (it lost power first): nothing of
// the job was built, and it is begun. One that began another job since is refused.
TEST(JobRunner, ABeginTheMachineNeverMadeDurableIsMadeAgain) {
  Bench b;
  auto m = b.machine("m");
  auto link = drivers::open_in_process_link(*m);
  const drivers::MachineStatus before = drivers::MachineClient(*link).status();
  ASSERT_TRUE(before.store_id.has_value());
  {
    // As the first run left it: the intent on disk, then the power went before the
    // machine made begin_job durable (it never acknowledged it).
    Journal j = b.new_journal();
    j.note_begin(before.store_id, before.jobs_begun);
  }
  Journal j = Journal::reopen(b.journal_file());
  ASSERT_TRUE(j.state().begun);
  EXPECT_EQ(j.state().intent_store, before.store_id);
  std::vector<std::string> notices;
  RunnerHooks h;
  h.notice = [&](const std::string& s) { notices.push_back(s); };
  EXPECT_EQ(run_job(*link, b.plan, j, quick(), h).outcome, RunResult::Outcome::done);
  bool said = false;
  for (const auto& n : notices) said = said || n.find("never took this job's begin") != std::string::npos;
  EXPECT_TRUE(said);
  EXPECT_TRUE(log_equals(b.log("m"), b.plan.layers));
}

TEST(JobRunner, AMachineThatBeganAnotherJobSinceTheIntentIsRefused) {
  Bench b;
  auto m = b.machine("m");
  auto link = drivers::open_in_process_link(*m);
  drivers::MachineClient other(*link);
  const drivers::MachineStatus before = other.status();
  {
    Journal j = b.new_journal();
    j.note_begin(before.store_id, before.jobs_begun);
  }
  // Another controller's job, begun and aborted since: jobs_begun moved on.
  other.begin_job(0x999, 0x42, 1);
  other.abort();
  Journal j = Journal::reopen(b.journal_file());
  try {
    run_job(*link, b.plan, j, quick());
    FAIL() << "expected JobError";
  } catch (const JobError& e) {
    EXPECT_EQ(e.kind(), JobError::Kind::inconsistent);
  }
  EXPECT_TRUE(b.log("m").empty());
}
