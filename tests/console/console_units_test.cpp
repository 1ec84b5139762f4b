// The console's pieces on their own: the state rules, the ETA, the upload store's names,
// the event feed.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "console/build_eta.h"
#include "console/event_hub.h"
#include "console/job_state.h"
#include "console/upload_store.h"
#include "tests/support/temp_dir.h"

namespace cloudrp::console {
namespace {

TEST(JobStateRules, FollowSendsRules) {
  EXPECT_TRUE(allowed(Command::start, JobState::ready));
  EXPECT_FALSE(allowed(Command::start, JobState::queued));
  EXPECT_FALSE(allowed(Command::start, JobState::completed));
  EXPECT_TRUE(allowed(Command::pause, JobState::building));
  EXPECT_FALSE(allowed(Command::pause, JobState::paused));
  EXPECT_TRUE(allowed(Command::resume, JobState::paused));
  EXPECT_FALSE(allowed(Command::resume, JobState::building));
  for (JobState s : {JobState::completed, JobState::aborted, JobState::refused})
    for (Command c : {Command::start, Command::pause, Command::resume, Command::cancel, Command::dequeue})
      EXPECT_FALSE(allowed(c, s)) << to_string(c) << " " << to_string(s);
  for (const char* s : {"slicing", "ready", "queued", "building", "paused", "completed", "aborted", "failed", "refused"})
    EXPECT_STREQ(to_string(*parse_job_state(s)), s);
}

TEST(BuildEta, IsThePlansUntilALayerIsMeasuredThenScaledByTheMeasuredRatio) {
  using C = BuildEta::Clock;
  BuildEta e({10, 10, 20, 20});
  EXPECT_DOUBLE_EQ(e.eta(0).remaining_s, 60);
  EXPECT_FALSE(e.eta(0).measured);
  const C::time_point t0{};
  e.observe(0, t0);
  EXPECT_FALSE(e.eta(0).measured);
  e.observe(1, t0 + std::chrono::seconds(5));   // layer 0: 5 s measured against 10 planned
  const Eta a = e.eta(1);
  EXPECT_TRUE(a.measured);
  EXPECT_DOUBLE_EQ(a.factor, 0.5);
  EXPECT_DOUBLE_EQ(a.remaining_s, 25);            // 0.5 × (10 + 20 + 20)
  e.restart();                                    // a pause: its time is not a layer's
  e.observe(1, t0 + std::chrono::seconds(500));
  e.observe(2, t0 + std::chrono::seconds(505));   // layer 1: 5 s against 10
  EXPECT_DOUBLE_EQ(e.eta(2).factor, 0.5);
  EXPECT_DOUBLE_EQ(e.eta(2).remaining_s, 20);
  EXPECT_EQ(e.eta(2).layers_measured, 2u);
  EXPECT_DOUBLE_EQ(e.eta(4).remaining_s, 0);
}

TEST(UploadStore, NamesByContentAndAcceptsOnlyItsOwnNames) {
  test::TempDir dir("console-uploads");
  UploadStore u(dir.path / "uploads");
  const std::string a = u.put("hello", "cli");
  EXPECT_EQ(u.put("hello", "cli"), a);
  EXPECT_NE(u.put("hellp", "cli"), a);
  EXPECT_EQ(u.read(a), "hello");
  EXPECT_THROW(u.path("../console.sqlite"), std::invalid_argument);
  EXPECT_THROW(u.path("0123456789abcdef-5.sh"), std::invalid_argument);
  EXPECT_THROW(u.put("x", "sh"), std::invalid_argument);
  EXPECT_EQ(upload_kind("Part.CLI"), "cli");
  EXPECT_EQ(upload_kind("scan.ply"), "ply");
  EXPECT_EQ(upload_kind("../../etc/passwd"), std::nullopt);
  EXPECT_EQ(upload_kind("noext"), std::nullopt);
}

TEST(EventHub, AReaderGetsEveryEventAfterTheLastItSawAndIsWokenByClose) {
  EventHub h;
  EXPECT_EQ(h.publish({{"type", "a"}}), 1u);
  EXPECT_EQ(h.publish({{"type", "b"}}), 2u);
  const auto b = h.wait_after(1, std::chrono::milliseconds(0));
  ASSERT_EQ(b.events.size(), 1u);
  EXPECT_EQ(b.events[0].first, 2u);
  EXPECT_NE(b.events[0].second.find("\"b\""), std::string::npos);
  std::thread t([&] { h.close(); });
  const auto c = h.wait_after(2, std::chrono::seconds(60));
  t.join();
  EXPECT_TRUE(c.closed);
}

}  // namespace
}  // namespace cloudrp::console
