#include "console/console_service.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <span>
#include <sstream>

#include "console/build_eta.h"
#include "console/plan_json.h"
#include "console/slice_upload.h"
#include "drivers/machine_client.h"
#include "drivers/protocol/state_dir_lock.h"
#include "machine/fault_advice.h"
#include "machine/job_error.h"
#include "machine/job_id.h"
#include "machine/job_runner.h"
#include "machine/journal.h"
#include "machine/open_journal.h"
#include "machine/plan_job.h"
#include "machine/probe_machine.h"
#include "slicer/cloud/read_cloud.h"
#include "slicer/cloud/validate_for_slicing.h"
#include "slicer/io/atomic_file.h"
#include "slicer/layers/read_cli.h"
#include "slicer/layers/write_svg.h"
#include "slicer/report/layer_plots.h"

namespace cloudrp::console {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// What the operator asked of a running job; the runner's poll hook reads it.
enum class Request { none, pause, resume, abort };

struct Job {
  JobRecord rec;
  std::optional<machine::BuildPlan> plan;   // when planned and fits
  double slice_progress = 0.0;              // slicing: fraction done
  nlohmann::json slice_summary;             // slice_upload.h
  BuildEta eta;
  std::atomic<Request> request{Request::none};
  std::string request_who;                  // who asked it
  bool run_wanted = false;                  // the machine's worker should run it
  bool word = false;                        // that run has the operator's resume (continue
                                            // a hold, clear a fault)
  bool running = false;                     // a runner has it now
  bool held = false;                        // the machine holds it paused, runner waiting
  bool reconnecting = false;
  bool began = false;                       // the runner began it on the machine (a journal exists)
  bool cancel_slicing = false;
  std::size_t confirmed = 0;
  std::string note;                         // the runner's last notice
  std::string wire_id;                      // the job's id on the machine (job_id.h), 16 hex
};

struct MachineSlot {
  std::unique_ptr<ConsoleMachine> m;
  std::thread thread;
  std::string state = "unknown";   // the machine's own state (register 15) as last read
  std::string fault;               // its error, when in fault
  std::string reach;               // "" or why it could not be read
  nlohmann::json identity;         // what the machine itself reports (registers 0..14), once read
  std::unique_ptr<drivers::Link> status_link;
  Clock::time_point last_status{};
};

namespace {

struct SliceStopped {};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  AtomicFile f(p, true);
  f.stream() << text;
  f.commit();
}

std::span<const std::uint8_t> as_bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

nlohmann::json event_json(const EventRow& e) {
  return {{"seq", e.seq}, {"job", e.job}, {"machine", e.machine}, {"time", e.time},
          {"kind", e.kind}, {"who", e.who}, {"text", e.text}};
}

}  // namespace

ConsoleService::ConsoleService(ServeOptions options)
    : options_(std::move(options)),
      lock_(std::make_unique<protocol::StateDirLock>(options_.state_dir, "cloudrp serve")),
      db_(options_.state_dir / "console.sqlite"),
      uploads_(options_.state_dir / "uploads") {
  for (const MachineSource& src : options_.machines) {
    auto s = std::make_unique<MachineSlot>();
    s->m = std::make_unique<ConsoleMachine>(src.profile, src.where, options_.state_dir, options_.sim_layer_ms);
    for (const auto& other : machines_)
      if (other->m->id() == s->m->id())
        throw std::invalid_argument(fmt::format("{}: machine name '{}' is also {}'s", src.profile.string(),
                                                s->m->id(), other->m->profile_path()));
    db_.machine_seen({s->m->id(), s->m->id(), s->m->uri(), s->m->profile_path(), utc_now(), utc_now()});
    machines_.push_back(std::move(s));
  }
  recover();
  for (auto& s : machines_) s->thread = std::thread([this, p = s.get()] { worker(*p); });
}

ConsoleService::~ConsoleService() { stop(); }

void ConsoleService::stop() {
  {
    std::lock_guard lock(mu_);
    if (stopping_) return;
    stopping_ = true;
  }
  wake_.notify_all();
  hub_.close();
  for (auto& s : machines_)
    if (s->thread.joinable()) s->thread.join();
  for (auto& t : slicers_)
    if (t.joinable()) t.join();
}

fs::path ConsoleService::job_dir(std::int64_t id) const {
  return options_.state_dir / "jobs" / std::to_string(id);
}

std::shared_ptr<Job> ConsoleService::find(std::int64_t id) {
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) throw ApiError(404, fmt::format("no job {}", id));
  return it->second;
}

