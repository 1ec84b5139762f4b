#include "machine/job_runner.h"

#include <fmt/format.h>

#include <chrono>
#include <memory>
#include <optional>
#include <thread>

#include "drivers/machine_client.h"
#include "drivers/protocol/crc32.h"
#include "machine/fault_advice.h"
#include "machine/job_error.h"
#include "machine/job_id.h"

namespace cloudrp::machine {

namespace {

using Clock = std::chrono::steady_clock;
using drivers::LinkErrc;
using drivers::MachineStatus;
using protocol::MachineState;

bool active(MachineState s) {
  return s == MachineState::receiving || s == MachineState::building ||
         s == MachineState::paused || s == MachineState::fault;
}

bool transient(const drivers::LinkError& e) {
  switch (e.code()) {
    case LinkErrc::timeout:
    case LinkErrc::disconnected:
    case LinkErrc::corrupt:
    case LinkErrc::io:
    case LinkErrc::connect:
      return true;
    case LinkErrc::exception:
      return e.device_code() == 6;  // busy beyond the client's own retries
    case LinkErrc::bad_uri:
      return false;
  }
  return false;
}

class Runner {
 public:
  Runner(drivers::Link& link, const BuildPlan& plan, Journal& journal, const RunnerOptions& o,
         const RunnerHooks& h)
      : link_(link), plan_(plan), journal_(journal), o_(o), h_(h),
        n_(journal.state().header.layer_count), begun_before_(journal.state().begun) {
    if (n_ != plan.layers.size())
      throw JobError(JobError::Kind::inconsistent,
                     fmt::format("the journal {} is for {} layers, the plan has {}: it belongs to "
                                 "another job", journal.path().string(), n_, plan.layers.size()));
  }

  RunResult run() {
    result_.first_sent = journal_.state().next_unconfirmed();
    for (;;) {
      try {
        if (!client_) client_ = make_client();
        if (queue_stuck_) {
          queue_stuck_ = false;
          check_machine(client_->status());
        }
        if (!attached_ && attach()) return finish();
        if (!stream()) return finish();
        if (o_.wait_until_built && !wait_built()) return finish();
        journal_.finish(JournalState::End::done);
        result_.outcome = RunResult::Outcome::done;
        return finish();
      } catch (const drivers::LinkError& e) {
        if (!transient(e))
          throw JobError(JobError::Kind::machine_fault,
                         fmt::format("{}: {} at layer {} of {}; check the machine and the "
                                     "connection, then run `{}`",
                                     o_.machine_name, e.what(), next_, n_, o_.resume_command));
        recover(e);
      } catch (const Reattach&) {
        attached_ = false;
      } catch (const drivers::DeviceError& e) {
        if (e.result() != protocol::Result::queue_full)
          throw JobError(JobError::Kind::machine_fault,
                         fmt::format("{}: {}", o_.machine_name, advise(e, next_, n_, o_.resume_command)));
        queue_stuck_ = true;  // the queue stays full: look at the machine, inside the try
      }
    }
  }

 private:
  // Thrown to go back to attach(): the machine needs reconciling again.
  struct Reattach {};

  std::unique_ptr<drivers::MachineClient> make_client() {
    drivers::ClientOptions co;
    co.queue_wait_ms = o_.queue_check_ms;  // a full queue comes back to check_machine()
    return std::make_unique<drivers::MachineClient>(link_, co);
  }

