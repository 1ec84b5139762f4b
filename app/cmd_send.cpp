// cloudrp send — plan a job for a machine, refuse what it cannot build, stream every
// layer exactly once, resume after any failure (docs/sending.md).
//
//   cloudrp send JOB.cli --profile P.yaml [--connect URI] [--resume [--continue-held]]
//                [--dry-run] [--state-dir DIR] [--plan-only] [--give-up-s S]
//
// This file only wires machine/ together: profile -> spec, job check, probe, plan,
// journal, runner; a progress bar; SIGINT -> pause or abort; --dry-run puts an
// in-process sim::SimMachine for the profile behind the in-process link.
// Exit codes: 0 done, 1 error, 2 usage, 3 paused, 4 aborted.
#include <fmt/format.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "app/command_registry.h"
#include "app/progress_bar.h"
#include "config/machine_profile.h"
#include "drivers/in_process_link.h"
#include "drivers/link.h"
#include "drivers/machine_client.h"
#include "drivers/protocol/state_dir_lock.h"
#include "machine/build_plan.h"
#include "machine/job_error.h"
#include "machine/job_runner.h"
#include "machine/journal.h"
#include "machine/open_journal.h"
#include "machine/plan_job.h"
#include "machine/probe_machine.h"
#include "machine/spec_from_profile.h"
#include "machine/wire_check.h"
#include "sim/sim_machine.h"
#include "slicer/layers/read_cli.h"

namespace {

namespace fs = std::filesystem;
using namespace cloudrp;
using machine::JobError;

struct SendOptions {
  std::string job;
  std::string profile;
  std::string connect;
  std::string state_dir;
  bool resume = false;
  bool continue_held = false;
  bool dry_run = false;
  bool plan_only = false;
  int give_up_s = 120;
  int dry_run_layer_ms = 0;
};

// --- SIGINT: noted by the handler, acted on between layers -------------------------
volatile std::sig_atomic_t g_interrupts = 0;

extern "C" void on_sigint(int) {
  g_interrupts = g_interrupts + 1;
  if (g_interrupts >= 2) {  // a second Ctrl-C before the first was handled: die now
    std::signal(SIGINT, SIG_DFL);
    std::raise(SIGINT);
  }
}

struct SigintGuard {
  struct sigaction old {};
  SigintGuard() {
    struct sigaction sa {};
    sa.sa_handler = on_sigint;
    sa.sa_flags = SA_RESTART;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old);
    g_interrupts = 0;
  }
  ~SigintGuard() { sigaction(SIGINT, &old, nullptr); }
};

machine::OperatorRequest ask_operator(app::ProgressBar& bar, std::size_t next, std::size_t n) {
  if (g_interrupts == 0) return machine::OperatorRequest::none;
  bar.finish();
  machine::OperatorRequest r = machine::OperatorRequest::pause;
  if (::isatty(STDIN_FILENO) && ::isatty(STDERR_FILENO)) {
    for (;;) {
      std::fprintf(stderr, "interrupted at layer %zu of %zu: [p]ause, [a]bort or [c]ontinue? ", next, n);
      std::fflush(stderr);
      std::string answer;
      if (!std::getline(std::cin, answer)) break;  // EOF: pause
      const char c = answer.empty() ? ' ' : static_cast<char>(std::tolower(answer[0]));
      if (c == 'p') break;
      if (c == 'a') { r = machine::OperatorRequest::abort; break; }
      if (c == 'c') { r = machine::OperatorRequest::none; break; }
    }
  }
  g_interrupts = 0;
  return r;
}

// --- printing ------------------------------------------------------------------------
std::string hms(double s) {
  const long t = static_cast<long>(s + 0.5);
  return fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
}

