// The commit journal's bytes: what is written reads back, and a journal cut or damaged
// anywhere in its last record reads back as the records before it — the torn tail a
// power cut leaves is never taken for a commit.
#include "sim/commit_journal.h"

#include <gtest/gtest.h>

#include <numeric>

#include "drivers/protocol/crc32.h"

namespace cloudrp::sim {
namespace {

std::vector<std::uint16_t> words_of(std::size_t n, std::uint16_t seed) {
  std::vector<std::uint16_t> w(n);
  for (std::size_t i = 0; i < n; ++i) w[i] = static_cast<std::uint16_t>(seed * 7919u + i * 104729u);
  return w;
}

struct Journal {
  std::string bytes;
  std::vector<CommitRecord> commits;
  std::vector<std::vector<std::uint16_t>> payloads;
  std::vector<std::size_t> ends;  // byte offset after each record
};

Journal make(std::size_t records) {
  Journal j;
  j.bytes = encode_journal_header({0x1122334455667788ull, 3});
  for (std::size_t i = 0; i < records; ++i) {
    auto w = words_of(7 + 40 * i, static_cast<std::uint16_t>(i));
    const CommitRecord c{static_cast<std::uint32_t>(i), protocol::crc32_words(w),
                         static_cast<std::uint32_t>(w.size()), -1000 + static_cast<std::int32_t>(i)};
    j.bytes += encode_commit_record(c, w);
    j.commits.push_back(c);
    j.payloads.push_back(std::move(w));
    j.ends.push_back(j.bytes.size());
  }
  return j;
}

void expect_prefix(const ScannedJournal& s, const Journal& j, std::size_t n) {
  ASSERT_TRUE(s.header.has_value());
  ASSERT_EQ(s.commits.size(), n);
  EXPECT_EQ(s.good_end, n == 0 ? kJournalHeaderBytes : j.ends[n - 1]);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(s.commits[i].index, j.commits[i].index);
    EXPECT_EQ(s.commits[i].crc, j.commits[i].crc);
    EXPECT_EQ(s.commits[i].words, j.commits[i].words);
    EXPECT_EQ(s.commits[i].z_nm, j.commits[i].z_nm);
    EXPECT_EQ(journal_payload(j.bytes, s.payload_at[i], s.commits[i].words), j.payloads[i]);
  }
}

TEST(CommitJournal, WhatIsWrittenReadsBack) {
  const Journal j = make(5);
  const ScannedJournal s = scan_journal(j.bytes);
  EXPECT_EQ(s.header->job, 0x1122334455667788ull);
  EXPECT_EQ(s.header->run, 3u);
  expect_prefix(s, j, 5);
  EXPECT_EQ(s.good_end, j.bytes.size());
  expect_prefix(scan_journal(make(0).bytes), make(0), 0);
}

TEST(CommitJournal, ACutAnywhereInTheLastRecordLeavesTheRecordsBefore) {
  const Journal j = make(4);
  for (std::size_t cut = j.ends[2]; cut < j.ends[3]; ++cut) {
    SCOPED_TRACE(cut);
    expect_prefix(scan_journal(std::string_view(j.bytes).substr(0, cut)), j, 3);
  }
}

TEST(CommitJournal, ADamagedByteInTheLastRecordLeavesTheRecordsBefore) {
  const Journal j = make(3);
  for (std::size_t at = j.ends[1]; at < j.ends[2]; ++at) {
    SCOPED_TRACE(at);
    std::string b = j.bytes;
    b[at] = static_cast<char>(b[at] ^ 0x10);
    expect_prefix(scan_journal(b), j, 2);
  }
}

TEST(CommitJournal, ZerosAfterTheLastRecordAreATornTail) {
  const Journal j = make(2);
  const ScannedJournal s = scan_journal(j.bytes + std::string(100, '\0'));
  expect_prefix(s, j, 2);
}

TEST(CommitJournal, AnythingButAValidHeaderIsNoJournal) {
  const Journal j = make(1);
  for (std::size_t at = 0; at < kJournalHeaderBytes; ++at) {
    std::string b = j.bytes;
    b[at] = static_cast<char>(b[at] ^ 0x01);
    EXPECT_FALSE(scan_journal(b).header.has_value()) << at;
  }
  EXPECT_FALSE(scan_journal(std::string_view(j.bytes).substr(0, kJournalHeaderBytes - 1)).header);
  EXPECT_FALSE(scan_journal("").header);
}

TEST(CommitJournal, ARecordMustCarryItsWordCount) {
  const auto w = words_of(3, 1);
  EXPECT_THROW(encode_commit_record({0, 0, 4, 0}, w), std::invalid_argument);
}

TEST(CommitJournal, ADamagedByteInAMiddleRecordIsDamageNotATornTail) {
  // Acknowledged commits follow the damaged record: it must not pass for a torn tail.
  const Journal j = make(4);
  for (std::size_t at = j.ends[0]; at < j.ends[1]; ++at) {
    SCOPED_TRACE(at);
    std::string b = j.bytes;
    b[at] = static_cast<char>(b[at] ^ 0x10);
    const ScannedJournal s = scan_journal(b);
    expect_prefix(s, j, 1);
    ASSERT_TRUE(s.damage_at.has_value());
    EXPECT_EQ(*s.damage_at, j.ends[0]);
    EXPECT_EQ(s.next_valid_at, j.ends[1]);
  }
  // A torn tail is not damage: a cut, a damaged last record, zeros after the last one.
  EXPECT_FALSE(scan_journal(std::string_view(j.bytes).substr(0, j.ends[3] - 5)).damage_at);
  EXPECT_FALSE(scan_journal(j.bytes + std::string(100, '\0')).damage_at);
  EXPECT_FALSE(scan_journal(j.bytes).damage_at);
}

}  // namespace
}  // namespace cloudrp::sim