  // The machine is not taking or not building layers: decide from its status. A job
  // paused that this runner did not pause (the machine's restart after a power cut
  // leaves it paused; the Modbus link reconnects by itself, so the runner may not have
  // seen the link go) is re-attached and resumed; a fault stops the send; no layer built
  // for stall_s is a stall.
  void check_machine(const MachineStatus& st) {
    note_built(st.layers_completed);
    if (st.state == MachineState::fault)
      throw JobError(JobError::Kind::machine_fault,
                     fmt::format("{}: the machine reports {} while building layer {} of {}: {}, "
                                 "then run `{}` (the fault is cleared and the job continues)",
                                 o_.machine_name, machine_error_words(st.error), st.layers_completed,
                                 n_, machine_error_todo(st.error), o_.resume_command));
    if (st.state == MachineState::aborted) {
      journal_.finish(JournalState::End::aborted);
      throw JobError(JobError::Kind::no_journal,
                     fmt::format("{}: the job was aborted at the machine after {} of {} layers",
                                 o_.machine_name, st.layers_completed, n_));
    }
    if (st.job_id != job_id() || !st.owned_by(owner()) || st.state == MachineState::paused ||
        st.state == MachineState::idle) {
      notice(fmt::format("the machine {} (state {}, {} layers built): reconciling again",
                         st.state == MachineState::paused ? "holds the job paused" : "no longer holds the job",
                         protocol::to_string(st.state), st.layers_completed));
      throw Reattach{};
    }
    if (Clock::now() - built_changed_ > std::chrono::seconds(o_.stall_s))
      throw JobError(JobError::Kind::stalled,
                     fmt::format("{}: the machine has not finished a layer in {} s (built {} of "
                                 "{}, state {}); check it, then run `{}`",
                                 o_.machine_name, o_.stall_s, st.layers_completed, n_,
                                 protocol::to_string(st.state), o_.resume_command));
  }

  void note_built(std::size_t built) {
    if (built != built_ || !built_seen_) {
      built_ = built;
      built_seen_ = true;
      built_changed_ = Clock::now();
    }
  }

  std::uint64_t job_id() const { return journal_.state().header.job_id; }
  std::uint64_t owner() const { return journal_.state().header.owner; }

  void notice(const std::string& s) const {
    if (h_.notice) h_.notice(s);
  }
  OperatorRequest poll() const { return h_.poll ? h_.poll() : OperatorRequest::none; }

  RunResult finish() {
    result_.confirmed = journal_.state().confirmed_count;
    return result_;
  }

  void report(bool reconnecting = false, bool held = false) {
    if (!h_.progress) return;
    RunProgress p;
    p.held = held;
    p.confirmed = journal_.state().confirmed_count;
    p.built = built_;
    p.total = n_;
    p.remaining_s = plan_.remaining_time_s(built_);
    p.reconnecting = reconnecting;
    h_.progress(p);
  }

  std::uint32_t crc_of(std::size_t i) const {
    const auto words = protocol::encode_payload(payload(i));
    return protocol::crc32_words(words);
  }
  protocol::LayerPayload payload(std::size_t i) const {
    return make_payload(plan_.layers.layers[i], plan_.layers.z_bottom(i),
                        plan_.exposure.empty() ? nullptr : &plan_.exposure[i]);
  }

  [[noreturn]] void inconsistent(const std::string& what) const {
    throw JobError(JobError::Kind::inconsistent,
                   fmt::format("{}: {}. Nothing more is sent, so no layer is built twice: check "
                               "the part on the platform; to build this job again from layer 0, "
                               "clear the platform, remove {} and send again",
                               o_.machine_name, what, journal_.path().string()));
  }

