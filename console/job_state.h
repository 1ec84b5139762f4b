// job_state.h — the states of a console job and the operator commands' rules over them.
//
//   slicing -> ready | refused | failed        a cloud sliced in the background; a CLI
//                                              upload goes straight to ready or refused
//   ready --start--> queued                    joins the machine's queue (first in, first out)
//   queued --dequeue--> ready                  leaves the queue
//   queued --(machine free)--> building        the job runner (machine/job_runner.h) streams it
//   building --pause--> paused --resume--> building
//   building -> completed | failed | paused    as the runner returns (held at the machine: paused)
//   failed --resume--> building                the operator fixed the machine: the runner
//                                              continues from the journal, clearing the fault
//   slicing/ready/queued/building/paused --cancel--> aborted
// Any other command on a state is refused (HTTP 409). Pure; never throws.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace cloudrp::console {

enum class JobState { slicing, ready, queued, building, paused, completed, aborted, failed, refused };
enum class Command { start, pause, resume, cancel, dequeue };

const char* to_string(JobState s);
std::optional<JobState> parse_job_state(std::string_view s);
std::optional<Command> parse_command(std::string_view s);
const char* to_string(Command c);

// Whether `c` is allowed in state `s`.
bool allowed(Command c, JobState s);

// The job holds its machine (begun there, not finished): building or paused.
inline bool holds_machine(JobState s) { return s == JobState::building || s == JobState::paused; }

}  // namespace cloudrp::console
