// Sizes in messages: never rounded up to the next unit (a 1 KiB time step was once "1 MiB").
#include <gtest/gtest.h>

#include <strata/core/byte_size.hpp>
#include <strata/partition/residency.hpp>

namespace strata {
namespace {

TEST(ByteSize, EachSizeInTheLargestUnitThatKeepsItAtLeastOne) {
  EXPECT_EQ(byte_size_text(0), "0 B");
  EXPECT_EQ(byte_size_text(1023), "1023 B");
  EXPECT_EQ(byte_size_text(1024), "1 KiB");
  EXPECT_EQ(byte_size_text(1536), "1.5 KiB");
  EXPECT_EQ(byte_size_text(5u << 19), "2.5 MiB");
  EXPECT_EQ(byte_size_text(std::uint64_t(3) << 30), "3 GiB");
}

TEST(ByteSize, TheResidencyLineGivesOneKiBStepsAsOneKiB) {
  const ResidencyPlan plan = plan_residency(Residency::automatic, 2, 4, 1024, std::uint64_t(2) << 30, 0);
  EXPECT_EQ(plan.note, "residency auto: cache (4 steps of 1 KiB on device 0, budget 2 GiB)");
}

}  // namespace
}  // namespace strata