  // Returns true when there is nothing left to do (the machine had built everything), or
  // the run stops here with result_.outcome set (a hold that needs the operator's word).
  bool attach() {
    const JournalState& js = journal_.state();
    MachineStatus st = client_->status();
    const bool ours = st.job_id == job_id();
    if (st.job_id != 0 && !ours && active(st.state))
      throw JobError(JobError::Kind::other_job,
                     fmt::format("{}: the machine is {} another job (job {}, {} of {} layers "
                                 "built); wait for it to finish or abort it at the machine, then "
                                 "run `{}`",
                                 o_.machine_name, protocol::to_string(st.state), to_hex(st.job_id),
                                 st.layers_completed, st.layer_count, o_.resume_command));
    if (ours && !st.owned_by(owner()) && active(st.state))
      throw JobError(JobError::Kind::other_job,
                     fmt::format("{}: another controller owns this job on the machine (owner "
                                 "fingerprint {:08x}, the journal's token has {:08x}); stop that "
                                 "controller, or abort the job at the machine and send again",
                                 o_.machine_name, st.owner_fingerprint,
                                 protocol::owner_fingerprint(owner())));
    const bool held = ours && st.owned_by(owner());
    if (held && st.state == MachineState::aborted) {
      journal_.finish(JournalState::End::aborted);
      throw JobError(JobError::Kind::no_journal,
                     fmt::format("{}: the job was aborted at the machine after {} of {} layers; "
                                 "clear the platform and send again (without --resume) to build "
                                 "it anew", o_.machine_name, st.layers_completed, n_));
    }
    // The journal lags the machine by up to one acknowledgement: with no confirmation in
    // it, a machine that took layer 0 (its ack lost) and then lost the job looks like one
    // never told. The intent record tells them apart: once begin_job may have reached the
    // machine (an earlier run wrote the intent, or this run's begin was acknowledged), a
    // machine without the job is not given it again.
    // A machine that shows the same state storage and the same count of jobs begun as the
    // intent recorded never made that begin_job durable (it lost power first, or never got
    // it): it built nothing of the job, which is begun now as if for the first time.
    const bool begin_never_took = !held && js.confirmed_count == 0 && begun_before_ && !begin_acked_ &&
                                  js.intent_store && st.store_id && *js.intent_store == *st.store_id &&
                                  js.intent_jobs_begun == st.jobs_begun;
    if (begin_never_took)
      notice(fmt::format("the machine never took this job's begin (same state storage, still {} jobs "
                         "begun on it): it built nothing of it; beginning it now", st.jobs_begun));
    if (!held && js.confirmed_count == 0 && (begun_before_ || begin_acked_) && !begin_never_took)
      inconsistent(fmt::format("the journal records that this controller began the job on the "
                               "machine, but the machine has no record of it (it reports {}, job "
                               "{}): it lost its state or was given another job since, and may "
                               "have built a layer whose acknowledgement was lost",
                               protocol::to_string(st.state), to_hex(st.job_id)));
    if (!held && js.confirmed_count > 0)
      inconsistent(fmt::format("the journal records {} layers (up to layer {}) confirmed by the "
                               "machine, but the machine has no record of this job (it reports "
                               "{}, job {}): it lost its state or was given another job",
                               js.confirmed_count, js.next_unconfirmed() - 1,
                               protocol::to_string(st.state), to_hex(st.job_id)));
    if (held && st.state == MachineState::done) {
      reconcile(st);
      note_built(st.layers_completed);
      journal_.finish(JournalState::End::done);
      result_.outcome = RunResult::Outcome::done;
      result_.built = built_;
      notice("the machine had already built every layer of this job");
      return true;
    }
    // Durable before the first command that changes the machine, with what the machine
    // shows of its storage now (the test above, on a later attach).
    journal_.note_begin(st.store_id, st.jobs_begun);
    const drivers::JobStart start = client_->begin_job(job_id(), owner(), static_cast<std::uint32_t>(n_));
    begin_acked_ = true;
    st = start.status;
    reconcile(st);
    note_built(st.layers_completed);
    if (start.resumed)
      notice(fmt::format("re-attached to the job on the machine: it holds layers 0..{} and has "
                         "built {}; continuing at layer {}",
                         static_cast<long long>(st.next_index()) - 1, st.layers_completed, next_));
    const bool first = first_attach_;
    first_attach_ = false;
    bool cleared = false;  // this runner cleared the fault, as asked: it resumes too
    if (st.state == MachineState::fault) {
      if (!o_.clear_fault || !first)
        throw JobError(JobError::Kind::machine_fault,
                       fmt::format("{}: the machine reports {} at layer {} of {}: {}, then run `{}`",
                                   o_.machine_name, machine_error_words(st.error), st.layers_completed,
                                   n_, machine_error_todo(st.error), o_.resume_command));
      notice(fmt::format("clearing the machine's fault ({}) as asked", machine_error_words(st.error)));
      client_->clear_fault();
      cleared = true;
      st = client_->status();
    }
    if (st.state == MachineState::paused) {
      const auto cause = st.pause_cause;
      const bool needs_word =
          cause == protocol::PauseCause::interrupted || cause == protocol::PauseCause::panel;
      if (needs_word && o_.resume_held && first && !cleared) {
        const std::string why = hold_words(st);
        if (o_.continue_held ||
            (h_.confirm && h_.confirm(fmt::format("{}. Continue the job at layer {}? [y/N] ",
                                                  why, st.layers_completed)))) {
          notice(fmt::format("{}; continuing at layer {} as the operator said", why,
                             st.layers_completed));
          client_->resume();
          attached_ = true;
          down_since_.reset();
          return false;
        }
        notice(fmt::format("{}. Check the part; to go on, run `{} --continue-held`, or release "
                           "the hold at the machine", why, o_.resume_command));
        result_.outcome = RunResult::Outcome::paused;
        return true;
      }
      if (cause == protocol::PauseCause::restart) {
        notice(fmt::format("the machine restarted (a power cut?) and held the job paused with "
                           "{} layers built; resuming at layer {}", st.layers_completed, next_));
        client_->resume();
      } else if (cleared || (o_.resume_held && first)) {
        notice(fmt::format("the machine held the job ({}); resuming at layer {} as asked",
                           cause ? protocol::to_string(*cause) : "paused", next_));
        client_->resume();
      } else {
        if (wait_while_held(st)) return true;
        throw Reattach{};  // it runs again: reconcile from scratch
      }
    }
    attached_ = true;
    down_since_.reset();
    return false;
  }

