#include "sim/machine_store.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <limits>
#include <type_traits>
#include <random>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "drivers/protocol/durable_io.h"
#include "drivers/protocol/json_whole.h"
#include "sim/store_disk.h"

namespace cloudrp::sim {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw std::runtime_error(fmt::format("{}: {}", file.string(), what));
}

std::string hex64(std::uint64_t v) { return fmt::format("{:016x}", v); }

// Numbers of a record: whole and in range, or the record is damaged (json_whole.h).
using protocol::json_whole;
using protocol::json_whole_or;


std::uint64_t parse_hex64(const json& j) {
  return std::stoull(j.get<std::string>(), nullptr, 16);
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The complete lines of a JSON-lines file; a torn last line is cut off the file.
std::vector<json> read_lines(const fs::path& file) {
  std::vector<json> out;
  std::ifstream in(file, std::ios::binary);
  if (!in) return out;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::size_t start = 0, good_end = 0;
  std::size_t line_no = 0;
  while (start < text.size()) {
    const auto nl = text.find('\n', start);
    if (nl == std::string::npos) break;  // torn tail
    ++line_no;
    const std::string_view line(text.data() + start, nl - start);
    json j = json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object())
      fail(file, fmt::format("line {}: not a JSON object", line_no));
    out.push_back(std::move(j));
    start = nl + 1;
    good_end = start;
  }
  if (good_end < text.size()) {
    try {
      disk::truncate_synced(file, static_cast<off_t>(good_end));
    } catch (const std::runtime_error& e) {
      fail(file, std::string("cannot cut the torn last line: ") + e.what());
    }
  }
  return out;
}

protocol::MachineState state_from(const std::string& s, const fs::path& file) {
  for (int i = 0; i <= 6; ++i) {
    const auto st = static_cast<protocol::MachineState>(i);
    if (protocol::to_string(st) == s) return st;
  }
  fail(file, fmt::format("unknown state '{}'", s));
}

// machine.json spells the pause cause as a word.
constexpr const char* kPauseNames[] = {"none", "command", "panel", "restart", "fault_cleared",
                                       "interrupted"};

std::string_view pause_name(protocol::PauseCause c) {
  const auto i = static_cast<std::size_t>(c);
  return i < std::size(kPauseNames) ? kPauseNames[i] : "none";
}

protocol::PauseCause pause_from(const std::string& s, const fs::path& file) {
  for (std::size_t i = 0; i < std::size(kPauseNames); ++i)
    if (s == kPauseNames[i]) return static_cast<protocol::PauseCause>(i);
  fail(file, fmt::format("unknown pause cause '{}'", s));
}

// The storage's id: read, or made once (random, non-zero), synced with its directory
// before the machine serves. Outside the power-cut seam: it is made before any client
// can begin a job, like the machine's serial number.
std::uint64_t load_or_make_store_id(const fs::path& file) {
  std::error_code ec;
  if (fs::exists(file, ec)) {
    const std::string text = slurp(file);
    std::uint64_t v = 0;
    if (text.size() != 17 || text[16] != '\n' ||
        text.find_first_not_of("0123456789abcdef") != 16 ||
        (v = std::stoull(text.substr(0, 16), nullptr, 16)) == 0)
      fail(file, "not a store id (16 hex digits): restore it, or start on a fresh --state-dir");
    return v;
  }
  std::random_device rd;
  std::uint64_t v = 0;
  while (v == 0) v = (std::uint64_t{rd()} << 32) ^ rd();
  const std::string line = hex64(v) + "\n";
  std::string tmp = file.string() + ".tmp-XXXXXX";
  const int fd = ::mkostemp(tmp.data(), O_CLOEXEC);
  if (fd < 0) fail(file, std::string("cannot create a temporary file: ") + std::strerror(errno));
  const bool written = ::fchmod(fd, 0644) == 0 &&
                       ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  const int err = errno;
  const auto synced = written ? protocol::sync_file(fd, tmp) : protocol::DurableFailure{};
  ::close(fd);
  if (!written || synced || ::rename(tmp.c_str(), file.c_str()) != 0) {
    const int e = written && !synced ? errno : err;
    ::unlink(tmp.c_str());
    fail(file, synced ? synced.message() : std::string("cannot write: ") + std::strerror(e));
  }
  if (const auto f = protocol::sync_directory(file.parent_path())) fail(file, f.message());
  return v;
}

}  // namespace

