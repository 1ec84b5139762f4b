#include "console/console_db.h"

#include <fmt/format.h>
#include <sqlite3.h>

#include <stdexcept>

namespace cloudrp::console {
namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS machines(
  id TEXT PRIMARY KEY, name TEXT, uri TEXT, profile TEXT, first_seen TEXT, last_seen TEXT);
CREATE TABLE IF NOT EXISTS jobs(
  id INTEGER PRIMARY KEY AUTOINCREMENT, name TEXT, machine TEXT, kind TEXT, upload TEXT, cli TEXT,
  settings TEXT, state TEXT, layers INTEGER, layers_built INTEGER, queue_pos INTEGER,
  error TEXT, plan TEXT, created TEXT, updated TEXT);
CREATE TABLE IF NOT EXISTS events(
  seq INTEGER PRIMARY KEY AUTOINCREMENT, job INTEGER, machine TEXT, time TEXT, kind TEXT,
  who TEXT, text TEXT);
CREATE INDEX IF NOT EXISTS events_job ON events(job);
)sql";

// One prepared statement, finalized when it goes.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK) s_ = nullptr;
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  bool ok() const { return s_ != nullptr; }
  void text(int i, const std::string& v) { sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT); }
  void integer(int i, std::int64_t v) { sqlite3_bind_int64(s_, i, v); }
  // Binds the values to ?1, ?2, ... in order (text for strings, integers otherwise).
  template <class... V>
  void bind_all(const V&... v) {
    int i = 0;
    (bind_one(++i, v), ...);
  }
  int step() { return sqlite3_step(s_); }
  std::string col_text(int i) {
    const unsigned char* t = sqlite3_column_text(s_, i);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  std::int64_t col_int(int i) { return sqlite3_column_int64(s_, i); }

 private:
  void bind_one(int i, const std::string& v) { text(i, v); }
  void bind_one(int i, std::int64_t v) { integer(i, v); }
  sqlite3_stmt* s_ = nullptr;
};

nlohmann::json parse_or_empty(const std::string& s) {
  nlohmann::json j = nlohmann::json::parse(s, nullptr, false);
  return j.is_discarded() ? nlohmann::json::object() : j;
}

// Binds JobRecord's columns 1..14 in the order of kJobColumns.
constexpr const char* kJobColumns =
    "name, machine, kind, upload, cli, settings, state, layers, layers_built, queue_pos, error, "
    "plan, created, updated";

void bind_job(Statement& s, const JobRecord& j) {
  s.bind_all(j.name, j.machine, j.kind, j.upload, j.cli, j.settings.dump(), std::string(to_string(j.state)),
             static_cast<std::int64_t>(j.layers), static_cast<std::int64_t>(j.layers_built), j.queue_pos,
             j.error, j.plan.dump(), j.created, j.updated);
}

}  // namespace

ConsoleDb::ConsoleDb(const std::filesystem::path& file) : file_(file) {
  if (sqlite3_open(file.c_str(), &db_) != SQLITE_OK) fail("cannot open");
  sqlite3_busy_timeout(db_, 5000);
  exec("PRAGMA journal_mode=WAL;");
  exec("PRAGMA synchronous=FULL;");
  exec(kSchema);
}

ConsoleDb::~ConsoleDb() { sqlite3_close(db_); }

void ConsoleDb::fail(const std::string& what) {
  throw std::runtime_error(fmt::format("{}: {}: {}", file_.string(), what,
                                       db_ ? sqlite3_errmsg(db_) : "out of memory"));
}

void ConsoleDb::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "?";
    sqlite3_free(err);
    throw std::runtime_error(fmt::format("{}: {}", file_.string(), msg));
  }
}

void ConsoleDb::machine_seen(const MachineRow& m) {
  std::lock_guard lock(mu_);
  Statement s(db_,
              "INSERT INTO machines(id, name, uri, profile, first_seen, last_seen) VALUES(?1,?2,?3,?4,?5,?5) "
              "ON CONFLICT(id) DO UPDATE SET name=?2, uri=?3, profile=?4, last_seen=?5");
  if (!s.ok()) fail("cannot record a machine");
  s.bind_all(m.id, m.name, m.uri, m.profile, m.last_seen);
  if (s.step() != SQLITE_DONE) fail("cannot record machine " + m.id);
}