  void reconcile(const MachineStatus& st) {
    const std::size_t machine_next = st.next_index();
    const JournalState& js = journal_.state();
    if (machine_next > n_)
      inconsistent(fmt::format("the machine holds {} layers of a {}-layer job", machine_next, n_));
    for (std::size_t i = machine_next; i < n_; ++i)
      if (js.confirmed[i])
        inconsistent(fmt::format("the journal records layer {} as confirmed, but the machine's "
                                 "record ends {}", i,
                                 machine_next == 0 ? std::string("before layer 0")
                                                   : fmt::format("at layer {}", machine_next - 1)));
    if (st.has_committed && st.last_crc != crc_of(st.last_committed))
      inconsistent(fmt::format("the machine's layer {} is not this job's (CRC {:08x}, the plan's "
                               "is {:08x})", st.last_committed, st.last_crc, crc_of(st.last_committed)));
    std::size_t added = 0;
    for (std::size_t i = 0; i < machine_next; ++i)
      if (!js.confirmed[i]) {
        journal_.confirm(i);
        ++added;
      }
    if (added > 0)
      notice(fmt::format("the machine holds {} layer(s) the journal had not recorded (their "
                         "confirmation was lost); recorded them", added));
    result_.recovered += added;
    next_ = machine_next;
  }

  bool honour(OperatorRequest r) {
    if (r == OperatorRequest::pause) {
      client_->pause();
      result_.outcome = RunResult::Outcome::paused;
      notice(fmt::format("paused at layer {} of {}; continue with `{}`", next_, n_, o_.resume_command));
      return true;
    }
    if (r == OperatorRequest::abort) {
      client_->abort();
      journal_.finish(JournalState::End::aborted);
      result_.outcome = RunResult::Outcome::aborted;
      notice(fmt::format("aborted at layer {} of {}", next_, n_));
      return true;
    }
    return false;
  }

  // The hold in words, with what it means for the part.
  std::string hold_words(const MachineStatus& st) const {
    if (st.pause_cause == protocol::PauseCause::interrupted)
      return fmt::format("the machine lost power in the middle of building layer {} of {}: that "
                         "layer is half built, and continuing builds it again from its start "
                         "({} layers built before it)", st.layers_completed, n_, st.layers_completed);
    return fmt::format("the job is held at the machine's panel ({} of {} layers built): someone "
                       "there paused it", st.layers_completed, n_);
  }

  // The machine holds the job paused and it is not the runner's to resume: tell the
  // operator once per hold, then wait until the machine runs again (false) or the
  // operator asks for pause or abort here (true, outcome set).
  bool wait_while_held(MachineStatus st) {
    if (!held_noticed_) {
      held_noticed_ = true;
      const auto cause = st.pause_cause;
      const std::string why =
          !cause ? "the machine (protocol 1.0) does not say why"
          : *cause == protocol::PauseCause::panel ? "at the machine's panel"
          : *cause == protocol::PauseCause::interrupted
              ? fmt::format("it lost power in the middle of layer {}, which is half built: check "
                            "the part", st.layers_completed)
              : std::string(protocol::to_string(*cause));
      const bool needs_word = cause && (*cause == protocol::PauseCause::panel ||
                                        *cause == protocol::PauseCause::interrupted);
      notice(fmt::format("paused at the machine ({}, {} of {} layers built): press resume there "
                         "or run `{}{}`; waiting", why, st.layers_completed, n_, o_.resume_command,
                         needs_word ? " --continue-held" : ""));
    }
    for (;;) {
      note_built(st.layers_completed);
      report(false, true);
      const OperatorRequest r = poll();
      if (r == OperatorRequest::pause) {  // the machine holds it already: just stop here
        result_.outcome = RunResult::Outcome::paused;
        notice(fmt::format("left paused at layer {} of {}; continue with `{}`", next_, n_,
                           o_.resume_command));
        return true;
      }
      if (honour(r)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(o_.poll_ms));
      st = client_->status();
      if (st.state != MachineState::paused) break;
    }
    held_noticed_ = false;
    built_changed_ = Clock::now();  // the hold was not a stall
    notice(fmt::format("the machine runs the job again ({}); continuing", protocol::to_string(st.state)));
    return false;
  }