MachineSlot* ConsoleService::slot(const std::string& machine) {
  for (auto& s : machines_)
    if (s->m->id() == machine) return s.get();
  return nullptr;
}

// --- records and events ---------------------------------------------------------------

void ConsoleService::event(const Job& j, const std::string& kind, const std::string& who,
                           const std::string& text) {
  EventRow e{0, j.rec.id, j.rec.machine, utc_now(), kind, who, text};
  e.seq = db_.add_event(e);
  hub_.publish({{"type", "event"}, {"job", j.rec.id}, {"event", event_json(e)}});
}

void ConsoleService::save(Job& j) {
  j.rec.updated = utc_now();
  db_.update_job(j.rec);
  hub_.publish({{"type", "job"}, {"job", job_summary(j)}});
}

void ConsoleService::set_state(Job& j, JobState s, const std::string& who, const std::string& text) {
  j.rec.state = s;
  save(j);
  event(j, to_string(s), who, text);
}

nlohmann::json ConsoleService::job_summary(const Job& j) const {
  nlohmann::json o;
  o["id"] = j.rec.id;
  o["name"] = j.rec.name;
  o["machine"] = j.rec.machine;
  o["state"] = to_string(j.rec.state);
  o["layers"] = j.rec.layers;
  o["layers_built"] = j.rec.layers_built;
  o["kind"] = j.rec.kind;
  o["error"] = j.rec.error;
  o["note"] = j.note;
  o["created"] = j.rec.created;
  o["updated"] = j.rec.updated;
  o["slice_progress"] = j.rec.state == JobState::slicing ? j.slice_progress : (j.rec.kind == "cloud" ? 1.0 : 0.0);
  o["held"] = j.held;
  o["reconnecting"] = j.reconnecting;
  o["confirmed"] = j.confirmed;
  o["machine_job_id"] = j.wire_id;
  if (j.plan && j.rec.state != JobState::completed && j.rec.state != JobState::aborted) {
    const Eta e = j.eta.eta(j.rec.layers_built);
    o["eta_s"] = e.remaining_s;
    o["eta_basis"] = e.measured ? "measured" : "plan";
    o["eta_factor"] = e.factor;
    o["eta_layers_measured"] = e.layers_measured;
  } else {
    o["eta_s"] = j.rec.state == JobState::completed ? nlohmann::json(0.0) : nlohmann::json(nullptr);
    o["eta_basis"] = j.rec.state == JobState::completed ? "done" : "none";
  }
  std::int64_t pos = -1;
  if (j.rec.state == JobState::queued) {
    pos = 0;
    for (const auto& [id, other] : jobs_)
      if (other->rec.machine == j.rec.machine && other->rec.state == JobState::queued &&
          other->rec.queue_pos < j.rec.queue_pos)
        ++pos;
  }
  o["queue_position"] = pos;
  return o;
}

// --- reading ----------------------------------------------------------------------------

nlohmann::json ConsoleService::machines_json() {
  std::lock_guard lock(mu_);
  nlohmann::json a = nlohmann::json::array();
  for (const auto& s : machines_) {
    nlohmann::json o;
    o["id"] = s->m->id();
    o["name"] = s->m->profile().name;
    o["uri"] = s->m->uri();
    o["state"] = s->state;
    o["variable"] = s->m->spec().variable_thickness;
    o["fault"] = s->fault;
    o["identity"] = s->identity;
    o["unreachable"] = s->reach;
    o["profile"] = s->m->profile_path();
    o["thickness_mm"] = {s->m->spec().min_thickness_mm, s->m->spec().max_thickness_mm};
    nlohmann::json job = nullptr;
    nlohmann::json queue = nlohmann::json::array();
    std::vector<std::pair<std::int64_t, std::int64_t>> q;
    for (const auto& [id, j] : jobs_) {
      if (j->rec.machine != s->m->id()) continue;
      if (holds_machine(j->rec.state))
        job = {{"id", id}, {"name", j->rec.name}, {"state", to_string(j->rec.state)},
               {"layer", j->rec.layers_built}, {"layers", j->rec.layers}};
      if (j->rec.state == JobState::queued) q.emplace_back(j->rec.queue_pos, id);
    }
    std::sort(q.begin(), q.end());
    for (const auto& [pos, id] : q) queue.push_back(id);
    o["job"] = job;
    o["queue"] = queue;
    a.push_back(std::move(o));
  }
  return a;
}

