#include "sim/sim_machine.h"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "drivers/protocol/crc32.h"
#include "core/units.h"
#include "sim/vector_check.h"

namespace cloudrp::sim {

using protocol::DeviceException;
using protocol::MachineError;
using protocol::MachineState;
using protocol::Opcode;
using protocol::Result;
namespace reg = protocol::reg;

namespace {
constexpr std::int64_t kTolNm = protocol::kRoundingAllowance_nm;
}

SimMachine::SimMachine(const config::MachineProfile& profile, SimOptions options)
    : profile_(profile), options_(std::move(options)), store_(options_.state_dir) {
  restore();
  if (options_.build_thread) worker_ = std::thread([this] { worker(); });
}

SimMachine::~SimMachine() { stop(); }

void SimMachine::stop() {
  {
    std::lock_guard lock(mu_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void SimMachine::restore() {
  const LoadedState st = store_.load();
  if (!st.job) return;
  job_ = *st.job;
  state_ = st.job->state;
  error_ = st.job->error;
  pause_cause_ = st.job->pause_cause;
  if (state_ == MachineState::paused && pause_cause_ == protocol::PauseCause::none)
    pause_cause_ = protocol::PauseCause::command;  // a state file that does not say why
  completed_ = static_cast<std::uint32_t>(st.built.size());
  for (const BuildRecord& b : st.built) committed_.push_back({b.crc, b.z_nm});
  for (std::size_t i = st.built.size(); i < st.commits.size(); ++i)
    committed_.push_back({st.commits[i].crc, st.commits[i].z_nm});
  for (std::uint32_t i = completed_; i < committed_.size(); ++i) {
    const std::size_t k = i - completed_;
    if (k >= st.unbuilt.size() || protocol::crc32_words(st.unbuilt[k]) != committed_[i].crc) {
      std::fprintf(stderr, "cloudrp sim: %s: payload of committed layer %u missing or damaged\n",
                   store_.dir().c_str(), i);
      state_ = MachineState::fault;
      error_ = MachineError::storage_failure;
      break;
    }
    queue_[i] = st.unbuilt[k];
  }
  if (completed_ >= job_->layer_count && state_ != MachineState::aborted) {
    state_ = MachineState::done;
  } else if (state_ == MachineState::building || state_ == MachineState::receiving) {
    // After a power cut: hold the job if there is anything to build.
    // A layer started and not built was cut in half: the operator must look at it.
    if (queue_.empty())
      state_ = MachineState::receiving;
    else
      hold(st.started && *st.started == completed_ ? protocol::PauseCause::interrupted
                                                   : protocol::PauseCause::restart);
  }
  if (state_ != st.job->state || error_ != st.job->error || pause_cause_ != st.job->pause_cause) {
    try {
      save_job();
    } catch (const std::exception&) {
      // reported again on the next write that needs the disk
    }
  }
}

void SimMachine::save_job() {
  if (!job_) {
    store_.save_job(std::nullopt);
    return;
  }
  StoredJob j = *job_;
  j.state = state_;
  j.error = error_;
  j.pause_cause = state_ == MachineState::paused ? pause_cause_ : protocol::PauseCause::none;
  store_.save_job(j);
}

void SimMachine::hold(protocol::PauseCause why) {
  state_ = MachineState::paused;
  pause_cause_ = why;
}

std::string SimMachine::panel_pause() {
  std::lock_guard lock(mu_);
  if (state_ != MachineState::building && state_ != MachineState::receiving &&
      state_ != MachineState::paused)
    return fmt::format("nothing to pause ({})", protocol::to_string(state_));
  if (state_ == MachineState::paused && pause_cause_ == protocol::PauseCause::panel)
    return "already paused at the panel";
  hold(protocol::PauseCause::panel);
  try {
    save_job();
  } catch (const std::exception& e) {
    enter_storage_fault(e);
    return "storage failure: the machine is in fault";
  }
  wake_.notify_all();
  return "paused at the panel";
}

std::string SimMachine::panel_resume() {
  std::lock_guard lock(mu_);
  if (state_ != MachineState::paused)
    return fmt::format("nothing to resume ({}{})", protocol::to_string(state_),
                       state_ == MachineState::fault ? ": clear the fault first" : "");
  state_ = queue_.empty() ? MachineState::receiving : MachineState::building;
  pause_cause_ = protocol::PauseCause::none;
  try {
    save_job();
  } catch (const std::exception& e) {
    enter_storage_fault(e);
    return "storage failure: the machine is in fault";
  }
  wake_.notify_all();
  return fmt::format("resumed at the panel ({})", protocol::to_string(state_));
}

void SimMachine::enter_storage_fault(const std::exception& e) {
  std::fprintf(stderr, "cloudrp sim: %s\n", e.what());
  state_ = MachineState::fault;
  error_ = MachineError::storage_failure;
}

bool SimMachine::job_active() const {
  return job_ && state_ != MachineState::idle && state_ != MachineState::done &&
         state_ != MachineState::aborted;
}

std::vector<std::uint16_t> SimMachine::image(std::uint64_t client) const {
  std::vector<std::uint16_t> w(reg::readable_end, 0);
  const auto& L = profile_.layers;
  std::uint16_t caps = protocol::cap::job_protocol | protocol::cap::pause_resume |
                       protocol::cap::persistent | protocol::cap::simulated;
  if (L.variable) caps |= protocol::cap::variable_thickness;
  if (options_.fault_injection) caps |= protocol::cap::fault_injection;
  if (profile_.scan) caps |= protocol::cap::scan_vectors;
  w[reg::magic] = protocol::kMagic;
  w[reg::version] = protocol::kVersion;
  w[reg::capabilities] = caps;
  protocol::put_u32(&w[reg::min_thickness_um], config::to_um(L.min_thickness_mm));
  protocol::put_u32(&w[reg::max_thickness_um], config::to_um(L.max_thickness_mm));
  protocol::put_u32(&w[reg::step_um], config::to_um(L.step_mm));
  protocol::put_u32(&w[reg::envelope_x_um], config::to_um(profile_.build_envelope_mm[0]));
  protocol::put_u32(&w[reg::envelope_y_um], config::to_um(profile_.build_envelope_mm[1]));
  protocol::put_u32(&w[reg::envelope_z_um], config::to_um(profile_.build_envelope_mm[2]));
  w[reg::state] = static_cast<std::uint16_t>(state_);
  protocol::put_u32(&w[reg::layers_completed], completed_);
  w[reg::error_code] = static_cast<std::uint16_t>(error_);
  const bool any = !committed_.empty();
  protocol::put_u32(&w[reg::last_committed],
                    any ? static_cast<std::uint32_t>(committed_.size() - 1) : protocol::kNone32);
  protocol::put_u32(&w[reg::last_crc], any ? committed_.back().crc : 0);
  protocol::put_u64(&w[reg::job_id], job_ ? job_->id : 0);
  // Never the token (since 1.2): a reader could otherwise take the job over.
  protocol::put_u32(&w[reg::owner_fingerprint], job_ ? protocol::owner_fingerprint(job_->owner) : 0);
  protocol::put_u32(&w[reg::layer_count], job_ ? job_->layer_count : 0);
  protocol::put_u32(&w[reg::building], building_now_ ? completed_ : protocol::kNone32);
  w[reg::queue_depth] = static_cast<std::uint16_t>(queue_.size());
  w[reg::queue_capacity] = options_.queue_capacity;
  protocol::put_u32(&w[reg::max_layer_words], max_words());
  w[reg::chunk_words] = protocol::kChunkData;
  const auto it = results_.find(client);
  const ClientResult r = it == results_.end() ? ClientResult{} : it->second;
  w[reg::result_code] = static_cast<std::uint16_t>(r.result);
  protocol::put_u32(&w[reg::result_detail], r.detail);
  w[reg::result_opcode] = r.opcode;
  w[reg::pause_cause] = static_cast<std::uint16_t>(
      state_ == MachineState::paused ? pause_cause_ : protocol::PauseCause::none);
  protocol::put_u64(&w[reg::store_id], store_.store_id());
  protocol::put_u32(&w[reg::jobs_begun], job_ ? job_->run : 0);
  return w;
}

protocol::ReadReply SimMachine::read(std::uint64_t client, std::uint16_t address,
                                     std::uint16_t count) {
  protocol::ReadReply r;
  if (count == 0 || count > protocol::kMaxReadCount) {
    r.exception = DeviceException::illegal_data_value;
    return r;
  }
  if (std::uint32_t{address} + count > reg::readable_end) {
    r.exception = DeviceException::illegal_data_address;
    return r;
  }
  std::lock_guard lock(mu_);
  const auto w = image(client);
  r.values.assign(w.begin() + address, w.begin() + address + count);
  return r;
}

protocol::DeviceException SimMachine::write(std::uint64_t client, std::uint16_t address,
                                            std::span<const std::uint16_t> values) {
  if (values.empty() || values.size() > protocol::kMaxWriteCount)
    return DeviceException::illegal_data_value;
  const bool is_command = address == reg::command && values.size() <= reg::command_max;
  const bool is_chunk = address == reg::chunk;
  if (!is_command && !is_chunk) return DeviceException::illegal_data_address;
  std::lock_guard lock(mu_);
  const Outcome o = is_command ? command(values) : chunk(values);
  results_[client] = {o.first, o.second,
                      is_command ? values[0] : static_cast<std::uint16_t>(Opcode::chunk)};
  return protocol::accepted(o.first) ? DeviceException::none : DeviceException::device_failure;
}

void SimMachine::closed(std::uint64_t client) {
  std::lock_guard lock(mu_);
  results_.erase(client);
}

SimMachine::Snapshot SimMachine::snapshot() const {
  std::lock_guard lock(mu_);
  return {state_, error_, completed_, static_cast<std::uint32_t>(committed_.size()),
          job_ ? job_->id : 0, job_ ? job_->owner : 0,
          state_ == MachineState::paused ? pause_cause_ : protocol::PauseCause::none};
}

SimMachine::Outcome SimMachine::command(std::span<const std::uint16_t> w) {
  const auto op = static_cast<Opcode>(w[0]);
  const std::size_t n = w.size();
  switch (op) {
    case Opcode::begin_job:
      if (n != protocol::kBeginJobWords) break;
      return begin_job(protocol::get_u64(&w[1]), protocol::get_u64(&w[5]), protocol::get_u32(&w[9]));
    case Opcode::commit_layer:
      if (n != protocol::kCommitWords) break;
      return commit(protocol::get_u64(&w[1]), protocol::get_u32(&w[5]), protocol::get_u32(&w[7]),
                    protocol::get_u32(&w[9]));
    case Opcode::pause:
    case Opcode::resume:
    case Opcode::abort:
    case Opcode::clear_fault:
      if (n != protocol::kOwnerCommandWords) break;
      return control(op, protocol::get_u64(&w[1]));
    default: break;
  }
  return {Result::bad_command, 0};
}

std::optional<SimMachine::Outcome> SimMachine::check_owner(std::uint64_t owner) const {
  if (!job_ || state_ == MachineState::idle) return Outcome{Result::no_job, 0};
  if (owner != job_->owner) return Outcome{Result::not_owner, 0};
  return std::nullopt;
}

SimMachine::Outcome SimMachine::begin_job(std::uint64_t owner, std::uint64_t id,
                                          std::uint32_t count) {
  if (owner == 0 || id == 0 || count == 0) return {Result::bad_command, 0};
  if (job_ && (job_active() || state_ == MachineState::done)) {
    const bool same = owner == job_->owner && id == job_->id;
    if (job_active() && owner != job_->owner) return {Result::not_owner, 0};
    if (job_active() && !same) return {Result::job_running, 0};
    if (same) {
      if (count != job_->layer_count) return {Result::bad_command, job_->layer_count};
      return {Result::resumed, completed_};
    }
  }
  // A new job (or a new run of an aborted / finished job id).
  StoredJob j;
  j.id = id;
  j.owner = owner;
  j.layer_count = count;
  j.run = (job_ ? job_->run : 0) + 1;
  job_ = j;
  ++generation_;
  state_ = MachineState::receiving;
  error_ = MachineError::none;
  pause_cause_ = protocol::PauseCause::none;
  committed_.clear();
  queue_.clear();
  completed_ = 0;
  staged_index_ = protocol::kNone32;
  staged_.clear();
  try {
    save_job();
    store_.begin_journal(*job_);
  } catch (const std::exception& e) {
    enter_storage_fault(e);
    return {Result::storage, 0};
  }
  wake_.notify_all();
  return {Result::ok, 0};
}

SimMachine::Outcome SimMachine::chunk(std::span<const std::uint16_t> w) {
  if (w.size() <= protocol::kChunkHeader) return {Result::bad_command, 0};
  if (auto bad = check_owner(protocol::get_u64(&w[0]))) return *bad;
  if (!job_active()) return {Result::wrong_state, static_cast<std::uint32_t>(state_)};
  const std::uint32_t index = protocol::get_u32(&w[4]);
  const std::uint32_t offset = protocol::get_u32(&w[6]);
  const auto data = w.subspan(protocol::kChunkHeader);
  const auto next = static_cast<std::uint32_t>(committed_.size());
  if (index < next) return {Result::ok, 0};  // a resent chunk of a committed layer
  if (index != next) return {Result::out_of_sequence, next};
  if (index >= job_->layer_count) return {Result::beyond_job, job_->layer_count};
  if (offset == 0) {
    staged_index_ = index;
    staged_.clear();
  } else if (staged_index_ != index) {
    return {Result::chunk_gap, 0};
  }
  if (offset > staged_.size()) return {Result::chunk_gap, static_cast<std::uint32_t>(staged_.size())};
  if (std::uint64_t{offset} + data.size() > max_words())
    return {Result::too_large, max_words()};
  if (offset + data.size() > staged_.size()) staged_.resize(offset + data.size());
  std::copy(data.begin(), data.end(), staged_.begin() + offset);
  return {Result::ok, 0};
}

SimMachine::Outcome SimMachine::check_layer(const protocol::LayerPayload& p) const {
  const auto& L = profile_.layers;
  const std::int64_t t = p.thickness_nm;
  const std::int64_t mn = units::mm_to_nm(L.min_thickness_mm);
  const std::int64_t mx = units::mm_to_nm(L.max_thickness_mm);
  const std::int64_t step = units::mm_to_nm(L.step_mm);
  bool ok = t >= mn - kTolNm && t <= mx + kTolNm;
  if (ok && step > 0)
    ok = units::on_step(static_cast<double>(t), static_cast<double>(step), static_cast<double>(mn),
                        static_cast<double>(kTolNm));
  if (!ok) return {Result::thickness, p.thickness_nm};
  const std::int64_t ztop = p.z_top_nm;
  const std::int64_t zmax = units::mm_to_nm(profile_.build_envelope_mm[2]);
  if (ztop > zmax + kTolNm || ztop - t < -kTolNm)
    return {Result::envelope, static_cast<std::uint32_t>(p.z_top_nm)};
  if (!committed_.empty() && p.z_top_nm <= committed_.back().z_nm)
    return {Result::z_order, static_cast<std::uint32_t>(p.z_top_nm)};
  return {Result::ok, 0};
}

SimMachine::Outcome SimMachine::commit(std::uint64_t owner, std::uint32_t index,
                                       std::uint32_t words, std::uint32_t crc) {
  if (auto bad = check_owner(owner)) return *bad;
  const auto next = static_cast<std::uint32_t>(committed_.size());
  if (index < next) {
    if (committed_[index].crc == crc) return {Result::duplicate, 0};
    return {Result::conflict, committed_[index].crc};
  }
  if (!job_active()) return {Result::wrong_state, static_cast<std::uint32_t>(state_)};
  if (state_ == MachineState::fault) return {Result::faulted, static_cast<std::uint32_t>(error_)};
  if (index != next) return {Result::out_of_sequence, next};
  if (index >= job_->layer_count) return {Result::beyond_job, job_->layer_count};
  if (words > max_words()) return {Result::too_large, max_words()};
  if (staged_index_ != index || staged_.size() != words)
    return {Result::length_mismatch,
            staged_index_ == index ? static_cast<std::uint32_t>(staged_.size()) : 0};
  const std::uint32_t have = protocol::crc32_words(staged_);
  if (have != crc) return {Result::crc_mismatch, have};
  const protocol::DecodeResult d = protocol::decode_payload(staged_);
  if (!d.payload) return {Result::bad_payload, static_cast<std::uint32_t>(d.error_offset)};
  if (d.payload->vectors && !profile_.scan) return {Result::bad_payload, 0};  // format 2: not ours
  if (d.payload->vectors) {
    const VectorFigures f = check_vectors(*d.payload, profile_.scan->jump_speed_mm_s);
    if (f.hatches_outside > 0)
      return {Result::vectors_outside, static_cast<std::uint32_t>(f.first_outside)};
  }
  if (const Outcome c = check_layer(*d.payload); c.first != Result::ok) return c;
  if (queue_.size() >= options_.queue_capacity) return {Result::queue_full, options_.queue_capacity};
  try {
    store_.append_commit(*job_, {index, crc, words, d.payload->z_top_nm}, staged_);
  } catch (const std::exception& e) {
    enter_storage_fault(e);
    return {Result::storage, 0};
  }
  committed_.push_back({crc, d.payload->z_top_nm});
  queue_[index] = std::move(staged_);
  staged_.clear();
  staged_index_ = protocol::kNone32;
  if (state_ == MachineState::receiving) state_ = MachineState::building;
  if (options_.on_commit) options_.on_commit();
  wake_.notify_all();
  return {Result::ok, 0};
}

SimMachine::Outcome SimMachine::control(Opcode op, std::uint64_t owner) {
  if (auto bad = check_owner(owner)) return *bad;
  const auto st = static_cast<std::uint32_t>(state_);
  auto persist = [&]() -> Outcome {
    try {
      save_job();
    } catch (const std::exception& e) {
      enter_storage_fault(e);
      return {Result::storage, 0};
    }
    wake_.notify_all();
    return {Result::ok, 0};
  };
  switch (op) {
    case Opcode::pause:
      if (state_ == MachineState::paused) return {Result::ok, 0};
      if (state_ != MachineState::building && state_ != MachineState::receiving)
        return {Result::wrong_state, st};
      hold(protocol::PauseCause::command);
      return persist();
    case Opcode::resume:
      if (state_ == MachineState::building || state_ == MachineState::receiving)
        return {Result::ok, 0};
      if (state_ == MachineState::fault) return {Result::faulted, static_cast<std::uint32_t>(error_)};
      if (state_ != MachineState::paused) return {Result::wrong_state, st};
      state_ = queue_.empty() ? MachineState::receiving : MachineState::building;
      pause_cause_ = protocol::PauseCause::none;
      return persist();
    case Opcode::abort:
      if (!job_active()) return {Result::ok, 0};
      state_ = MachineState::aborted;
      pause_cause_ = protocol::PauseCause::none;
      ++generation_;
      queue_.clear();
      staged_.clear();
      staged_index_ = protocol::kNone32;
      return persist();
    case Opcode::clear_fault:
      if (state_ != MachineState::fault) return {Result::ok, 0};
      hold(protocol::PauseCause::fault_cleared);
      error_ = MachineError::none;
      return persist();
    default: return {Result::bad_command, 0};
  }
}

bool SimMachine::can_build() const {
  return state_ == MachineState::building && queue_.count(completed_) > 0;
}

void SimMachine::worker() {
  std::unique_lock lock(mu_);
  for (;;) {
    wake_.wait(lock, [&] { return stopping_ || can_build(); });
    if (stopping_) return;
    build_layer(lock, true);
  }
}

bool SimMachine::build_step() {
  std::unique_lock lock(mu_);
  if (stopping_ || !can_build()) return false;
  build_layer(lock, false);
  return true;
}

void SimMachine::build_layer(std::unique_lock<std::mutex>& lock, bool take_time) {
  {
    const std::uint32_t index = completed_;
    if (options_.error_at == static_cast<std::int64_t>(index) && !error_fired_) {
      error_fired_ = true;
      state_ = MachineState::fault;
      error_ = static_cast<MachineError>(options_.error_code);
      try {
        save_job();
      } catch (const std::exception& e) {
        enter_storage_fault(e);
      }
      return;
    }
    const std::uint64_t gen = generation_;
    building_now_ = true;
    {  // "layer `index` started", on disk before the build begins (outside the lock)
      const StoredJob job = *job_;
      std::optional<std::string> failed;
      lock.unlock();
      try {
        store_.append_start(job, index);
      } catch (const std::exception& e) {
        failed = e.what();
      }
      lock.lock();
      if (stopping_ || generation_ != gen) {
        building_now_ = false;
        return;
      }
      if (failed) {
        building_now_ = false;
        enter_storage_fault(std::runtime_error(*failed));
        return;
      }
      if (options_.power_loss_during == static_cast<std::int64_t>(index)) {
        std::fprintf(stderr, "cloudrp sim: power-loss-during=%u: dying in the middle of the layer\n", index);
        std::fflush(stderr);
        ::kill(::getpid(), SIGKILL);
      }
    }
    if (take_time)
      wake_.wait_for(lock, std::chrono::milliseconds(options_.layer_time_ms),
                     [&] { return stopping_ || generation_ != gen; });
    if (stopping_ || generation_ != gen) {  // stopping, aborted, or a new job began
      building_now_ = false;
      return;
    }

    const auto it = queue_.find(index);
    const protocol::DecodeResult d = protocol::decode_payload(it->second);
    BuildRecord b;
    b.layer = index;
    b.z_nm = d.payload->z_top_nm;
    b.z_mm = units::nm_to_mm(d.payload->z_top_nm);
    b.thickness_mm = units::nm_to_mm(d.payload->thickness_nm);
    b.loops = d.payload->loops.size();
    b.vertices = d.payload->vertex_count();
    b.crc = committed_[index].crc;
    std::optional<protocol::LayerPayload> laser;
    if (d.payload->vectors && profile_.scan) laser = *d.payload;
    const double jump_speed = profile_.scan ? profile_.scan->jump_speed_mm_s : 1.0;
    // Log it outside the lock: the sync of the build log must not hold up the link.
    // Until it returns the layer is still "being built" (register 33) and not counted.
    const StoredJob job = *job_;
    std::optional<std::string> failed;
    lock.unlock();
    if (laser) b.scan = check_vectors(*laser, jump_speed);  // outside the lock: a raster takes a while
    try {
      store_.append_build(job, b);
    } catch (const std::exception& e) {
      failed = e.what();
    }
    lock.lock();
    building_now_ = false;
    if (generation_ != gen) return;  // aborted or replaced meanwhile: that job is gone
    if (failed) {
      enter_storage_fault(std::runtime_error(*failed));
      return;
    }
    ++completed_;
    queue_.erase(index);
    if (options_.power_loss_at >= 0 && completed_ == options_.power_loss_at) {
      std::fprintf(stderr, "cloudrp sim: power-loss-at=%u: dying now\n", completed_);
      std::fflush(stderr);
      ::kill(::getpid(), SIGKILL);
    }
    if (completed_ >= job_->layer_count) {
      state_ = MachineState::done;
      try {
        save_job();
      } catch (const std::exception& e) {
        enter_storage_fault(e);
      }
    } else if (queue_.empty() && state_ == MachineState::building) {
      state_ = MachineState::receiving;
    }
  }
}

}  // namespace cloudrp::sim
