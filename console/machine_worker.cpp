// The machine's worker thread (console_service.h): which job next, the machine's status
// while idle, and one run of machine::run_job — the runner `cloudrp send` uses — with the
// console's hooks (operator requests, progress, ETA, notices into the history).
#include <fmt/format.h>

#include <filesystem>

#include "console/console_job.h"
#include "console/console_service.h"
#include "drivers/machine_client.h"
#include "machine/fault_advice.h"
#include "machine/job_error.h"
#include "machine/job_runner.h"
#include "machine/journal.h"
#include "machine/open_journal.h"
#include "machine/plan_job.h"
#include "machine/probe_machine.h"
#include "slicer/layers/read_cli.h"

namespace cloudrp::console {
namespace fs = std::filesystem;

// --- the machine's worker -------------------------------------------------------------------------

std::shared_ptr<Job> ConsoleService::next_for(MachineSlot& m) {
  std::shared_ptr<Job> head;
  bool busy = false;
  for (const auto& [id, j] : jobs_) {
    if (j->rec.machine != m.m->id()) continue;
    // A job the machine holds goes first (its resume, its abort, its continuation after a
    // restart), and a failed one the operator resumed.
    if (j->run_wanted && (holds_machine(j->rec.state) || j->rec.state == JobState::failed)) return j;
    busy = busy || holds_machine(j->rec.state);
    if (j->rec.state == JobState::queued && (!head || j->rec.queue_pos < head->rec.queue_pos)) head = j;
  }
  return busy ? nullptr : head;
}

void ConsoleService::worker(MachineSlot& m) {
  std::unique_lock lock(mu_);
  while (!stopping_) {
    std::shared_ptr<Job> j = next_for(m);
    if (!j) {
      lock.unlock();
      idle_status(m);
      lock.lock();
      if (stopping_) break;
      if (!next_for(m)) wake_.wait_for(lock, std::chrono::milliseconds(500));
      continue;
    }
    j->run_wanted = false;
    j->running = true;
    if (j->rec.state == JobState::queued)
      set_state(*j, JobState::building, "runner", "sent to the machine");
    else if (j->rec.state != JobState::building && j->request != Request::abort)
      set_state(*j, JobState::building, "runner", "resumed: the runner continues it from its journal");
    lock.unlock();
    run(m, j);
    lock.lock();
    j->running = false;
  }
}

void ConsoleService::idle_status(MachineSlot& m) {
  if (Clock::now() - m.last_status < std::chrono::seconds(1)) return;
  m.last_status = Clock::now();
  std::string state, fault, reach;
  try {
    if (!m.status_link) m.status_link = m.m->open_link();
    drivers::MachineClient c(*m.status_link);
    if (m.identity.is_null()) {
      const drivers::MachineIdentity id = c.identify();
      nlohmann::json ident = {{"protocol", fmt::format("{}.{}", id.version >> 8, id.version & 0xff)},
                              {"variable", id.variable()},
                              {"thickness_mm", {id.min_thickness_mm(), id.max_thickness_mm()}},
                              {"step_mm", id.step_mm()},
                              {"envelope_mm", {id.envelope_mm(0), id.envelope_mm(1), id.envelope_mm(2)}}};
      std::lock_guard lock(mu_);
      m.identity = std::move(ident);
    }
    const drivers::MachineStatus st = c.status();
    state = std::string(protocol::to_string(st.state));
    if (st.state == drivers::MachineState::fault) fault = machine::machine_error_words(st.error);
  } catch (const std::exception& e) {
    m.status_link.reset();
    state = "unreachable";
    reach = e.what();
  }
  std::lock_guard lock(mu_);
  if (state == m.state && fault == m.fault && reach == m.reach) return;
  m.state = state;
  m.fault = fault;
  m.reach = reach;
  hub_.publish({{"type", "machine"}, {"machine", m.m->id()}, {"state", state}, {"fault", fault}});
}

void ConsoleService::run(MachineSlot& m, const std::shared_ptr<Job>& j) {
  bool word = false;
  std::string cli, name;
  std::int64_t id = 0;
  {
    std::lock_guard lock(mu_);
    word = j->word;
    j->word = false;
    cli = j->rec.cli;
    name = j->rec.name;
    id = j->rec.id;
    j->eta.restart();
    m.state = "building";
  }
  const auto finish = [&](JobState s, const std::string& who, const std::string& text) {
    std::lock_guard lock(mu_);
    j->held = false;
    j->reconnecting = false;
    j->request = Request::none;
    if (s == JobState::failed) j->rec.error = text;
    if (s == JobState::completed) j->rec.layers_built = j->rec.layers;
    set_state(*j, s, who, text);
    m.last_status = {};
  };
  try {
    const machine::PlannedJob planned =
        machine::plan_job(read_cli_from_memory(as_bytes(uploads_.read(cli)), name), m.m->spec(), m.m->profile_path());
    if (!planned.plan)
      return finish(JobState::refused, "runner", machine::describe_problems(planned.problems, m.m->spec()));
    const machine::BuildPlan& plan = *planned.plan;
    std::unique_ptr<drivers::Link> link = m.m->open_link();
    machine::probe_machine(*link, m.m->spec(), m.m->profile_path(), plan);

    const fs::path dir = job_dir(id) / "send";
    const machine::JournalHeader header = machine::send_journal_header(plan, m.m->spec().name, name, m.m->profile_path());
    const fs::path path = machine::journal_path(dir, header.job_id);
    const bool resume = fs::exists(path) && machine::read_journal(path).end == machine::JournalState::End::open;
    machine::Journal journal = machine::open_journal(path, header, resume);
    {
      std::lock_guard lock(mu_);
      j->began = true;
    }
    if (journal.state().end == machine::JournalState::End::done)
      return finish(JobState::completed, "runner", "the journal says every layer was built already");

    machine::RunnerOptions ro;
    ro.give_up_s = options_.give_up_s;
    ro.clear_fault = word;
    ro.resume_held = word;
    ro.continue_held = word;  // the console's Resume is the operator's explicit word
    ro.resume_command = fmt::format("the console's Resume on job {}", id);
    ro.machine_name = fmt::format("{} ({})", m.m->id(), link->describe());
    machine::RunnerHooks hooks;
    hooks.poll = [&]() -> machine::OperatorRequest {
      std::lock_guard lock(mu_);
      const Request r = j->request.load();
      if (r == Request::abort) return machine::OperatorRequest::abort;
      if (r == Request::pause || stopping_) return machine::OperatorRequest::pause;
      if (r == Request::resume) {
        if (j->held) return machine::OperatorRequest::pause;  // stop waiting; run again with the word
        j->request = Request::none;
      }
      return machine::OperatorRequest::none;
    };
    hooks.progress = [&](const machine::RunProgress& p) {
      std::lock_guard lock(mu_);
      const bool built_more = p.built != j->rec.layers_built;
      const bool changed = built_more || p.held != j->held || p.reconnecting != j->reconnecting;
      j->confirmed = p.confirmed;
      j->reconnecting = p.reconnecting;
      m.state = p.reconnecting ? "reconnecting" : p.held ? "paused" : "building";
      if (p.held != j->held) {
        j->held = p.held;
        if (p.held) {
          j->eta.restart();
          set_state(*j, JobState::paused, "machine", j->note.empty() ? "held at the machine" : j->note);
        } else {
          set_state(*j, JobState::building, "machine", "the machine runs the job again");
        }
      }
      if (p.reconnecting) j->eta.restart();
      j->eta.observe(p.built, Clock::now());
      j->rec.layers_built = p.built;
      if (!changed) return;
      save(*j);
      if (built_more) {
        const Eta e = j->eta.eta(p.built);
        hub_.publish({{"type", "layer"}, {"job", id}, {"layers_built", p.built}, {"layers", p.total},
                      {"eta_s", e.remaining_s}, {"eta_basis", e.measured ? "measured" : "plan"}});
      }
    };
    hooks.notice = [&](const std::string& s) {
      std::lock_guard lock(mu_);
      j->note = s;
      event(*j, "notice", "runner", s);
    };
    hooks.confirm = [](const std::string&) { return false; };  // the word comes with Resume
    const machine::RunResult r = machine::run_job(*link, plan, journal, ro, hooks);
    switch (r.outcome) {
      case machine::RunResult::Outcome::done:
        return finish(JobState::completed, "runner",
                      fmt::format("built all {} layers ({} sent this run, {} already held by the machine, "
                                  "{} confirmations recovered, {} reconnects)",
                                  plan.layers.size(), r.sent + r.duplicates, r.duplicates, r.recovered,
                                  r.reconnects));
      case machine::RunResult::Outcome::aborted:
        return finish(JobState::aborted, j->request_who.empty() ? "runner" : j->request_who,
                      fmt::format("aborted with {} of {} layers built", j->rec.layers_built, plan.layers.size()));
      case machine::RunResult::Outcome::paused: {
        std::lock_guard lock(mu_);
        const Request req = j->request.exchange(Request::none);
        j->held = false;
        if (stopping_) {  // the console stops: the machine holds the job until Resume
          set_state(*j, JobState::paused, "server",
                    fmt::format("the console stopped: paused with {} of {} layers sent, the machine holds "
                                "the job; Resume continues it", r.confirmed, plan.layers.size()));
          return;
        }
        if (req == Request::resume) {
          j->run_wanted = true;
          j->word = true;
          j->rec.state = JobState::building;
          save(*j);
          return;
        }
        set_state(*j, JobState::paused, req == Request::pause ? j->request_who : "machine",
                  fmt::format("paused with {} of {} layers sent ({} built): the machine holds the job",
                              r.confirmed, plan.layers.size(), j->rec.layers_built));
        return;
      }
    }
  } catch (const std::exception& e) {
    bool stop = false;
    {
      std::lock_guard lock(mu_);
      stop = stopping_;
    }
    if (!stop) finish(JobState::failed, "runner", e.what());
  }
}


}  // namespace cloudrp::console