nlohmann::json ConsoleService::jobs_json() {
  std::lock_guard lock(mu_);
  nlohmann::json a = nlohmann::json::array();
  for (const auto& [id, j] : jobs_) a.push_back(job_summary(*j));
  return a;
}

nlohmann::json ConsoleService::job_json(std::int64_t id) {
  std::lock_guard lock(mu_);
  const auto j = find(id);
  nlohmann::json o = job_summary(*j);
  o["plan"] = j->rec.plan;
  o["settings"] = j->rec.settings;
  o["slice"] = j->slice_summary;
  nlohmann::json ev = nlohmann::json::array();
  for (const EventRow& e : db_.events(id)) ev.push_back(event_json(e));
  o["events"] = std::move(ev);
  return o;
}

nlohmann::json ConsoleService::report_json(std::int64_t id) {
  nlohmann::json o = job_json(id);
  o["tool"] = "cloudrp serve";
  std::lock_guard lock(mu_);
  const auto j = find(id);
  if (j->plan) {
    nlohmann::json layers = nlohmann::json::array();
    for (std::size_t i = 0; i < j->plan->layers.size(); ++i)
      layers.push_back({{"index", i},
                        {"z_top", j->plan->layers.layers[i].z_top},
                        {"thickness", j->plan->layers.thickness(i)},
                        {"time_s", j->plan->layer_time_s[i]},
                        {"built", i < j->rec.layers_built}});
    o["layers_table"] = std::move(layers);
  }
  return o;
}

std::string ConsoleService::layer_svg(std::int64_t id, std::size_t k) {
  std::lock_guard lock(mu_);
  const auto j = find(id);
  if (!j->plan) throw ApiError(404, fmt::format("job {} has no plan", id));
  if (k >= j->plan->layers.size())
    throw ApiError(404, fmt::format("job {} has {} layers, no layer {}", id, j->plan->layers.size(), k));
  return cloudrp::layer_svg(j->plan->layers, k);
}

std::string ConsoleService::chart_svg(std::int64_t id, const std::string& name) {
  std::lock_guard lock(mu_);
  const auto j = find(id);
  if (name != "error" && name != "thickness") throw ApiError(404, "charts: error or thickness");
  const fs::path p = job_dir(id) / (name + ".svg");
  if (!fs::exists(p)) throw ApiError(404, fmt::format("job {} has no {} chart", id, name));
  return read_file(p);
}

// --- creating and planning ---------------------------------------------------------------

void ConsoleService::plan_into(Job& j) {
  MachineSlot* s = slot(j.rec.machine);
  const machine::PlannedJob p =
      machine::plan_job(read_cli_from_memory(as_bytes(uploads_.read(j.rec.cli)), j.rec.name),
                        s->m->spec(), s->m->profile_path());
  j.rec.plan = plan_json(p, s->m->spec());
  j.plan = p.plan;
  j.rec.layers = p.plan ? p.plan->layers.size() : 0;
  j.eta = BuildEta(p.plan ? p.plan->layer_time_s : std::vector<double>{});
  if (p.plan) j.wire_id = machine::to_hex(machine::job_id(p.plan->layers, s->m->spec().name));
  if (!p.plan) j.rec.error = j.rec.plan.value("message", std::string("the job does not fit the machine"));
  if (!p.plan || fs::exists(job_dir(j.rec.id) / "thickness.svg")) return;
  write_file(job_dir(j.rec.id) / "thickness.svg", thickness_per_layer_svg(p.job));
}

