// fuzz_sim_journal — the simulated machine's journal scan (sim::scan_journal) and the
// store's load of a state directory (sim::MachineStore::load: machine.json, the job's
// journal, build-log.jsonl, build-starts.jsonl).
// Input, byte 0 bit 0 clear: the bytes are a journal, scanned as they are. Set: a state
// directory is made from the rest — a journal of job 0x1111 run 1 holding the records the
// input describes (index, length, word values, each one maybe spoilt), then cut or
// overwritten where the input says, and a build log whose lines follow those records
// (each one maybe spoilt, or raw text) — and loaded twice.
// Properties: nothing crashes; the scan's records lie inside the bytes and re-encode to
// the bytes they were read from, with no valid record left unreported before good_end;
// damage is reported only before a valid record; load either throws std::runtime_error
// (naming a file) or gives commits that begin at 0 and follow each other, a build log
// that is a prefix of them, and one payload of the right length per unbuilt commit; a
// second load (a restart after the first one cut a torn tail) gives the same.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "drivers/protocol/crc32.h"
#include "fuzz/fuzz_rig.h"
#include "sim/commit_journal.h"
#include "sim/machine_store.h"

namespace {

using namespace cloudrp;

void check_scan(std::string_view bytes) {
  const sim::ScannedJournal s = sim::scan_journal(bytes);
  if (s.commits.size() != s.payload_at.size()) std::abort();
  if (!s.header) {
    if (!s.commits.empty() || s.damage_at) std::abort();
    return;
  }
  if (s.good_end > bytes.size() || s.good_end < sim::kJournalHeaderBytes) std::abort();
  std::size_t at = sim::kJournalHeaderBytes;
  for (std::size_t i = 0; i < s.commits.size(); ++i) {
    const auto words = sim::journal_payload(bytes, s.payload_at[i], s.commits[i].words);
    const std::string rec = sim::encode_commit_record(s.commits[i], words);
    if (bytes.substr(at, rec.size()) != rec) std::abort();
    at += rec.size();
  }
  if (at != s.good_end) std::abort();
  if (s.damage_at && (*s.damage_at != s.good_end || s.next_valid_at <= *s.damage_at ||
                      s.next_valid_at >= bytes.size()))
    std::abort();
}

void write_file(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

struct Loaded {
  bool ok = false;
  std::size_t commits = 0, built = 0;
  std::optional<std::uint32_t> started;
  bool operator==(const Loaded&) const = default;
};

Loaded load(const std::filesystem::path& dir) {
  Loaded r;
  try {
    sim::MachineStore store(dir);
    const sim::LoadedState st = store.load();
    r.ok = true;
    r.commits = st.commits.size();
    r.built = st.built.size();
    r.started = st.started;
    if (st.built.size() > st.commits.size()) std::abort();
    if (st.unbuilt.size() != st.commits.size() - st.built.size()) std::abort();
    for (std::size_t i = 0; i < st.commits.size(); ++i)
      if (st.commits[i].index != i) std::abort();
    for (std::size_t i = 0; i < st.built.size(); ++i)
      if (st.built[i].layer != i || st.built[i].crc != st.commits[i].crc) std::abort();
    for (std::size_t k = 0; k < st.unbuilt.size(); ++k)
      if (st.unbuilt[k].size() != st.commits[st.built.size() + k].words) std::abort();
  } catch (const std::runtime_error&) {
  }
  return r;
}

void state_dir(FuzzedDataProvider& in, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  std::filesystem::create_directories(dir, ec);
  const char* states[] = {"receiving", "building", "paused", "fault", "done", "aborted", "idle"};
  const nlohmann::json job = {{"format", 1},
                              {"job", {{"id", "0000000000001111"}, {"owner", "00000000000000aa"},
                                       {"layer_count", in.ConsumeIntegralInRange<int>(1, 6)},
                                       {"run", 1}, {"state", states[in.ConsumeIntegralInRange<int>(0, 6)]},
                                       {"error", 0}, {"pause", "none"}}}};
  write_file(dir / "machine.json", job.dump());
  std::string journal = sim::encode_journal_header({0x1111, 1});
  std::string log, starts;
  const int records = in.ConsumeIntegralInRange<int>(0, 6);
  for (int i = 0; i < records; ++i) {
    sim::CommitRecord c;
    c.index = in.ConsumeBool() ? static_cast<std::uint32_t>(i) : in.ConsumeIntegral<std::uint8_t>();
    std::vector<std::uint16_t> words(in.ConsumeIntegralInRange<std::size_t>(0, 40));
    for (auto& w : words) w = in.ConsumeIntegral<std::uint16_t>();
    c.words = static_cast<std::uint32_t>(words.size());
    c.crc = protocol::crc32_words(words) ^ (in.ConsumeBool() ? 0u : in.ConsumeIntegral<std::uint32_t>());
    c.z_nm = in.ConsumeIntegral<std::int32_t>();
    journal += sim::encode_commit_record(c, words);
    if (in.ConsumeBool()) {
      nlohmann::json b = {{"job", "0000000000001111"}, {"run", 1}, {"layer", c.index}, {"z", c.z_nm / 1e6},
                          {"thickness", 0.1}, {"loops", 1}, {"vertices", 4},
                          {"crc", in.ConsumeBool() ? c.crc : in.ConsumeIntegral<std::uint32_t>()},
                          {"z_nm", c.z_nm}, {"time", 0}};
      log += in.ConsumeBool() ? b.dump() + "\n" : in.ConsumeRandomLengthString(64);
    }
    if (in.ConsumeBool())
      starts += nlohmann::json({{"job", "0000000000001111"}, {"run", 1}, {"layer", c.index}, {"time", 0}}).dump() +
                (in.ConsumeBool() ? "\n" : "");
  }
  // Spoil the journal: overwrite some bytes, then maybe cut it.
  const int hits = in.ConsumeIntegralInRange<int>(0, 3);
  for (int h = 0; h < hits && !journal.empty(); ++h)
    journal[in.ConsumeIntegralInRange<std::size_t>(0, journal.size() - 1)] = static_cast<char>(in.ConsumeIntegral<std::uint8_t>());
  if (in.ConsumeBool()) journal.resize(in.ConsumeIntegralInRange<std::size_t>(0, journal.size()));
  journal += in.ConsumeRandomLengthString(64);  // torn or junk tail
  write_file(dir / "job-0000000000001111-1.journal", journal);
  write_file(dir / "build-log.jsonl", log);
  write_file(dir / "build-starts.jsonl", starts);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0 || size > 16384) return 0;
  if ((data[0] & 1) == 0) {
    check_scan(std::string_view(reinterpret_cast<const char*>(data + 1), size - 1));
    return 0;
  }
  static const std::filesystem::path base = fuzzing::scratch_dir("journal");
  FuzzedDataProvider in(data + 1, size - 1);
  const std::filesystem::path dir = base / "state";
  state_dir(in, dir);
  check_scan([&] {
    std::ifstream f(dir / "job-0000000000001111-1.journal", std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  }());
  const Loaded first = load(dir);
  const Loaded second = load(dir);
  if (first.ok && !(second == first)) std::abort();
  return 0;
}
