// open_journal: a send's journal, new or continued, by the rules `cloudrp send` and the
// console share; the header of a new one and the default state directory.
#include "machine/open_journal.h"

#include <gtest/gtest.h>

#include "machine/job_error.h"
#include "machine/job_id.h"
#include "tests/machine/test_stacks.h"
#include "tests/support/temp_dir.h"

namespace cloudrp::machine {
namespace {

using cloudrp::test::TempDir;

BuildPlan plan_of(std::size_t n) {
  BuildPlan p;
  p.layers = testing::variable_stack(n, 0.05, 0.2);
  return p;
}

JobError::Kind kind_of(const std::filesystem::path& path, const JournalHeader& h, bool resume) {
  try {
    open_journal(path, h, resume);
  } catch (const JobError& e) {
    return e.kind();
  }
  ADD_FAILURE() << "no JobError";
  return JobError::Kind::refused;
}

TEST(OpenJournal, TheHeaderNamesTheJobItsMachineAndItsLayers) {
  const BuildPlan p = plan_of(7);
  const JournalHeader h = send_journal_header(p, "sim-variable", "part.cli", "sim.yaml");
  EXPECT_EQ(h.job_id, job_id(p.layers, "sim-variable"));
  EXPECT_EQ(h.layer_count, 7u);
  EXPECT_EQ(h.job_file, "part.cli");
  EXPECT_EQ(h.profile_file, "sim.yaml");
  EXPECT_EQ(h.machine, "sim-variable");
  EXPECT_NE(h.owner, 0u);
  EXPECT_NE(send_journal_header(p, "sim-variable", "part.cli", "sim.yaml").owner, h.owner);  // a new token
}

TEST(OpenJournal, TheDefaultStateDirectoryLiesBesideTheJob) {
  EXPECT_EQ(default_state_dir("jobs/part.cli"), std::filesystem::path("jobs/part.cli.state"));
}

TEST(OpenJournal, ANewSendStartsAJournalAndAnUnfinishedOneMustBeResumed) {
  TempDir dir;
  const JournalHeader h = send_journal_header(plan_of(3), "sim", "part.cli", "sim.yaml");
  const auto path = journal_path(dir.path, h.job_id);
  {
    Journal j = open_journal(path, h, false);
    j.confirm(0);
  }
  EXPECT_EQ(kind_of(path, h, false), JobError::Kind::other_job);  // "continue it with --resume"
  Journal again = open_journal(path, h, true);
  EXPECT_EQ(again.state().next_unconfirmed(), 1u);
}

TEST(OpenJournal, ResumingNothingOrAnAbortedSendIsRefused) {
  TempDir dir;
  const JournalHeader h = send_journal_header(plan_of(3), "sim", "part.cli", "sim.yaml");
  const auto path = journal_path(dir.path, h.job_id);
  EXPECT_EQ(kind_of(path, h, true), JobError::Kind::no_journal);
  open_journal(path, h, false).finish(JournalState::End::aborted);
  EXPECT_EQ(kind_of(path, h, true), JobError::Kind::no_journal);
}

TEST(OpenJournal, AFinishedSendIsReplacedByANewOne) {
  TempDir dir;
  const JournalHeader h = send_journal_header(plan_of(2), "sim", "part.cli", "sim.yaml");
  const auto path = journal_path(dir.path, h.job_id);
  {
    Journal j = open_journal(path, h, false);
    j.confirm(0);
    j.confirm(1);
    j.finish(JournalState::End::done);
  }
  Journal fresh = open_journal(path, h, false);
  EXPECT_EQ(fresh.state().next_unconfirmed(), 0u);
  EXPECT_EQ(fresh.state().end, JournalState::End::open);
}

}  // namespace
}  // namespace cloudrp::machine
