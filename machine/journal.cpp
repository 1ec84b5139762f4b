#include "machine/journal.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <type_traits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "drivers/protocol/crc32.h"
#include "drivers/protocol/durable_io.h"
#include "drivers/protocol/json_whole.h"
#include "machine/job_id.h"
#include "core/format_error.h"

namespace cloudrp::machine {

namespace {

using nlohmann::json;
constexpr std::size_t kMaxLayers = 100'000'000;

constexpr int kVersion = 2;  // 2: every record carries "crc"; 1 (read only): none

// Numbers of a record: whole and in range, or the record is damaged (json_whole.h).
using protocol::json_whole;
using protocol::json_whole_or;

// The record's "version", or -1 when it has none that is a whole number.
int version_of(const json& j) {
  try {
    return j.is_object() ? json_whole_or<int>(j, "version", 0) : 0;
  } catch (const std::invalid_argument&) {
    return -1;
  }
}

// CRC-32 of the record as dumped without its "crc" (nlohmann's objects keep their keys
// sorted, so the dump is the same on reading back).
std::string crc_of(const json& j) {
  return fmt::format("{:08x}", protocol::crc32(j.dump()));
}

// The record line: the object with its "crc" added, and a newline.
std::string sealed(json j) {
  const std::string crc = crc_of(j);
  j["crc"] = crc;
  return j.dump() + "\n";
}

// Checks and removes the record's "crc" (version 2); throws if it is missing or wrong.
void unseal(json& j) {
  if (!j.is_object() || !j.contains("crc") || !j["crc"].is_string())
    throw std::invalid_argument("record without its crc");
  const std::string crc = j["crc"].get<std::string>();
  j.erase("crc");
  if (crc != crc_of(j)) throw std::invalid_argument("crc mismatch: the record was altered");
}

std::string header_line(const JournalHeader& h) {
  json j = {{"journal", "cloudrp-send"}, {"version", kVersion}, {"job_id", to_hex(h.job_id)},
            {"owner", to_hex(h.owner)},   {"layers", h.layer_count}, {"job", h.job_file},
            {"profile", h.profile_file},  {"machine", h.machine}};
  return sealed(std::move(j));
}

JournalHeader parse_header(const json& j) {
  if (!j.is_object() || j.value("journal", "") != "cloudrp-send")
    throw std::invalid_argument("not a cloudrp send journal");
  const int version = json_whole_or<int>(j, "version", 0);
  if (version != 1 && version != kVersion) throw std::invalid_argument("unsupported journal version");
  JournalHeader h;
  h.job_id = from_hex(j.at("job_id").get<std::string>());
  h.owner = from_hex(j.at("owner").get<std::string>());
  h.layer_count = json_whole<std::size_t>(j, "layers");
  if (h.layer_count > kMaxLayers) throw std::invalid_argument("layer count out of range");
  h.job_file = j.value("job", "");
  h.profile_file = j.value("profile", "");
  h.machine = j.value("machine", "");
  return h;
}

// Applies one record line to the state; throws on anything malformed.
void apply_record(JournalState& s, const json& j) {
  if (!j.is_object()) throw std::invalid_argument("record is not an object");
  if (j.contains("confirmed")) {
    const auto i = json_whole<std::size_t>(j, "confirmed");
    if (i >= s.header.layer_count) throw std::invalid_argument("confirmed layer out of range");
    if (!s.confirmed[i]) {
      s.confirmed[i] = true;
      ++s.confirmed_count;
    }
  } else if (j.contains("intent")) {
    if (j.at("intent").get<std::string>() != "begin") throw std::invalid_argument("unknown intent");
    if (!s.begun && j.contains("store")) {
      s.intent_store = from_hex(j.at("store").get<std::string>());
      s.intent_jobs_begun = json_whole<std::uint32_t>(j, "jobs_begun");
    }
    s.begun = true;
  } else if (j.contains("end")) {
    const std::string e = j.at("end").get<std::string>();
    if (e == "done") s.end = JournalState::End::done;
    else if (e == "aborted") s.end = JournalState::End::aborted;
    else throw std::invalid_argument("unknown end '" + e + "'");
  } else {
    throw std::invalid_argument("unknown record");
  }
}

// Parses the journal text; returns the state and the byte length of the good prefix.
std::pair<JournalState, std::size_t> parse(const std::filesystem::path& path,
                                           const std::string& text) {
  JournalState s;
  std::size_t pos = 0, line_no = 0, good = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const bool last = nl == std::string::npos || nl + 1 == text.size();
    const std::string line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    ++line_no;
    try {
      if (nl == std::string::npos) throw std::invalid_argument("no newline");  // torn
      json j = json::parse(line);
      if (line_no == 1) {
        if (version_of(j) >= 2) {
          unseal(j);
          s.sealed = true;
        }
        s.header = parse_header(j);
        s.confirmed.assign(s.header.layer_count, false);
      } else {
        if (s.sealed) unseal(j);
        apply_record(s, j);
      }
    } catch (const std::exception& e) {
      if (line_no == 1 && !last) throw FormatError::at_line(path, 1, std::string("bad header: ") + e.what());
      if (!last) throw FormatError::at_line(path, line_no, std::string("damaged record: ") + e.what());
      if (line_no == 1) throw FormatError::at_line(path, 1, "the journal header is torn; nothing to resume from");
      s.torn_tail = true;
      break;
    }
    good = nl + 1;
    pos = nl + 1;
  }
  if (line_no == 0) throw FormatError(path, "empty journal");
  return {std::move(s), good};
}

std::string slurp(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw FormatError(path, std::string("cannot read: ") + std::strerror(errno));
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw FormatError(path, std::string("cannot read: ") + std::strerror(err));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

// A failed sync stops the run: what the journal says must be on disk before the
// controller acts on it.
void check(const protocol::DurableFailure& f, const std::filesystem::path& journal) {
  if (f) throw FormatError(journal, "cannot make the journal durable: " + f.message());
}

int open_append(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) throw FormatError(path, std::string("cannot open for appending: ") + std::strerror(errno));
  return fd;
}

}  // namespace