MachineStore::MachineStore(fs::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  // A new state directory, durably (its entry in its parent is synced too).
  if (const auto f = protocol::create_directories_durably(dir_))
    fail(dir_, "cannot create the state directory: " + f.message());
  try {
    lock_ = std::make_unique<protocol::StateDirLock>(dir_, "cloudrp sim");
  } catch (const protocol::StateDirBusy& e) {
    throw std::runtime_error(fmt::format("the machine's state directory {}; a second machine "
                                         "on it would rewrite the first one's job", e.what()));
  }
  for (const char* legacy : {"commits.jsonl", "layers"})
    if (fs::exists(dir_ / legacy, ec))
      fail(dir_ / legacy, "state of an older cloudrp sim (one file per layer); this one keeps a "
                          "journal per job: start it on a fresh --state-dir");
  store_id_ = load_or_make_store_id(dir_ / "store-id");
  const fs::path probe = dir_ / ".writable";
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(dir_, std::string("state directory not writable: ") + std::strerror(errno));
  ::close(fd);
  fs::remove(probe, ec);
}

MachineStore::~MachineStore() {
  if (journal_fd_ >= 0) ::close(journal_fd_);
  if (log_fd_ >= 0) ::close(log_fd_);
  if (start_fd_ >= 0) ::close(start_fd_);
}

fs::path MachineStore::journal_path(const StoredJob& job) const {
  return dir_ / fmt::format("job-{}-{}.journal", hex64(job.id), job.run);
}