void print_plan(const machine::BuildPlan& p, const machine::MachineSpec& m, const LayerStack& job,
                const std::string& job_file, const machine::LayerReading& reading) {
  fmt::print("plan: {} for {} ({})\n", job_file, m.name,
             m.variable_thickness
                 ? fmt::format("variable thickness {}..{} mm{}", m.min_thickness_mm, m.max_thickness_mm,
                               m.thickness_step_mm > 0 ? fmt::format(", step {} mm", m.thickness_step_mm) : "")
                 : fmt::format("fixed thickness {} mm", m.fixed_thickness_mm));
  fmt::print("  reading: {}\n", reading.describe());
  if (p.mode == machine::BuildPlan::Mode::resampled) {
    fmt::print("  {} layers: the {} job layers resampled into uniform {} mm layers, {} vertices\n",
               p.layers.size(), job.size(), m.fixed_thickness_mm, p.vertices);
    const std::size_t thinner = p.thinner_layers;
    if (thinner > 0)
      fmt::print("  note: {} job layers are thinner than {} mm and lose their detail; "
                 "`cloudrp resample {} --thickness {} -o OUT.cli --cloud CLOUD --tol EPS` "
                 "measures the error of the uniform stack\n",
                 thinner, m.fixed_thickness_mm, job_file, m.fixed_thickness_mm);
  } else
    fmt::print("  {} layers: {}{}, {} vertices\n", p.layers.size(), machine::to_string(p.mode),
               p.mode == machine::BuildPlan::Mode::snapped
                   ? (p.max_snap_shift_mm > 0 ? fmt::format(" (largest z shift {:.4f} mm)", p.max_snap_shift_mm)
                                              : std::string(" (all were on it already)"))
                   : "",
               p.vertices);
  if (m.scan) {
    std::size_t segments = 0;
    for (const Layer& l : p.layers.layers)
      for (const Hatches& h : l.hatches) segments += h.ends.size() / 2;
    fmt::print("  scan vectors: {}, {} hatch segments; exposure per layer holds E = P/(v·h·t) at "
               "its reference ({} W at {} mm/s, h {} mm, t {} mm){}\n",
               p.vectors_made ? "made for this machine (scan.in_send)" : "the job's own", segments,
               m.scan->hatch.power_w, m.scan->hatch.speed_mm_s, m.scan->hatch_spacing_mm,
               m.scan->reference_thickness_mm,
               p.unreached.empty() ? std::string()
                                   : fmt::format("; layers {} cannot reach it within the laser's limits",
                                                 machine::layer_list(p.unreached)));
    fmt::print("  estimated build time {} ({} s per layer to recoat + {} of scanning: vectors at their "
               "speeds, jumps at {} mm/s)\n",
               hms(p.build_time_s), m.layer_time_s, hms(p.scan_time_s), m.scan->jump_speed_mm_s);
  } else if (m.timing_assumed)
    fmt::print("  estimated build time {} (assumed {} s per layer: the profile has no timing section)\n",
               hms(p.build_time_s), m.layer_time_s);
  else
    fmt::print("  estimated build time {} (the profile's timing: {} s per layer + {} s/mm² + {} s/mm "
               "of contour)\n",
               hms(p.build_time_s), m.layer_time_s, m.area_time_s_per_mm2, m.contour_time_s_per_mm);
  if (m.variable_thickness)
    fmt::print("  as {} uniform {} mm layers it would take {}: variable layers save {:.1f} %\n",
               p.uniform_layers, p.uniform_thickness_mm, hms(p.uniform_time_s), 100.0 * p.saving());
  else
    fmt::print("  a variable-thickness machine would build the {} job layers in {}: {:.1f} % less\n",
               p.variable_layers, hms(p.variable_time_s), 100.0 * p.saving());
  std::fflush(stdout);
}

std::string resume_command(const SendOptions& o) {
  std::string s = fmt::format("cloudrp send {} --profile {}", o.job, o.profile);
  if (!o.connect.empty()) s += " --connect " + o.connect;
  if (!o.state_dir.empty()) s += " --state-dir " + o.state_dir;
  return s + " --resume";
}

