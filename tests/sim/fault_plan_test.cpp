#include "sim/fault_plan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace cloudrp::sim {
namespace {

using ::testing::HasSubstr;

TEST(FaultPlan, ParsesEveryOption) {
  const FaultPlan p = parse_fault_plan({"drop-after=3:250", "busy-every=4", "error-at=5:2",
                                        "corrupt-every=7", "stall-ms=900@12", "power-loss-at=9"});
  EXPECT_EQ(p.drop_after, 3u);
  EXPECT_EQ(p.drop_ms, 250);
  EXPECT_EQ(p.busy_every, 4u);
  EXPECT_EQ(p.error_at, 5);
  EXPECT_EQ(p.error_code, 2);
  EXPECT_EQ(p.corrupt_every, 7u);
  EXPECT_EQ(p.stall_ms, 900);
  EXPECT_EQ(p.stall_at, 12u);
  EXPECT_EQ(p.power_loss_at, 9);
  EXPECT_TRUE(p.any());
  EXPECT_EQ(parse_fault_plan({p.describe().substr(0, p.describe().find(' '))}).drop_after, 3u);
  const FaultPlan d = parse_fault_plan({"drop-after=1", "error-at=0", "stall-ms=5"});
  EXPECT_EQ(d.drop_ms, 1000);
  EXPECT_EQ(d.error_code, 1);
  EXPECT_EQ(d.stall_at, 0u);
  EXPECT_FALSE(parse_fault_plan({}).any());
}

TEST(FaultPlan, PowerCutAtAPointOrCounting) {
  const FaultPlan at = parse_fault_plan({"power-cut=17"});
  EXPECT_EQ(at.power_cut_at, 17u);
  EXPECT_FALSE(at.power_cut_count);
  EXPECT_TRUE(at.any());
  EXPECT_EQ(at.describe(), "power-cut=17");
  const FaultPlan count = parse_fault_plan({"power-cut=count"});
  EXPECT_EQ(count.power_cut_at, 0u);
  EXPECT_TRUE(count.power_cut_count);
  EXPECT_EQ(count.describe(), "power-cut=count");
  for (const char* bad : {"power-cut=0", "power-cut=", "power-cut=many", "power-cut=-3"})
    EXPECT_THROW(parse_fault_plan({bad}), std::invalid_argument) << bad;
}

TEST(FaultPlan, RejectsBadOptionsNamingThem) {
  for (const char* bad : {"drop", "drop-after=", "drop-after=0", "busy-every=x", "error-at=-1",
                          "error-at=2:0", "corrupt-every=1.5", "stall-ms=0", "stall-ms=5@",
                          "power-loss-at=0", "explode=1"}) {
    try {
      parse_fault_plan({bad});
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr(bad));
    }
  }
}

TEST(FaultInjector, CountsRequestsRepliesAndCommits) {
  FaultPlan p;
  p.busy_every = 3;
  p.corrupt_every = 2;
  p.drop_after = 2;
  FaultInjector f(p);
  std::vector<bool> busy;
  for (int i = 0; i < 6; ++i) busy.push_back(f.on_request());
  EXPECT_EQ(busy, (std::vector<bool>{false, false, true, false, false, true}));
  EXPECT_FALSE(f.corrupt_reply());
  EXPECT_TRUE(f.corrupt_reply());
  f.on_commit();
  EXPECT_FALSE(f.take_drop());
  f.on_commit();
  EXPECT_TRUE(f.take_drop());
  EXPECT_FALSE(f.take_drop());  // once
  EXPECT_EQ(f.tally(), "busy=2 corrupt=1 stall=0 drop=1");
}

}  // namespace
}  // namespace cloudrp::sim
