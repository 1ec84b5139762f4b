// core/units.h: the conversions round to the nearest whole unit and back exactly; one
// same-height tolerance; on_step in mm and in nm.
#include "core/units.h"

#include <gtest/gtest.h>

namespace cloudrp::units {
namespace {

TEST(Units, MillimetresToNanometresRoundToTheNearest) {
  EXPECT_EQ(mm_to_nm(1.0), 1000000);
  EXPECT_EQ(mm_to_nm(0.0000004), 0);
  EXPECT_EQ(mm_to_nm(0.0000006), 1);
  EXPECT_EQ(mm_to_nm(-2.5e-6), -3);  // halves away from zero
  EXPECT_EQ(mm_to_nm(0.1 + 0.2), 300000);  // 0.30000000000000004 mm
  EXPECT_DOUBLE_EQ(nm_to_mm(1234567.0), 1.234567);
  EXPECT_EQ(mm_to_um(0.0205), 21);
}

TEST(Units, TwoHeightsWithinANanometreAreOne) {
  EXPECT_TRUE(same_height(1.0, 1.0 + 0.9e-6));
  EXPECT_FALSE(same_height(1.0, 1.0 + 1.1e-6));
}

TEST(Units, OnStepInMillimetresAndInNanometres) {
  EXPECT_TRUE(on_step(0.3, 0.1));            // 3 steps, whatever 0.3 / 0.1 rounds to
  EXPECT_TRUE(on_step(0.3000005, 0.1));      // within 1 nm
  EXPECT_FALSE(on_step(0.302, 0.1));
  EXPECT_TRUE(on_step(0.07, 0.01, 0.02));    // from the machine's minimum
  EXPECT_FALSE(on_step(0.075, 0.01, 0.02));
  // In nm with the wire's 10 nm allowance (the simulator's check).
  EXPECT_TRUE(on_step(70008.0, 10000.0, 20000.0, 10.0));
  EXPECT_FALSE(on_step(70011.0, 10000.0, 20000.0, 10.0));
  EXPECT_TRUE(on_step(19995.0, 10000.0, 20000.0, 10.0));  // just under the origin
}

}  // namespace
}  // namespace cloudrp::units
