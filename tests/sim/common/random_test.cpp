// The simulator's randomness, pinned bit for bit: the first values of a few streams. Every
// golden match hash rests on these; when one of them moves, this test says that the generator
// (or the maths library under normal()) drifted, rather than leaving a changed hash to explain.
#include "sim/common/random.h"

#include <gtest/gtest.h>

namespace huddle::sim {
namespace {

TEST(RandomTest, IsSplitMix64BitForBit) {
  Random random(42);  // SplitMix64 from state 42
  EXPECT_EQ(random.next_u64(), 0xbdd732262feb6e95ULL);
  EXPECT_EQ(random.next_u64(), 0x28efe333b266f103ULL);
  EXPECT_EQ(random.next_u64(), 0x47526757130f9f52ULL);
}

TEST(RandomTest, AStreamDependsOnlyOnSeedPurposeAndIndex) {
  Random camera = Random::stream(7, "camera", 3);
  EXPECT_EQ(camera.next_u64(), 0xe9933eaa8bc16d7bULL);
  EXPECT_EQ(camera.next_u64(), 0xe03a3d2ca11f054bULL);
  EXPECT_NE(Random::stream(7, "camera", 4).next_u64(), 0xe9933eaa8bc16d7bULL);
  EXPECT_NE(Random::stream(7, "radio", 3).next_u64(), 0xe9933eaa8bc16d7bULL);
}

TEST(RandomTest, TheDistributionsFirstValuesArePinned) {
  Random random(1);
  EXPECT_EQ(random.uniform(), 0x1.22145bd91204bp-1);
  EXPECT_EQ(random.uniform(2.0, 5.0), 0x1.0f30aa390c2b3p+2);
  EXPECT_EQ(random.below(1000), 590u);
  EXPECT_TRUE(random.chance(0.5));
  EXPECT_EQ(random.normal(1.0, 2.0), 0x1.34c8565401edfp+0);
  const Random::NormalPair pair = random.normal_pair();
  EXPECT_EQ(pair.first, 0x1.0e36d0885401cp+0);
  EXPECT_EQ(pair.second, 0x1.084a1385b3a28p-4);
}

}  // namespace
}  // namespace huddle::sim
