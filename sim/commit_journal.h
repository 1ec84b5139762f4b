// commit_journal.h — the bytes of a job's commit journal: one record per committed
// layer, holding the commit and its payload together (machine_store.h keeps the file).
//
// All integers big-endian, like the wire:
//   header  "CRPJ", u32 version (1), u64 job id, u32 run, u32 CRC-32 of those 20 bytes
//   record  u32 n (= 16 + 2·words), then n bytes: u32 index, u32 payload CRC, u32 words,
//           i32 z_nm, words × u16 payload; then u32 CRC-32 of the n bytes
// A record is valid when all its bytes are there, n agrees with its word count (at most
// protocol::kMaxLayerWords) and its CRC matches. scan_journal() reads records until the
// first invalid one. If no valid record follows it anywhere in the rest of the bytes, the
// rest is a torn tail (a write cut short by a power cut, or zeros after it: never
// acknowledged, since the acknowledgement waits for the sync). If a valid record does
// follow (one of a later index), the invalid one is damage in the middle: the records
// after it were acknowledged, and scan_journal reports damage_at instead of a tail.
// Pure functions on bytes; O(size).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace cloudrp::sim {

struct CommitRecord {
  std::uint32_t index = 0;
  std::uint32_t crc = 0;    // CRC-32 of the payload words (the protocol's)
  std::uint32_t words = 0;  // payload length
  std::int32_t z_nm = 0;    // the layer's z_top
};

struct JournalHeader {
  std::uint64_t job = 0;
  std::uint32_t run = 0;
};

inline constexpr std::size_t kJournalHeaderBytes = 24;

std::string encode_journal_header(const JournalHeader& h);
// Throws std::invalid_argument if payload.size() != c.words.
std::string encode_commit_record(const CommitRecord& c, std::span<const std::uint16_t> payload);

struct ScannedJournal {
  std::optional<JournalHeader> header;     // nullopt: the bytes do not start with a valid header
  std::vector<CommitRecord> commits;       // the valid records, in file order
  std::vector<std::size_t> payload_at;     // byte offset of each record's payload
  std::size_t good_end = 0;                // end of the last valid record (or of the header)
  // Set when an invalid record at this offset is followed by valid ones: not a torn tail.
  std::optional<std::size_t> damage_at;
  std::size_t next_valid_at = 0;           // then: where the next valid record starts
};

ScannedJournal scan_journal(std::string_view bytes);

// The payload of a scanned record: `words` u16 at byte offset `at`.
std::vector<std::uint16_t> journal_payload(std::string_view bytes, std::size_t at, std::uint32_t words);

}  // namespace cloudrp::sim