std::int64_t ConsoleService::create_job(const std::string& file_name, const std::string& bytes,
                                        const std::string& machine,
                                        const std::map<std::string, std::string>& fields,
                                        const std::string& who) {
  if (bytes.size() > options_.max_upload_bytes)
    throw ApiError(413, fmt::format("file: {} bytes, more than the console takes ({} bytes)", bytes.size(),
                                    options_.max_upload_bytes));
  const auto kind = upload_kind(file_name);
  if (!kind)
    throw ApiError(400, "file: not a CLI file or a cloud by its name (.cli, .ply, .xyz, .txt, .csv, .pcd)");
  MachineSlot* s = slot(machine);
  if (!s) throw ApiError(400, fmt::format("machine: no machine '{}'", machine));
  // Parse before storing: what does not parse is refused with the reader's line.
  nlohmann::json settings = nlohmann::json::object();
  std::optional<PointCloud> cloud;
  try {
    if (*kind == "cli") {
      read_cli_from_memory(as_bytes(bytes), file_name);
    } else {
      settings = slice_settings(fields);
      cloud = read_cloud_from_memory(bytes, file_name);
      validate_for_slicing(*cloud);
    }
  } catch (const ApiError&) {
    throw;
  } catch (const std::exception& e) {
    throw ApiError(400, e.what());
  }
  auto j = std::make_shared<Job>();
  j->rec.name = file_name;
  j->rec.machine = machine;
  j->rec.kind = *kind == "cli" ? "cli" : "cloud";
  j->rec.upload = uploads_.put(bytes, *kind);
  j->rec.cli = *kind == "cli" ? j->rec.upload : "";
  j->rec.settings = settings;
  j->rec.state = *kind == "cli" ? JobState::ready : JobState::slicing;
  j->rec.created = j->rec.updated = utc_now();
  std::lock_guard lock(mu_);
  j->rec.id = db_.insert_job(j->rec);
  jobs_[j->rec.id] = j;
  event(*j, "created", who, fmt::format("{} for {}{}", file_name, machine,
                                        *kind == "cli" ? "" : ", " + settings.dump()));
  if (*kind == "cli") {
    plan_into(*j);
    if (j->plan)
      set_state(*j, JobState::ready, "server", fmt::format("planned: {} layers", j->rec.layers));
    else
      set_state(*j, JobState::refused, "server", j->rec.error);
  } else {
    save(*j);
    start_slicing(j);
  }
  return j->rec.id;
}

void ConsoleService::start_slicing(const std::shared_ptr<Job>& j) {
  slicers_.emplace_back([this, j] { slice(j); });
}

void ConsoleService::slice(std::shared_ptr<Job> j) {
  MachineSlot* s = nullptr;
  std::string upload, name;
  nlohmann::json settings;
  {
    std::lock_guard lock(mu_);
    s = slot(j->rec.machine);
    upload = j->rec.upload;
    name = j->rec.name;
    settings = j->rec.settings;
  }
  try {
    const PointCloud cloud = read_cloud_from_memory(uploads_.read(upload), name);
    auto last = Clock::now();
    const SlicedUpload out = slice_for_machine(cloud, settings, s->m->profile(), [&](double f) {
      std::lock_guard lock(mu_);
      if (stopping_ || j->cancel_slicing) throw SliceStopped{};
      j->slice_progress = f;
      if (Clock::now() - last > std::chrono::milliseconds(200)) {
        last = Clock::now();
        hub_.publish({{"type", "slicing"}, {"job", j->rec.id}, {"fraction", f}});
      }
    });
    write_file(job_dir(j->rec.id) / "error.svg", out.error_svg);
    write_file(job_dir(j->rec.id) / "thickness.svg", out.thickness_svg);
    write_file(job_dir(j->rec.id) / "slice.json", out.summary.dump(1));
    const std::string cli = uploads_.put(out.cli, "cli");
    std::lock_guard lock(mu_);
    j->slice_summary = out.summary;
    j->rec.cli = cli;
    event(*j, "sliced", "server",
          fmt::format("{} layers, largest error {:.4f} mm (tol {} mm), {:.1f} s", out.summary["layers"].get<std::size_t>(),
                      out.summary["max_error_mm"].get<double>(), settings["tol"].get<double>(),
                      out.summary["seconds"].get<double>()));
    plan_into(*j);
    if (j->plan)
      set_state(*j, JobState::ready, "server", fmt::format("planned: {} layers", j->rec.layers));
    else
      set_state(*j, JobState::refused, "server", j->rec.error);
  } catch (const SliceStopped&) {
    std::lock_guard lock(mu_);
    if (j->cancel_slicing) set_state(*j, JobState::aborted, "operator", "slicing cancelled");
  } catch (const std::exception& e) {
    std::lock_guard lock(mu_);
    j->rec.error = e.what();
    set_state(*j, JobState::failed, "server", std::string("slicing failed: ") + e.what());
  }
}

// --- commands -------------------------------------------------------------------------------

