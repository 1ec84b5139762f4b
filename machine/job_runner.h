// job_runner.h — stream a planned job to a machine, every layer exactly once, through
// any Link (the runner never knows which backend it holds).
//
// Input: an open Link, the BuildPlan (its layers are machine layers 0..N-1), the job's
// Journal (header: job id, owner token, N; what the machine confirmed so far), options
// and hooks. Output: done, paused or aborted; everything else is a JobError whose
// message says what happened and what to do next. Protocol: docs/protocol.md; the
// exactly-once argument: docs/sending.md.
//
// On every (re)connect the runner reconciles, before sending anything:
//   - the machine's status names the job (job id + owner). Another job running, or this
//     job owned by another token: JobError(other_job).
//   - begin_job(id, owner, N) opens the job or re-attaches to it; the machine's
//     last committed index is the ground truth of what it holds. Layers it holds that
//     the journal lacks (the confirmation was lost in a crash) are added to the journal;
//     a journal confirmation the machine does not hold, or a last committed layer
//     whose CRC is not the plan's, is JobError(inconsistent) and nothing is sent. So is
//     a machine without the job when the journal's intent record says begin_job may
//     have reached it (journal.h): the journal lags the machine by one acknowledgement,
//     so "no confirmation" does not mean "nothing built". The intent record is written
//     and fsync'd before the first begin_job; a journal without it told the machine
//     nothing, and the job is begun.
//   - a paused job is resumed by the runner only when the machine says it paused
//     because it restarted (register 44, pause cause `restart`: a power cut). Held for
//     any other reason — at the machine's panel, by a pause command, after a cleared
//     fault, or by a protocol 1.0 machine that does not say — it is the operator's:
//     the runner says so once ("paused at the machine: press resume there or run
//     `... --resume`") and waits, polling, honouring operator requests, until the
//     machine runs again; then it reconciles and carries on. At the first attach of a
//     run with options.resume_held (the operator ran --resume) it resumes any hold but
//     two: a job the machine held after losing power in the middle of a layer (pause
//     cause `interrupted`: that layer is half built, and is built again from its start)
//     and a hold made at the machine's panel (someone there stopped it). Those need the
//     operator's explicit word as well: options.continue_held (--continue-held) or yes
//     to hooks.confirm; without it the runner explains the hold and returns paused.
//     Never released by the runner on its own, at any attach.
//     A machine in fault is cleared only at the first attach with options.clear_fault
//     (the operator said --resume after fixing it), else JobError(machine_fault).
// The Modbus links reconnect by themselves, so a machine restart may show only as a
// queue that stays full or a paused job; both send the runner back to reconcile.
// Then it sends layer next, next+1, ... and records each in the journal as soon as the
// machine acknowledges it (ok or duplicate), then waits until the machine has built
// all N. A LinkError (timeout, disconnected, corrupt, io, connect) sends it to
// reconnect with exponential backoff (options.backoff_*), then reconcile again; if the
// machine stays unreachable for options.give_up_s, JobError(lost_machine) tells the
// operator to run --resume once it is back. Operator requests (hooks.poll) are honoured
// between layers and while waiting: pause holds the job on the machine (continue with
// --resume), abort ends it there and in the journal.
//
// Blocking; one thread. Hooks are called on that thread.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "drivers/link.h"
#include "machine/build_plan.h"
#include "machine/journal.h"

namespace cloudrp::machine {

struct RunnerOptions {
  int backoff_first_ms = 100;   // first wait before reconnecting
  int backoff_max_ms = 5000;    // the wait doubles up to this
  int give_up_s = 120;          // machine unreachable this long: stop (JobError lost_machine)
  int poll_ms = 50;             // status polling while waiting for the build to finish
  int stall_s = 600;            // no layer built this long (not paused): JobError(stalled)
  int progress_status_ms = 250; // while streaming, read the machine's built count this often
  int queue_check_ms = 2000;    // machine queue full this long: look at its state (paused? fault?)
  bool wait_until_built = true; // return only when the machine has built every layer
  bool clear_fault = false;     // first attach: a fault on this job may be cleared (operator fixed it)
  bool resume_held = false;     // first attach: a job held paused is resumed (--resume), except
                                // the two holds below, which need the operator's explicit word
  bool continue_held = false;   // that word (--continue-held): also release, at the first attach,
                                // a job interrupted in the middle of a layer by a power cut, or
                                // held at the machine's panel
  std::string resume_command = "cloudrp send JOB --profile PROFILE --resume";  // for messages
  std::string machine_name = "machine";  // for messages
};

enum class OperatorRequest { none, pause, abort };

struct RunProgress {
  std::size_t confirmed = 0;    // layers the machine confirmed holding
  std::size_t built = 0;        // layers the machine reports built
  std::size_t total = 0;        // N
  double remaining_s = 0.0;     // the plan's estimate for the layers not built yet
  bool reconnecting = false;    // the link is down, the runner is trying to reconnect
  bool held = false;            // the machine holds the job paused; waiting for the operator
};

struct RunnerHooks {
  std::function<OperatorRequest()> poll;                 // asked between layers
  std::function<void(const RunProgress&)> progress;      // after each layer and while waiting
  std::function<void(const std::string&)> notice;        // reconnects, reconciliation, resumes
  // The operator's word, asked (on a terminal) when --resume finds a hold that needs it
  // and continue_held is not set: true to release it. Unset or false: not released.
  std::function<bool(const std::string& question)> confirm;
};

struct RunResult {
  enum class Outcome { done, paused, aborted };
  Outcome outcome = Outcome::done;
  std::size_t first_sent = 0;    // the first layer this run had to send
  std::size_t sent = 0;          // layers this run sent (acknowledged as new)
  std::size_t duplicates = 0;    // layers the machine already held when resent
  std::size_t recovered = 0;     // confirmations found on the machine, missing from the journal
  std::size_t reconnects = 0;
  std::size_t confirmed = 0;     // at the end
  std::size_t built = 0;         // at the end
};

RunResult run_job(drivers::Link& link, const BuildPlan& plan, Journal& journal,
                  const RunnerOptions& options = {}, const RunnerHooks& hooks = {});

}  // namespace cloudrp::machine