struct TempDir {
  fs::path path;
  TempDir() {
    std::string t = (fs::temp_directory_path() / "cloudrp-dry-run-XXXXXX").string();
    if (::mkdtemp(t.data()) == nullptr) throw std::runtime_error("cannot make a temporary directory");
    path = t;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

int run_send(const SendOptions& o) {
  const config::MachineProfile profile = config::load_profile(o.profile);
  const machine::MachineSpec spec = machine::spec_from_profile(profile);
  machine::PlannedJob planned = machine::plan_job(read_cli(o.job), spec, o.profile);
  // 1. Refuse, before connecting, what the machine cannot build.
  if (!planned.problems.empty())
    throw JobError(JobError::Kind::refused, machine::describe_problems(planned.problems, spec));
  const LayerStack& job = planned.job;
  const machine::LayerReading& reading = planned.reading;
  const machine::BuildPlan& plan = *planned.plan;
  print_plan(plan, spec, job, o.job, reading);
  if (o.plan_only) return 0;

  // 2. One controller per state directory, for the whole run: a second send or --resume
  // of a job there refuses at once, before it connects or reads the journal.
  std::unique_ptr<protocol::StateDirLock> lock;
  if (!o.dry_run) {
    const fs::path dir = !o.state_dir.empty() ? fs::path(o.state_dir) : machine::default_state_dir(o.job);
    try {
      lock = std::make_unique<protocol::StateDirLock>(dir, "cloudrp send " + o.job);
    } catch (const protocol::StateDirBusy& e) {
      throw JobError(JobError::Kind::other_job,
                     fmt::format("the send state directory {}; two controllers on one job "
                                 "would both send its layers", e.what()));
    }
  }

  // 3. The machine: an embedded simulator, or a link from the URI.
  // Declared in this order so that they go in reverse: link, then machine, then its files.
  std::unique_ptr<TempDir> dry_state;
  std::unique_ptr<sim::SimMachine> sim;
  std::unique_ptr<drivers::Link> link;
  if (o.dry_run) {
    dry_state = std::make_unique<TempDir>();
    sim::SimOptions so;
    so.state_dir = dry_state->path / "machine";
    so.layer_time_ms = o.dry_run_layer_ms;
    sim = std::make_unique<sim::SimMachine>(profile, so);
    link = drivers::open_in_process_link(*sim, "dry-run-" + profile.name);
  } else {
    const std::string uri = o.connect.empty() ? profile.connection : o.connect;
    link = drivers::open_link(uri, {profile.timeouts.response_ms, profile.timeouts.retries});
  }

  // 4. Probe: is it the machine the profile describes, does it take every layer (and
  // the job's scan vectors, if it has any)?
  machine::probe_machine(*link, spec, o.profile, plan);

  // 5. The journal (the lock above makes its check-then-create safe).
  const fs::path state_dir = o.dry_run ? dry_state->path / "controller"
                             : !o.state_dir.empty() ? fs::path(o.state_dir)
                                                    : machine::default_state_dir(o.job);
  const machine::JournalHeader header = machine::send_journal_header(plan, spec.name, o.job, o.profile);
  machine::Journal journal = machine::open_journal(machine::journal_path(state_dir, header.job_id), header, o.resume);
  if (journal.state().end == machine::JournalState::End::done) {
    fmt::print("the journal says every layer of this job was built already ({}); nothing to do\n",
               journal.path().string());
    return 0;
  }

  // 6. Stream.
  machine::RunnerOptions ro;
  ro.give_up_s = o.give_up_s;
  ro.clear_fault = o.resume;
  ro.resume_held = o.resume;
  ro.continue_held = o.continue_held;
  ro.resume_command = resume_command(o);
  ro.machine_name = fmt::format("{} ({})", spec.name, link->describe());
  app::ProgressBar bar("send");
  std::size_t next = journal.state().next_unconfirmed();
  machine::RunnerHooks hooks;
  hooks.progress = [&](const machine::RunProgress& p) {
    next = p.confirmed;
    bar.update(p.total ? static_cast<double>(p.confirmed + p.built) / (2.0 * static_cast<double>(p.total)) : 1.0,
               fmt::format("layer {}/{} sent, {} built, plan ETA {}{}", p.confirmed, p.total, p.built,
                           hms(p.remaining_s), p.reconnecting ? " (reconnecting)"
                                                     : p.held ? " (paused at the machine)" : ""));
  };
  hooks.notice = [&](const std::string& s) {
    bar.finish();
    std::fprintf(stderr, "cloudrp send: %s\n", s.c_str());
  };
  hooks.poll = [&] { return ask_operator(bar, next, plan.layers.size()); };
  hooks.confirm = [&](const std::string& question) {  // only on a terminal: else no
    if (!::isatty(STDIN_FILENO) || !::isatty(STDERR_FILENO)) return false;
    bar.finish();
    std::fprintf(stderr, "cloudrp send: %s", question.c_str());
    std::fflush(stderr);
    std::string answer;
    if (!std::getline(std::cin, answer)) return false;
    return !answer.empty() && (answer[0] == 'y' || answer[0] == 'Y');
  };
  const auto t0 = std::chrono::steady_clock::now();
  machine::RunResult r;
  {
    SigintGuard guard;
    r = machine::run_job(*link, plan, journal, ro, hooks);
  }
  bar.finish();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  switch (r.outcome) {
    case machine::RunResult::Outcome::done:
      fmt::print("done: {} layers sent to {} this run ({} of them already held by the machine, "
                 "{} confirmations recovered, {} reconnects); the machine built all {} ({:.1f} s)\n",
                 r.sent + r.duplicates, link->describe(), r.duplicates, r.recovered, r.reconnects,
                 plan.layers.size(), secs);
      return 0;
    case machine::RunResult::Outcome::paused:
      fmt::print("paused at layer {} of {}: the machine holds the job; continue with `{}`\n",
                 journal.state().next_unconfirmed(), plan.layers.size(), ro.resume_command);
      return 3;
    case machine::RunResult::Outcome::aborted:
      fmt::print("aborted at layer {} of {}\n", journal.state().next_unconfirmed(), plan.layers.size());
      return 4;
  }
  return 1;
}

}  // namespace

CLOUDRP_COMMAND(send, 70, "Plan a job for a machine and stream it, exactly once, resumable",
                [](CLI::App& sub) -> cloudrp::app::Runner {
                  auto o = std::make_shared<SendOptions>();
                  sub.add_option("job", o->job, "the job, a CLI file")->required()->check(CLI::ExistingFile);
                  sub.add_option("--profile", o->profile, "machine profile (YAML)")->required()->check(CLI::ExistingFile);
                  sub.add_option("--connect", o->connect, "machine URI, instead of the profile's connection");
                  auto* resume = sub.add_flag("--resume", o->resume, "continue the unfinished send of this job from its journal");
                  sub.add_flag("--continue-held", o->continue_held,
                               "with --resume: also continue a job the machine holds after a power cut "
                               "in the middle of a layer (built again from its start), or paused at its panel")
                      ->needs(resume);
                  sub.add_flag("--dry-run", o->dry_run, "send to an embedded simulated machine for the profile");
                  sub.add_option("--state-dir", o->state_dir, "where the journal lives (default: JOB.state/)");
                  sub.add_flag("--plan-only", o->plan_only, "check and plan, print the plan, send nothing");
                  sub.add_option("--give-up-s", o->give_up_s, "stop after the machine is unreachable this long, s")
                      ->check(CLI::Range(1, 86400));
                  sub.add_option("--dry-run-layer-ms", o->dry_run_layer_ms, "dry run: simulated build time per layer, ms")
                      ->check(CLI::Range(0, 60000));
                  return [o] { return run_send(*o); };
                });