  // Returns false when the operator paused or aborted.
  bool stream() {
    auto last_status = Clock::now();
    for (std::size_t i = next_; i < n_; ++i) {
      if (honour(poll())) return false;
      const drivers::SendResult r = client_->send_layer(static_cast<std::uint32_t>(i), payload(i));
      journal_.confirm(i);
      next_ = i + 1;
      ++(r.duplicate ? result_.duplicates : result_.sent);
      if (Clock::now() - last_status >= std::chrono::milliseconds(o_.progress_status_ms)) {
        note_built(client_->status().layers_completed);
        last_status = Clock::now();
      }
      report();
    }
    return true;
  }

  bool wait_built() {
    for (;;) {
      const MachineStatus st = client_->status();
      note_built(st.layers_completed);
      result_.built = built_;
      if (built_ >= n_ || (st.state == MachineState::done && st.job_id == job_id())) return true;
      check_machine(st);  // paused, fault, aborted, another job, or a stall
      report();
      if (honour(poll())) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(o_.poll_ms));
    }
  }

  void recover(const drivers::LinkError& first) {
    attached_ = false;
    if (!down_since_) down_since_ = Clock::now();
    notice(fmt::format("lost the machine at layer {} of {} ({}); reconnecting", next_, n_, first.what()));
    int wait_ms = o_.backoff_first_ms;
    std::string last = first.what();
    for (;;) {
      report(true);
      if (poll() != OperatorRequest::none)
        throw JobError(JobError::Kind::lost_machine,
                       fmt::format("{}: stopped by the operator while the machine was unreachable "
                                   "at layer {} of {} ({}); the journal keeps the job: run `{}` "
                                   "once the machine is back", o_.machine_name, next_, n_, last,
                                   o_.resume_command));
      if (Clock::now() - *down_since_ > std::chrono::seconds(o_.give_up_s))
        throw JobError(JobError::Kind::lost_machine,
                       fmt::format("{}: no answer from the machine for {} s at layer {} of {} "
                                   "({}); the journal keeps the job: once the machine is back, "
                                   "run `{}`", o_.machine_name, o_.give_up_s, next_, n_, last,
                                   o_.resume_command));
      std::this_thread::sleep_for(std::chrono::milliseconds(wait_ms));
      wait_ms = std::min(wait_ms * 2, o_.backoff_max_ms);
      try {
        link_.reconnect();
        client_ = make_client();
        client_->identify();
        ++result_.reconnects;
        notice(fmt::format("reconnected to {}", link_.describe()));
        return;
      } catch (const drivers::LinkError& e) {
        if (!transient(e)) throw;
        last = e.what();
      }
    }
  }

  drivers::Link& link_;
  const BuildPlan& plan_;
  Journal& journal_;
  const RunnerOptions& o_;
  const RunnerHooks& h_;
  const std::size_t n_;
  const bool begun_before_;     // the journal held the intent record when this run began
  bool begin_acked_ = false;    // this run's begin_job was answered
  std::unique_ptr<drivers::MachineClient> client_;
  bool attached_ = false;
  bool first_attach_ = true;    // the options' --resume permissions apply here only
  bool held_noticed_ = false;   // the operator was told about the current hold
  bool queue_stuck_ = false;
  std::size_t next_ = 0;
  std::size_t built_ = 0;
  bool built_seen_ = false;
  Clock::time_point built_changed_ = Clock::now();
  std::optional<Clock::time_point> down_since_;
  RunResult result_;
};

}  // namespace

RunResult run_job(drivers::Link& link, const BuildPlan& plan, Journal& journal,
                  const RunnerOptions& options, const RunnerHooks& hooks) {
  return Runner(link, plan, journal, options, hooks).run();
}

}  // namespace cloudrp::machine
