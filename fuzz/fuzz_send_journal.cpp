// fuzz_send_journal — the controller's send journal reader (machine::read_journal,
// Journal::reopen) on any bytes.
// Properties: nothing crashes, and the reader either throws FormatError or returns a
// state whose counts agree (confirmed_count = the layers marked confirmed, at most the
// layer count); reopening it drops at most a torn last record and then appends: one more
// confirmation and the end record read back as the same state plus those two, with no
// torn tail.
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "fuzz/fuzz_rig.h"
#include "machine/journal.h"
#include "core/format_error.h"

namespace {

using namespace cloudrp;
using machine::JournalState;

void check_counts(const JournalState& s) {
  std::size_t n = 0;
  for (bool c : s.confirmed) n += c;
  if (n != s.confirmed_count || s.confirmed.size() != s.header.layer_count) std::abort();
  if (s.next_unconfirmed() > s.header.layer_count) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return 0;
  static const std::filesystem::path dir = fuzzing::scratch_dir("send-journal");
  const std::filesystem::path file = dir / "send.journal";
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                static_cast<std::streamsize>(size));
  JournalState s;
  try {
    s = machine::read_journal(file);
  } catch (const FormatError&) {
    return 0;
  }
  check_counts(s);
  if (s.header.layer_count > 1'000'000) return 0;  // the vector is its size: keep runs fast
  try {
    machine::Journal j = machine::Journal::reopen(file);
    if (j.state().confirmed != s.confirmed || j.state().end != s.end) std::abort();
    const std::size_t next = s.next_unconfirmed();
    if (next < s.header.layer_count) j.confirm(next);
    j.note_begin();
    j.finish(JournalState::End::done);
  } catch (const FormatError&) {
    std::abort();  // it read, so it must reopen and take appends
  }
  const JournalState again = machine::read_journal(file);
  check_counts(again);
  if (again.torn_tail || again.end != JournalState::End::done || !again.begun) std::abort();
  const std::size_t expect = s.confirmed_count + (s.next_unconfirmed() < s.header.layer_count ? 1 : 0);
  if (again.confirmed_count != expect) std::abort();
  if (again.header.job_id != s.header.job_id || again.header.owner != s.header.owner) std::abort();
  return 0;
}
