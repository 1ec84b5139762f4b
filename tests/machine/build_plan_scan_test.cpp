// build_plan and wire_check for a laser machine (MachineSpec::scan; issue 13 items 4, 6):
// with scan.in_send the planned layers get their vectors and an exposure each; a layer's
// time is the recoat time plus its scan time (vectors at their speeds, jumps), the
// uniform alternative is scanned the same way at its own thickness, with the same E, and
// the saving compares the two; hatches pass wire_check only for a machine that takes
// vectors.
#include <gtest/gtest.h>

#include "machine/build_plan.h"
#include "machine/resample_uniform.h"
#include "machine/wire_check.h"
#include "slicer/vectors/scan_layers.h"
#include "tests/machine/test_stacks.h"

using namespace cloudrp;
using namespace cloudrp::machine;
using cloudrp::machine::testing::stack_of;

namespace {

MachineSpec laser() {
  MachineSpec m;
  m.variable_thickness = true;
  m.min_thickness_mm = 0.02;
  m.max_thickness_mm = 0.2;
  m.layer_time_s = 9.0;
  m.timing_assumed = false;
  m.scan = ScanSettings{};
  m.scan_in_send = true;
  m.takes_vectors = true;
  return m;
}

}  // namespace

TEST(BuildPlanScan, LayerTimeIsRecoatPlusScanAndUniformHoldsTheSameEnergy) {
  const LayerStack job = stack_of({0.02, 0.04, 0.08, 0.16, 0.04});
  const MachineSpec m = laser();
  const BuildPlan p = build_plan(job, m);
  ASSERT_EQ(p.layers.size(), job.size());
  ASSERT_EQ(p.exposure.size(), job.size());
  EXPECT_TRUE(p.vectors_made);
  const ScanJob expect = scan_layers(job, *m.scan);
  double scan = 0.0;
  for (std::size_t i = 0; i < job.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_FALSE(p.layers.layers[i].hatches.empty());
    EXPECT_NEAR(p.layer_time_s[i], 9.0 + expect.layers[i].scan_s, 1e-9);
    EXPECT_NEAR(p.exposure[i].hatch_speed_mm_s, 1000.0 * 0.04 / job.thickness(i), 1e-6);
    const double e = p.exposure[i].hatch_power_w /
                     (p.exposure[i].hatch_speed_mm_s * p.exposure[i].hatch_spacing_mm * job.thickness(i));
    EXPECT_NEAR(e, 50.0, 1e-9);
    scan += expect.layers[i].scan_s;
  }
  EXPECT_NEAR(p.scan_time_s, scan, 1e-9);
  EXPECT_TRUE(p.unreached.empty());
  // Uniform 0.02 mm layers (the machine's minimum), scanned at their thickness: each at
  // 2000 mm/s, so E is the reference on both sides.
  const UniformStack u = resample_uniform(job, 0.02);
  const ScanJob uj = scan_layers(u.stack, *m.scan);
  double ut = 0.0;
  for (const ScanLayerInfo& in : uj.layers) {
    EXPECT_NEAR(in.hatch.energy_j_mm3, 50.0, 1e-9);
    ut += 9.0 + in.scan_s;
  }
  EXPECT_EQ(p.uniform_layers, u.stack.size());
  EXPECT_NEAR(p.uniform_time_s, ut, 1e-6);
  EXPECT_NEAR(p.saving(), 1.0 - p.variable_time_s / ut, 1e-12);
  EXPECT_GT(p.saving(), 0.0);
}

TEST(BuildPlanScan, HatchesPassTheWireCheckOnlyToAMachineThatTakesThem) {
  MachineSpec m = laser();
  const BuildPlan p = build_plan(stack_of({0.04, 0.04}), m);
  EXPECT_TRUE(wire_check(p, m, 0).empty());
  m.takes_vectors = false;
  const auto problems = wire_check(p, m, 0);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].reason.find("does not take"), std::string::npos) << problems[0].reason;
}

TEST(BuildPlanScan, WithoutInSendTheJobsOwnVectorsKeepTheirGeometry) {
  MachineSpec m = laser();
  m.scan_in_send = false;
  const ScanJob made = scan_layers(stack_of({0.04, 0.08}), *m.scan);
  const BuildPlan p = build_plan(made.stack, m);
  EXPECT_FALSE(p.vectors_made);
  ASSERT_EQ(p.exposure.size(), 2u);
  EXPECT_EQ(p.layers.layers[1].hatches[0].ends, made.stack.layers[1].hatches[0].ends);
  EXPECT_NEAR(p.exposure[1].hatch_speed_mm_s, 500.0, 1e-9);
}
