#include "drivers/protocol/register_map.h"

#include <gtest/gtest.h>

#include <set>

namespace cloudrp::protocol {
namespace {

TEST(RegisterMap, TheFixedPartIsWhereTheIssueSaysItIs) {
  EXPECT_EQ(reg::magic, 0);
  EXPECT_EQ(reg::version, 1);
  EXPECT_EQ(reg::capabilities, 2);
  EXPECT_EQ(reg::min_thickness_um, 3);
  EXPECT_EQ(reg::max_thickness_um, 5);
  EXPECT_EQ(reg::step_um, 7);
  EXPECT_EQ(reg::envelope_x_um, 9);
  EXPECT_EQ(reg::envelope_z_um, 13);
  EXPECT_EQ(reg::state, 15);
  EXPECT_EQ(reg::layers_completed, 16);
  EXPECT_EQ(reg::error_code, 18);
  EXPECT_EQ(reg::identity_count, 19);
  EXPECT_EQ(kMagic, 0x5250);
  EXPECT_EQ(kVersion, 0x0103);  // 1.1: register 44 added; 1.2: 27..30 no longer the token; 1.3: payload format 2 (scan vectors)
  EXPECT_EQ(static_cast<int>(MachineState::idle), 0);
}

TEST(RegisterMap, PauseCauseIsTheOneRegisterAddedIn1_1) {
  EXPECT_EQ(reg::pause_cause, 44);
  EXPECT_EQ(reg::pause_cause, reg::result_opcode + 1);  // right after the 1.0 block
  EXPECT_EQ(static_cast<int>(PauseCause::none), 0);
  EXPECT_EQ(static_cast<int>(PauseCause::command), 1);
  EXPECT_EQ(static_cast<int>(PauseCause::panel), 2);
  EXPECT_EQ(static_cast<int>(PauseCause::restart), 3);
  EXPECT_EQ(static_cast<int>(PauseCause::fault_cleared), 4);
  EXPECT_FALSE(has_pause_cause(0x0100));
  EXPECT_TRUE(has_pause_cause(0x0101));
  EXPECT_TRUE(has_pause_cause(0x0105));
  EXPECT_TRUE(has_pause_cause(0x0200));
  EXPECT_FALSE(has_pause_cause(0x00FF));
}

TEST(RegisterMap, TheOwnerFingerprintTellsTokensApartWithoutGivingThemAway) {
  EXPECT_EQ(reg::owner_fingerprint, 27);  // where 1.0 and 1.1 showed the token
  EXPECT_EQ(reg::reserved_29, 29);
  EXPECT_FALSE(has_owner_fingerprint(0x0100));
  EXPECT_FALSE(has_owner_fingerprint(0x0101));
  EXPECT_TRUE(has_owner_fingerprint(0x0102));
  EXPECT_TRUE(has_owner_fingerprint(0x0200));
  EXPECT_EQ(owner_fingerprint(0), 0u);  // 0: no job
  // Deterministic, never 0 for a token, and different for nearby tokens.
  std::set<std::uint32_t> seen;
  for (std::uint64_t t = 1; t <= 4096; ++t) {
    const std::uint32_t f = owner_fingerprint(t);
    EXPECT_NE(f, 0u);
    EXPECT_EQ(f, owner_fingerprint(t));
    seen.insert(f);
  }
  EXPECT_EQ(seen.size(), 4096u);
  // Not the token's own bits: neither half of the token shows through.
  const std::uint64_t token = 0x1122334455667788ull;
  EXPECT_NE(owner_fingerprint(token), 0x11223344u);
  EXPECT_NE(owner_fingerprint(token), 0x55667788u);
}

TEST(RegisterMap, TheStoreIdAndJobsBegunAreTheRegistersAddedIn1_2) {
  EXPECT_EQ(reg::store_id, reg::pause_cause + 1);  // right after the 1.1 block
  EXPECT_EQ(reg::jobs_begun, reg::store_id + 4);
  EXPECT_EQ(reg::readable_end, reg::jobs_begun + 2);
  EXPECT_FALSE(has_store_id(0x0101));
  EXPECT_TRUE(has_store_id(0x0102));
}

TEST(RegisterMap, WritesFitModbusLimits) {
  EXPECT_EQ(kChunkHeader + kChunkData, kMaxWriteCount);
  EXPECT_LE(kBeginJobWords, reg::command_max);
  EXPECT_LE(kCommitWords, reg::command_max);
  EXPECT_LE(reg::readable_end, reg::command);  // areas do not overlap
  EXPECT_LE(reg::command + reg::command_max, reg::chunk);
  EXPECT_LE(reg::readable_end - reg::state, kMaxReadCount);  // status in one read
}

TEST(RegisterMap, PacksHighWordFirst) {
  std::uint16_t w[4];
  put_u32(w, 0x12345678u);
  EXPECT_EQ(w[0], 0x1234);
  EXPECT_EQ(w[1], 0x5678);
  EXPECT_EQ(get_u32(w), 0x12345678u);
  put_u64(w, 0x0102030405060708ull);
  EXPECT_EQ(w[0], 0x0102);
  EXPECT_EQ(w[3], 0x0708);
  EXPECT_EQ(get_u64(w), 0x0102030405060708ull);
}

TEST(RegisterMap, EveryCodeHasWords) {
  std::set<std::string_view> seen;
  for (int i = 0; i <= 6; ++i) {
    const auto s = to_string(static_cast<MachineState>(i));
    EXPECT_NE(s, "unknown state");
    EXPECT_TRUE(seen.insert(s).second);
  }
  for (int i = 0; i <= 4; ++i) EXPECT_NE(to_string(static_cast<MachineError>(i)), "unknown machine error");
  for (int i : {0, 1, 2}) EXPECT_TRUE(accepted(static_cast<Result>(i)));
  for (int i = 10; i <= 28; ++i) {
    EXPECT_NE(to_string(static_cast<Result>(i)), "unknown result") << i;
    EXPECT_FALSE(accepted(static_cast<Result>(i)));
  }
}

}  // namespace
}  // namespace cloudrp::protocol
