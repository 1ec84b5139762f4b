#include "sim/commit_journal.h"

#include <stdexcept>

#include "drivers/protocol/crc32.h"
#include "drivers/protocol/register_map.h"

namespace cloudrp::sim {
namespace {

constexpr char kMagic[4] = {'C', 'R', 'P', 'J'};
constexpr std::uint32_t kFormat = 1;
constexpr std::size_t kRecordFixed = 16;  // index, crc, words, z_nm

void put32(std::string& s, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) s.push_back(static_cast<char>((v >> shift) & 0xFF));
}

std::uint32_t get32(std::string_view s, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}

std::uint32_t crc_of(std::string_view s) {
  return protocol::crc32(std::span(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()));
}

}  // namespace

std::string encode_journal_header(const JournalHeader& h) {
  std::string s(kMagic, 4);
  put32(s, kFormat);
  put32(s, static_cast<std::uint32_t>(h.job >> 32));
  put32(s, static_cast<std::uint32_t>(h.job));
  put32(s, h.run);
  put32(s, crc_of(s));
  return s;
}

std::string encode_commit_record(const CommitRecord& c, std::span<const std::uint16_t> payload) {
  if (payload.size() != c.words) throw std::invalid_argument("commit record: payload length is not its word count");
  std::string body;
  body.reserve(kRecordFixed + 2 * payload.size());
  put32(body, c.index);
  put32(body, c.crc);
  put32(body, c.words);
  put32(body, static_cast<std::uint32_t>(c.z_nm));
  for (std::uint16_t w : payload) {
    body.push_back(static_cast<char>(w >> 8));
    body.push_back(static_cast<char>(w & 0xFF));
  }
  std::string rec;
  rec.reserve(body.size() + 8);
  put32(rec, static_cast<std::uint32_t>(body.size()));
  rec += body;
  put32(rec, crc_of(body));
  return rec;
}

namespace {

// A valid record at `at`? Returns its commit; checks the CRC last (it costs O(n)).
std::optional<CommitRecord> record_at(std::string_view bytes, std::size_t at) {
  if (bytes.size() - at < 4 + kRecordFixed + 4) return std::nullopt;
  const std::uint32_t n = get32(bytes, at);
  if (n < kRecordFixed || n > kRecordFixed + 2 * std::size_t{protocol::kMaxLayerWords} ||
      (n - kRecordFixed) % 2 != 0 || bytes.size() - at - 4 < std::size_t{n} + 4)
    return std::nullopt;
  const std::string_view body = bytes.substr(at + 4, n);
  const CommitRecord c{get32(body, 0), get32(body, 4), get32(body, 8),
                       static_cast<std::int32_t>(get32(body, 12))};
  if (std::size_t{c.words} * 2 + kRecordFixed != n) return std::nullopt;
  if (get32(bytes, at + 4 + n) != crc_of(body)) return std::nullopt;
  return c;
}

}  // namespace

ScannedJournal scan_journal(std::string_view bytes) {
  ScannedJournal out;
  if (bytes.size() < kJournalHeaderBytes || bytes.substr(0, 4) != std::string_view(kMagic, 4) ||
      get32(bytes, 4) != kFormat || get32(bytes, 20) != crc_of(bytes.substr(0, 20)))
    return out;
  out.header = JournalHeader{(std::uint64_t{get32(bytes, 8)} << 32) | get32(bytes, 12), get32(bytes, 16)};
  std::size_t at = kJournalHeaderBytes;
  out.good_end = at;
  while (at < bytes.size()) {
    const auto c = record_at(bytes, at);
    if (!c) break;
    out.commits.push_back(*c);
    out.payload_at.push_back(at + 4 + kRecordFixed);
    at += 4 + std::size_t{get32(bytes, at)} + 4;
    out.good_end = at;
  }
  // Anything left: a torn tail, unless a valid record of a later layer follows somewhere.
  const std::size_t next_index = out.commits.size();
  for (std::size_t p = at + 1; p + 4 + kRecordFixed + 4 <= bytes.size(); ++p) {
    if (get32(bytes, p + 4) < next_index) continue;  // cheap filter: its index
    if (record_at(bytes, p)) {
      out.damage_at = at;
      out.next_valid_at = p;
      break;
    }
  }
  return out;
}

std::vector<std::uint16_t> journal_payload(std::string_view bytes, std::size_t at, std::uint32_t words) {
  std::vector<std::uint16_t> w(words);
  for (std::size_t i = 0; i < w.size(); ++i)
    w[i] = static_cast<std::uint16_t>((static_cast<unsigned char>(bytes[at + 2 * i]) << 8) |
                                      static_cast<unsigned char>(bytes[at + 2 * i + 1]));
  return w;
}

}  // namespace cloudrp::sim
