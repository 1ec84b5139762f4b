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
#pragma once

#include <cstdint>
#include <filesystem>

#include "machine/journal.h"

namespace cloudrp::machine {

Journal open_journal(const std::filesystem::path& path, const JournalHeader& header, bool resume);

std::uint64_t new_owner_token();

}  // namespace cloudrp::machine