void MachineStore::atomic_write(const fs::path& file, const std::string& bytes) {
  // A temporary of a unique name, created exclusively (mkostemp): nothing left at a fixed
  // name, or pointing from it, is ever written through. Synced, renamed, the directory
  // synced: after a power cut the file is the old one or the whole new one.
  std::string tmp_name = file.string() + ".tmp-XXXXXX";
  const int fd = disk::make_temp(tmp_name);
  const fs::path tmp = tmp_name;
  try {
    if (::fchmod(fd, 0644) != 0) fail(tmp, std::string("fchmod: ") + std::strerror(errno));
    disk::write_all(fd, tmp, bytes.data(), bytes.size());
    disk::sync(fd, tmp);
  } catch (...) {
    disk::close_file(fd);
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  disk::close_file(fd);
  try {
    disk::rename(tmp, file);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  disk::sync_dir(file.parent_path());
}

void MachineStore::append_line(int& fd, const fs::path& file, const std::string& line) {
  if (fd < 0) {
    fd = disk::open_file(file, O_WRONLY | O_CREAT | O_APPEND, 0644);
    disk::sync_dir(dir_);  // a file just made: its name on disk before its first line
  }
  disk::write_all(fd, file, line.data(), line.size());
  disk::sync_data(fd, file);
}

LoadedState MachineStore::load() {
  LoadedState st;
  const fs::path mfile = dir_ / "machine.json";
  if (fs::exists(mfile)) {
    std::ifstream in(mfile, std::ios::binary);
    json j = json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object()) fail(mfile, "not a JSON object");
    try {
      if (j.contains("job") && !j["job"].is_null()) {
        const json& jj = j["job"];
        StoredJob job;
        job.id = parse_hex64(jj.at("id"));
        job.owner = parse_hex64(jj.at("owner"));
        job.layer_count = json_whole<std::uint32_t>(jj, "layer_count");
        job.run = json_whole<std::uint32_t>(jj, "run");
        job.state = state_from(jj.at("state").get<std::string>(), mfile);
        job.error = static_cast<protocol::MachineError>(json_whole<std::uint16_t>(jj, "error"));
        job.pause_cause = pause_from(jj.value("pause", std::string("none")), mfile);
        st.job = job;
      }
    } catch (const std::runtime_error&) {
      throw;
    } catch (const std::exception& e) {
      fail(mfile, e.what());
    }
  }
  const fs::path lfile = dir_ / "build-log.jsonl";
  const auto built = read_lines(lfile);
  const fs::path sfile = dir_ / "build-starts.jsonl";
  const auto starts = read_lines(sfile);
  if (!st.job) return st;
  const std::string id = hex64(st.job->id);
  try {
    for (const json& s : starts)
      if (s.value("job", "") == id && json_whole_or<std::uint32_t>(s, "run", 0) == st.job->run) {
        const auto layer = json_whole<std::uint32_t>(s, "layer");
        if (!st.started || layer > *st.started) st.started = layer;
      }
  } catch (const std::exception& e) {
    fail(sfile, std::string("malformed line: ") + e.what());
  }
  try {
    for (const json& b : built) {
      if (b.value("job", "") != id || json_whole_or<std::uint32_t>(b, "run", 0) != st.job->run) continue;
      BuildRecord r;
      r.layer = json_whole<std::uint32_t>(b, "layer");
      r.z_mm = b.at("z").get<double>();
      r.thickness_mm = b.at("thickness").get<double>();
      r.loops = json_whole<std::size_t>(b, "loops");
      r.vertices = json_whole<std::size_t>(b, "vertices");
      r.crc = json_whole<std::uint32_t>(b, "crc");
      r.z_nm = json_whole<std::int32_t>(b, "z_nm");
      if (r.layer != st.built.size())
        fail(lfile, fmt::format("layer {} logged out of order (expected {})", r.layer,
                                st.built.size()));
      st.built.push_back(r);
    }
  } catch (const std::runtime_error&) {
    throw;
  } catch (const std::exception& e) {
    fail(lfile, std::string("malformed line: ") + e.what());
  }

  // The commits: the job's journal. Missing if the machine stopped between writing
  // machine.json and creating it: then nothing was committed, and it is made now.
  const fs::path jfile = journal_path(*st.job);
  if (!fs::exists(jfile)) {
    begin_journal(*st.job);
    return st;
  }
  const std::string bytes = slurp(jfile);
  const ScannedJournal scan = scan_journal(bytes);
  if (!scan.header || scan.header->job != st.job->id || scan.header->run != st.job->run)
    fail(jfile, fmt::format("not the journal of job {} run {}", id, st.job->run));
  if (scan.damage_at)
    fail(jfile, fmt::format("damaged record at byte offset {} of {}, with acknowledged commits "
                            "after it (the next valid record at offset {}): not a torn tail, so "
                            "nothing is cut; the machine does not start on it (restore the "
                            "file, or start on a fresh --state-dir)",
                            *scan.damage_at, bytes.size(), scan.next_valid_at));
  for (std::size_t i = 0; i < scan.commits.size(); ++i) {
    if (scan.commits[i].index != i)
      fail(jfile, fmt::format("commit of layer {} out of order (expected {})", scan.commits[i].index, i));
    st.commits.push_back(scan.commits[i]);
    if (i >= st.built.size())
      st.unbuilt.push_back(journal_payload(bytes, scan.payload_at[i], scan.commits[i].words));
  }
  // Everything built was committed first: the build log must agree with the commits.
  if (st.built.size() > st.commits.size())
    fail(lfile, fmt::format("{} layers of job {} run {} are logged built, but its journal {} "
                            "holds {} commits: the files do not belong together",
                            st.built.size(), id, st.job->run, jfile.string(), st.commits.size()));
  for (std::size_t i = 0; i < st.built.size(); ++i)
    if (st.built[i].crc != st.commits[i].crc || st.built[i].z_nm != st.commits[i].z_nm)
      fail(lfile, fmt::format("layer {} is logged built with CRC {:08x} at z {} nm, but its "
                              "commit in {} has CRC {:08x} at z {} nm: the files do not belong "
                              "together", i, st.built[i].crc, st.built[i].z_nm, jfile.string(),
                              st.commits[i].crc, st.commits[i].z_nm));
  if (scan.good_end < bytes.size()) {  // a torn tail: a commit never acknowledged
    try {
      disk::truncate_synced(jfile, static_cast<off_t>(scan.good_end));
    } catch (const std::runtime_error& e) {
      fail(jfile, std::string("cannot cut the torn tail: ") + e.what());
    }
  }
  return st;
}

void MachineStore::save_job(const std::optional<StoredJob>& job) {
  json j;
  j["format"] = 1;
  if (job) {
    j["job"] = {{"id", hex64(job->id)},
                {"owner", hex64(job->owner)},
                {"layer_count", job->layer_count},
                {"run", job->run},
                {"state", std::string(protocol::to_string(job->state))},
                {"error", static_cast<int>(job->error)},
                {"pause", std::string(pause_name(job->pause_cause))}};
  } else {
    j["job"] = nullptr;
  }
  atomic_write(dir_ / "machine.json", j.dump(2) + "\n");
}

void MachineStore::begin_journal(const StoredJob& job) {
  if (journal_fd_ >= 0) {
    ::close(journal_fd_);
    journal_fd_ = -1;
  }
  journal_torn_ = false;
  std::error_code ec;
  const fs::path mine = journal_path(job);
  std::vector<fs::path> old;
  for (const auto& e : fs::directory_iterator(dir_, ec))
    if (e.path().extension() == ".journal" && e.path() != mine) old.push_back(e.path());
  for (const auto& p : old) disk::remove(p);  // synced with the new one's directory sync
  atomic_write(mine, encode_journal_header({job.id, job.run}));
  open_journal(job);
}

void MachineStore::open_journal(const StoredJob& job) {
  if (journal_fd_ >= 0 && journal_job_ == job.id && journal_run_ == job.run) return;
  if (journal_fd_ >= 0) ::close(journal_fd_);
  const fs::path file = journal_path(job);
  journal_fd_ = disk::open_file(file, O_WRONLY | O_APPEND);
  journal_job_ = job.id;
  journal_run_ = job.run;
}

void MachineStore::append_commit(const StoredJob& job, const CommitRecord& c,
                                 const std::vector<std::uint16_t>& payload) {
  const fs::path file = journal_path(job);
  if (journal_torn_) fail(file, "holds a torn record that could not be taken back; begin a new job");
  open_journal(job);
  const std::string rec = encode_commit_record(c, payload);
  const off_t end = ::lseek(journal_fd_, 0, SEEK_END);
  if (end < 0) fail(file, std::string("lseek: ") + std::strerror(errno));
  try {
    disk::write_all(journal_fd_, file, rec.data(), rec.size());
    disk::sync_data(journal_fd_, file);
  } catch (...) {
    // Not acknowledged: take the record back, so that a later commit does not land
    // behind a torn one (which load would stop at). If even that fails, no commit of
    // this job may be appended any more.
    try {
      disk::truncate(journal_fd_, file, end);
    } catch (const std::exception&) {
      journal_torn_ = true;
    }
    throw;
  }
}

void MachineStore::append_start(const StoredJob& job, std::uint32_t layer) {
  const double t = std::chrono::duration<double>(
                       std::chrono::system_clock::now().time_since_epoch()).count();
  const json j = {{"job", hex64(job.id)}, {"run", job.run}, {"layer", layer}, {"time", t}};
  append_line(start_fd_, dir_ / "build-starts.jsonl", j.dump() + "\n");
}

void MachineStore::append_build(const StoredJob& job, const BuildRecord& b) {
  const double t = std::chrono::duration<double>(
                       std::chrono::system_clock::now().time_since_epoch()).count();
  json j = {{"job", hex64(job.id)}, {"run", job.run}, {"layer", b.layer}, {"z", b.z_mm},
            {"thickness", b.thickness_mm}, {"loops", b.loops}, {"vertices", b.vertices},
            {"crc", b.crc}, {"z_nm", b.z_nm}, {"time", t}};
  if (b.scan) {
    j["hatches"] = b.scan->hatches;
    j["vector_mm"] = b.scan->vector_mm;
    j["jump_mm"] = b.scan->jump_mm;
    j["energy_j_mm3"] = b.scan->energy_j_mm3;
    j["scan_s"] = b.scan->scan_s;
    j["coverage"] = b.scan->coverage;
    j["raster_points"] = b.scan->raster_points;
    j["uncovered"] = b.scan->uncovered;
  }
  append_line(log_fd_, dir_ / "build-log.jsonl", j.dump() + "\n");
}

}  // namespace cloudrp::sim
