// wire_check names every planned layer that could not reach the machine whole, with the
// figures; a plan the wire and the machine take passes.
#include "machine/wire_check.h"

#include <gtest/gtest.h>

#include "tests/machine/test_stacks.h"

using namespace cloudrp;
using namespace cloudrp::machine;
using cloudrp::machine::testing::circle;
using cloudrp::machine::testing::stack_of;

namespace {
BuildPlan plan_of(const LayerStack& s) {
  BuildPlan p;
  p.layers = s;
  for (std::size_t i = 0; i < s.size(); ++i) p.source.push_back(i);
  return p;
}
std::string all(const std::vector<JobProblem>& ps) {
  std::string s;
  for (const auto& p : ps) s += p.reason + "; " + p.todo + "\n";
  return s;
}
}  // namespace

TEST(LayerList, RunsAreJoinedAndLongListsCut) {
  EXPECT_EQ(layer_list({3}), "3");
  EXPECT_EQ(layer_list({3, 5}), "3 and 5");
  EXPECT_EQ(layer_list({1, 2, 3, 7, 9, 10}), "1..3, 7 and 9..10");
  EXPECT_EQ(layer_list({0, 2, 4, 6, 8, 10, 12, 14}, 3), "0, 2, 4 and 5 more");
}

TEST(WireCheck, AGoodPlanPasses) {
  const LayerStack s = stack_of(std::vector<double>(10, 0.1));
  EXPECT_TRUE(wire_check(plan_of(s), MachineSpec{}, 1000).empty());
}

TEST(WireCheck, EachProblemNamesItsLayers) {
  LayerStack s = stack_of(std::vector<double>(10, 0.1));
  s.layers[1].hatches.push_back({{to_point(0, 0), to_point(1, 1)}, 1});
  s.layers[2].open_polylines.push_back({{to_point(0, 0), to_point(1, 1), to_point(2, 0)}, 1});
  s.layers[3].contours.push_back({{to_point(0, 0), to_point(1, 1)}, 1});
  s.layers[5].contours[0].points = circle(3000, 0, 5, 8);  // beyond ±2147.48 mm
  s.layers[7].contours[0].points = circle(50, 50, 5, 300);  // 7 + 2 + 1200 words
  const auto ps = wire_check(plan_of(s), MachineSpec{}, 1000);
  const std::string t = all(ps);
  EXPECT_NE(t.find("layer 1 of 10 holds hatches"), std::string::npos) << t;
  EXPECT_NE(t.find("layer 2 of 10 holds open polylines"), std::string::npos) << t;
  EXPECT_NE(t.find("layer 3 of 10 holds loops of fewer than 3 vertices (as few as 2)"), std::string::npos) << t;
  EXPECT_NE(t.find("layer 5 of 10 reaches"), std::string::npos) << t;
  EXPECT_NE(t.find("layer 7 of 10 takes more than the machine's 1000 words per layer (largest 1209 words"),
            std::string::npos) << t;
  // Without the machine's limit (before the probe) the size is not judged.
  EXPECT_EQ(all(wire_check(plan_of(s), MachineSpec{}, 0)).find("words per layer"), std::string::npos);
}

TEST(WireCheck, EveryLayersZMustLieInTheEnvelope) {
  MachineSpec m;
  m.envelope_z_mm = 1.0;
  LayerStack s = stack_of(std::vector<double>(12, 0.1), -0.25);  // from -0.25 to 0.95
  auto t = all(wire_check(plan_of(s), m, 0));
  EXPECT_NE(t.find("layers 0..2 of 12 start below the platform (lowest z -0.25"), std::string::npos) << t;
  s = stack_of(std::vector<double>(12, 0.1), 0.0);  // up to 1.2
  t = all(wire_check(plan_of(s), m, 0));
  EXPECT_NE(t.find("layers 10..11 of 12 reach above the machine's build height 1 mm"), std::string::npos) << t;
}
