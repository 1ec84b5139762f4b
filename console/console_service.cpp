#include "console/console_service.h"

#include <fmt/format.h>

#include <algorithm>

#include "console/build_eta.h"
#include "console/console_job.h"
#include "console/plan_json.h"
#include "console/slice_upload.h"
#include "drivers/protocol/state_dir_lock.h"
#include "machine/job_id.h"
#include "machine/plan_job.h"
#include "slicer/cloud/read_cloud.h"
#include "slicer/cloud/validate_for_slicing.h"
#include "slicer/layers/read_cli.h"
#include "slicer/layers/write_svg.h"
#include "slicer/report/layer_plots.h"


namespace cloudrp::console {
namespace fs = std::filesystem;
namespace {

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

}  // namespace cloudrp::console
