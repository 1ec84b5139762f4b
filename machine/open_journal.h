// open_journal.h — the journal of one send, new or continued, with the state rules
// `cloudrp send` and the console share.
//
// Input: the journal's path (journal_path(state dir, job id)), the header for a new one,
// and whether the operator asked to continue (resume). Output: the open Journal:
//   - resume: the existing journal reopened; none, or one of an aborted send, is
//     JobError(no_journal);
//   - not resume: a new journal (replacing one of a finished send); an unfinished one is
//     JobError(other_job) ("continue it with --resume").
// The caller holds the state directory's lock. FormatError from reading or writing.
// new_owner_token(): a random non-zero 64-bit token a controller owns a job with.
// send_journal_header(plan, machine, job, profile): the header of a new journal of that
// plan on that machine: its job id (job_id.h), a new owner token, the planned layers.
// default_state_dir(job): where `cloudrp send` keeps a job's journal when the operator
// names no --state-dir: JOB.state beside the job file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "machine/build_plan.h"
#include "machine/journal.h"

namespace cloudrp::machine {

Journal open_journal(const std::filesystem::path& path, const JournalHeader& header, bool resume);

std::uint64_t new_owner_token();

JournalHeader send_journal_header(const BuildPlan& plan, const std::string& machine, const std::string& job_file,
                                  const std::string& profile_file);

std::filesystem::path default_state_dir(const std::string& job_file);

}  // namespace cloudrp::machine