nlohmann::json ConsoleService::command(std::int64_t id, Command c, const std::string& who) {
  std::unique_lock lock(mu_);
  const auto j = find(id);
  const JobState s = j->rec.state;
  if (!allowed(c, s) || (c == Command::resume && s == JobState::failed && !j->began))
    throw ApiError(409, fmt::format("job {} is {}: cannot {} it", id, to_string(s), to_string(c)));
  if ((c == Command::pause || c == Command::cancel || c == Command::resume) && j->request != Request::none)
    throw ApiError(409, fmt::format("job {} has a request pending", id));
  switch (c) {
    case Command::start: {
      std::int64_t last = 0;
      for (const auto& [k, o] : jobs_)
        if (o->rec.machine == j->rec.machine) last = std::max(last, o->rec.queue_pos);
      j->rec.queue_pos = last + 1;
      set_state(*j, JobState::queued, who, "queued");
      break;
    }
    case Command::dequeue: set_state(*j, JobState::ready, who, "taken off the queue"); break;
    case Command::pause:
      j->request = Request::pause;
      j->request_who = who;
      event(*j, "pause_requested", who, "pause asked: the machine finishes the layer in progress");
      break;
    case Command::resume:
      if (j->running) {
        j->request = Request::resume;  // held at the machine: the runner stops waiting, runs again
      } else {
        j->run_wanted = true;
      }
      j->word = true;
      event(*j, "resume_requested", who, "resume asked");
      break;
    case Command::cancel:
      if (s == JobState::slicing) {
        j->cancel_slicing = true;
        event(*j, "cancel_requested", who, "cancel asked while slicing");
      } else if (s == JobState::ready || s == JobState::queued) {
        set_state(*j, JobState::aborted, who, "cancelled before it was sent");
      } else {
        j->request = Request::abort;
        j->request_who = who;
        if (!j->running) j->run_wanted = true;  // paused: the runner ends it on the machine
        event(*j, "cancel_requested", who, "abort asked");
      }
      break;
  }
  lock.unlock();
  wake_.notify_all();
  lock.lock();
  return job_summary(*j);
}

nlohmann::json ConsoleService::move(std::int64_t id, std::size_t position, const std::string& who) {
  std::lock_guard lock(mu_);
  const auto j = find(id);
  if (j->rec.state != JobState::queued)
    throw ApiError(409, fmt::format("job {} is {}: only a queued job moves", id, to_string(j->rec.state)));
  std::vector<std::shared_ptr<Job>> q;
  for (const auto& [k, o] : jobs_)
    if (o->rec.machine == j->rec.machine && o->rec.state == JobState::queued && o != j) q.push_back(o);
  std::sort(q.begin(), q.end(), [](const auto& a, const auto& b) { return a->rec.queue_pos < b->rec.queue_pos; });
  const std::int64_t base = q.empty() ? j->rec.queue_pos : std::min(q.front()->rec.queue_pos, j->rec.queue_pos);
  q.insert(q.begin() + static_cast<std::ptrdiff_t>(std::min(position, q.size())), j);
  for (std::size_t i = 0; i < q.size(); ++i) {
    q[i]->rec.queue_pos = base + static_cast<std::int64_t>(i);
    save(*q[i]);
  }
  event(*j, "moved", who, fmt::format("moved to place {} in the queue", std::min(position, q.size() - 1) + 1));
  return job_summary(*j);
}

// --- restart ----------------------------------------------------------------------------------

void ConsoleService::recover() {
  std::lock_guard lock(mu_);
  for (JobRecord& r : db_.jobs()) {
    auto j = std::make_shared<Job>();
    j->rec = std::move(r);
    jobs_[j->rec.id] = j;
    if (!slot(j->rec.machine)) continue;  // its machine is not served this time
    j->began = fs::exists(job_dir(j->rec.id) / "send");
    if (!j->rec.cli.empty()) {
      try {
        plan_into(*j);
      } catch (const std::exception& e) {
        j->rec.error = e.what();
      }
    }
    const std::string sj = read_file(job_dir(j->rec.id) / "slice.json");
    if (!sj.empty()) j->slice_summary = nlohmann::json::parse(sj, nullptr, false);
    if (j->rec.state == JobState::building) {
      j->run_wanted = true;
      event(*j, "restarted", "server",
            fmt::format("the console started again with the job building ({} of {} layers built): "
                        "continuing it from its journal", j->rec.layers_built, j->rec.layers));
    } else if (j->rec.state == JobState::slicing) {
      event(*j, "restarted", "server", "the console started again while slicing: slicing again");
      start_slicing(j);
    }
  }
}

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
    const std::uint64_t jid = machine::job_id(plan.layers, m.m->spec().name);
    const fs::path path = machine::journal_path(dir, jid);
    const bool resume = fs::exists(path) && machine::read_journal(path).end == machine::JournalState::End::open;
    machine::JournalHeader header{jid, machine::new_owner_token(), plan.layers.size(), name,
                                  m.m->profile_path(), m.m->spec().name};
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