std::size_t JournalState::next_unconfirmed() const {
  for (std::size_t i = 0; i < confirmed.size(); ++i)
    if (!confirmed[i]) return i;
  return confirmed.size();
}

std::filesystem::path journal_path(const std::filesystem::path& state_dir, std::uint64_t id) {
  return state_dir / ("send-" + to_hex(id) + ".journal");
}

JournalState read_journal(const std::filesystem::path& path) {
  return parse(path, slurp(path)).first;
}

Journal Journal::create(const std::filesystem::path& path, const JournalHeader& header) {
  if (header.layer_count > kMaxLayers) throw FormatError(path, "layer count out of range");
  if (path.has_parent_path())
    if (const auto f = protocol::create_directories_durably(path.parent_path()))
      throw FormatError(path.parent_path(), "cannot create the state directory: " + f.message());
  // A temporary of our own: unique name, created exclusively (mkostemp: O_CREAT|O_EXCL),
  // so no other process's file, and nothing a stale name points to, is ever written.
  std::string tmp_name = path.string() + ".new-XXXXXX";
  const int wfd = ::mkostemp(tmp_name.data(), O_CLOEXEC);
  const std::filesystem::path tmp = tmp_name;
  if (wfd < 0) throw FormatError(path, std::string("cannot create a temporary file: ") + std::strerror(errno));
  const std::string line = header_line(header);
  const bool ok = ::fchmod(wfd, 0644) == 0 &&
                  ::write(wfd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  const int write_err = errno;
  const protocol::DurableFailure synced = ok ? protocol::sync_file(wfd, tmp) : protocol::DurableFailure{};
  ::close(wfd);
  if (!ok || synced) {
    ::unlink(tmp.c_str());
    if (!ok) throw FormatError(path, std::string("cannot write the journal: ") + std::strerror(write_err));
    check(synced, path);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw FormatError(path, std::string("cannot write the journal: ") + std::strerror(err));
  }
  check(protocol::sync_directory(path.parent_path()), path);
  JournalState s;
  s.header = header;
  s.confirmed.assign(header.layer_count, false);
  return Journal(path, open_append(path), std::move(s));
}

Journal Journal::reopen(const std::filesystem::path& path) {
  const std::string text = slurp(path);
  auto [state, good] = parse(path, text);
  const int fd = open_append(path);
  if (good < text.size()) {
    if (::ftruncate(fd, static_cast<off_t>(good)) != 0) {
      const int err = errno;
      ::close(fd);
      throw FormatError(path, std::string("cannot drop the torn last record: ") + std::strerror(err));
    }
    // The cut is on disk before anything is appended after it.
    if (const auto f = protocol::sync_file(fd, path)) {
      ::close(fd);
      check(f, path);
    }
  }
  return Journal(path, fd, std::move(state));
}

Journal::Journal(std::filesystem::path path, int fd, JournalState state)
    : path_(std::move(path)), fd_(fd), state_(std::move(state)) {}

Journal::Journal(Journal&& o) noexcept
    : path_(std::move(o.path_)), fd_(o.fd_), state_(std::move(o.state_)) {
  o.fd_ = -1;
}

Journal& Journal::operator=(Journal&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(o.path_);
    fd_ = o.fd_;
    state_ = std::move(o.state_);
    o.fd_ = -1;
  }
  return *this;
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

void Journal::append(const std::string& line) {
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw FormatError(path_, std::string("cannot append: ") + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
  check(protocol::sync_file(fd_, path_), path_);
}

void Journal::confirm(std::size_t index) {
  if (index >= state_.header.layer_count) throw std::out_of_range("journal: layer index out of range");
  if (state_.confirmed[index]) return;
  append(sealed({{"confirmed", index}}));
  state_.confirmed[index] = true;
  ++state_.confirmed_count;
}

void Journal::note_begin(std::optional<std::uint64_t> store, std::uint32_t jobs_begun) {
  if (state_.begun) return;
  json j = {{"intent", "begin"}};
  if (store) {
    j["store"] = to_hex(*store);
    j["jobs_begun"] = jobs_begun;
  }
  append(sealed(std::move(j)));
  state_.begun = true;
  state_.intent_store = store;
  state_.intent_jobs_begun = store ? jobs_begun : 0;
}

void Journal::finish(JournalState::End end) {
  if (end == JournalState::End::open) return;
  append(sealed({{"end", end == JournalState::End::done ? "done" : "aborted"}}));
  state_.end = end;
}

}  // namespace cloudrp::machine