std::vector<MachineRow> ConsoleDb::machines() {
  std::lock_guard lock(mu_);
  Statement s(db_, "SELECT id, name, uri, profile, first_seen, last_seen FROM machines ORDER BY id");
  if (!s.ok()) fail("cannot read the machines");
  std::vector<MachineRow> out;
  while (s.step() == SQLITE_ROW)
    out.push_back({s.col_text(0), s.col_text(1), s.col_text(2), s.col_text(3), s.col_text(4), s.col_text(5)});
  return out;
}

std::int64_t ConsoleDb::insert_job(const JobRecord& j) {
  std::lock_guard lock(mu_);
  Statement s(db_, fmt::format("INSERT INTO jobs({}) VALUES(?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13,?14)",
                               kJobColumns).c_str());
  if (!s.ok()) fail("cannot record a job");
  bind_job(s, j);
  if (s.step() != SQLITE_DONE) fail("cannot record a job");
  return sqlite3_last_insert_rowid(db_);
}

void ConsoleDb::update_job(const JobRecord& j) {
  std::lock_guard lock(mu_);
  Statement s(db_,
              "UPDATE jobs SET name=?1, machine=?2, kind=?3, upload=?4, cli=?5, settings=?6, state=?7, "
              "layers=?8, layers_built=?9, queue_pos=?10, error=?11, plan=?12, created=?13, updated=?14 "
              "WHERE id=?15");
  if (!s.ok()) fail("cannot update a job");
  bind_job(s, j);
  s.integer(15, j.id);
  if (s.step() != SQLITE_DONE) fail(fmt::format("cannot update job {}", j.id));
}

std::vector<JobRecord> ConsoleDb::jobs() {
  std::lock_guard lock(mu_);
  Statement s(db_, fmt::format("SELECT id, {} FROM jobs ORDER BY id", kJobColumns).c_str());
  if (!s.ok()) fail("cannot read the jobs");
  std::vector<JobRecord> out;
  while (s.step() == SQLITE_ROW) {
    JobRecord j;
    j.id = s.col_int(0);
    j.name = s.col_text(1);
    j.machine = s.col_text(2);
    j.kind = s.col_text(3);
    j.upload = s.col_text(4);
    j.cli = s.col_text(5);
    j.settings = parse_or_empty(s.col_text(6));
    j.state = parse_job_state(s.col_text(7)).value_or(JobState::failed);
    j.layers = static_cast<std::size_t>(s.col_int(8));
    j.layers_built = static_cast<std::size_t>(s.col_int(9));
    j.queue_pos = s.col_int(10);
    j.error = s.col_text(11);
    j.plan = parse_or_empty(s.col_text(12));
    j.created = s.col_text(13);
    j.updated = s.col_text(14);
    out.push_back(std::move(j));
  }
  return out;
}

std::int64_t ConsoleDb::add_event(EventRow e) {
  std::lock_guard lock(mu_);
  Statement s(db_, "INSERT INTO events(job, machine, time, kind, who, text) VALUES(?1,?2,?3,?4,?5,?6)");
  if (!s.ok()) fail("cannot record an event");
  s.bind_all(e.job, e.machine, e.time, e.kind, e.who, e.text);
  if (s.step() != SQLITE_DONE) fail("cannot record an event");
  return sqlite3_last_insert_rowid(db_);
}

std::vector<EventRow> ConsoleDb::events(std::int64_t job, std::size_t limit) {
  std::lock_guard lock(mu_);
  Statement s(db_, job > 0
                       ? "SELECT seq, job, machine, time, kind, who, text FROM (SELECT * FROM events "
                         "WHERE job=?1 ORDER BY seq DESC LIMIT ?2) ORDER BY seq"
                       : "SELECT seq, job, machine, time, kind, who, text FROM (SELECT * FROM events "
                         "ORDER BY seq DESC LIMIT ?2) ORDER BY seq");
  if (!s.ok()) fail("cannot read the events");
  if (job > 0) s.integer(1, job);
  s.integer(2, static_cast<std::int64_t>(limit));
  std::vector<EventRow> out;
  while (s.step() == SQLITE_ROW)
    out.push_back({s.col_int(0), s.col_int(1), s.col_text(2), s.col_text(3), s.col_text(4),
                   s.col_text(5), s.col_text(6)});
  return out;
}

}  // namespace cloudrp::console
