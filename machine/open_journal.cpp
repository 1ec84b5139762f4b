#include "machine/open_journal.h"

#include <fmt/format.h>

#include <random>

#include "machine/job_error.h"
#include "machine/job_id.h"

namespace cloudrp::machine {

namespace fs = std::filesystem;

Journal open_journal(const fs::path& path, const JournalHeader& header, bool resume) {
  const bool exists = fs::exists(path);
  if (resume) {
    if (!exists)
      throw JobError(JobError::Kind::no_journal,
                     fmt::format("nothing to resume: no journal of this job for this machine in "
                                 "{} (the job or the profile changed, or it was never sent); send "
                                 "without --resume to start it", path.parent_path().string()));
    const JournalState s = read_journal(path);
    if (s.end == JournalState::End::aborted)
      throw JobError(JobError::Kind::no_journal,
                     fmt::format("nothing to resume: the send was aborted ({}); send without "
                                 "--resume to build the job anew", path.string()));
    return Journal::reopen(path);
  }
  if (exists) {
    const JournalState s = read_journal(path);
    if (s.end == JournalState::End::open)
      throw JobError(JobError::Kind::other_job,
                     fmt::format("an unfinished send of this job exists ({} of {} layers "
                                 "confirmed, journal {}): continue it with --resume",
                                 s.confirmed_count, s.header.layer_count, path.string()));
  }
  return Journal::create(path, header);
}

std::uint64_t new_owner_token() {
  std::random_device rd;
  std::uint64_t v = 0;
  while (v == 0) v = (std::uint64_t{rd()} << 32) ^ rd();
  return v;
}

JournalHeader send_journal_header(const BuildPlan& plan, const std::string& machine, const std::string& job_file,
                                  const std::string& profile_file) {
  return JournalHeader{job_id(plan.layers, machine), new_owner_token(), plan.layers.size(), job_file, profile_file,
                       machine};
}

std::filesystem::path default_state_dir(const std::string& job_file) { return std::filesystem::path(job_file + ".state"); }

}  // namespace cloudrp::machine
