// Block counts by the rule ceil(D/d) * ceil(W/w), fewest blocks wins, first aspect on ties.
#include <gtest/gtest.h>

#include <stdexcept>

#include "block_ram/bram_geometry.h"

namespace lensvp::models {
namespace {

TEST(BramGeometry, DevicesAsInTheDataSheets) {
  const BramDevice s2 = spartan2_xc2s200();
  EXPECT_EQ(s2.blocks, 14);
  EXPECT_EQ(s2.block_bits, 4096);
  ASSERT_EQ(s2.aspects.size(), 5u);
  for (const Aspect& a : s2.aspects) EXPECT_EQ(a.depth * a.width, 4096);
  const BramDevice v2 = virtex2_xc2v1000();
  EXPECT_EQ(v2.blocks, 40);
  EXPECT_EQ(v2.block_bits, 18 * 1024);
  ASSERT_EQ(v2.aspects.size(), 6u);
  EXPECT_EQ(v2.aspects.front().depth, 16384);
  EXPECT_EQ(v2.aspects.back().width, 36);
}

TEST(BramGeometry, Spartan2MagnificationLutIsOneBlock) {
  const BramFootprint f = blocks_for(spartan2_xc2s200(), 256, 16);
  EXPECT_EQ(f.blocks, 1);
  EXPECT_EQ(f.aspect.depth, 256);
  EXPECT_EQ(f.aspect.width, 16);
}

TEST(BramGeometry, Spartan2LineBuffers) {
  const BramDevice s2 = spartan2_xc2s200();
  // 640x9: 1024x4 -> 1*3 = 3, ties with 256x16 -> 3*1; the first (1024x4) wins.
  BramFootprint f = blocks_for(s2, 640, 9);
  EXPECT_EQ(f.blocks, 3);
  EXPECT_EQ(f.aspect.depth, 1024);
  EXPECT_EQ(f.aspect.width, 4);
  // 640x25: 256x16 -> 3*2 = 6 beats 1024x4 -> 7 and 512x8 -> 8.
  f = blocks_for(s2, 640, 25);
  EXPECT_EQ(f.blocks, 6);
  EXPECT_EQ(f.aspect.depth, 256);
  // 640x18: 1024x4 -> 5 beats 512x8 -> 6 and 256x16 -> 6.
  f = blocks_for(s2, 640, 18);
  EXPECT_EQ(f.blocks, 5);
  EXPECT_EQ(f.aspect.depth, 1024);
  // 640x8 (an 8-bit grey line): 1024x4 -> 1*2 = 2 ties 512x8 -> 2*1; 1024x4 is first.
  f = blocks_for(s2, 640, 8);
  EXPECT_EQ(f.blocks, 2);
  EXPECT_EQ(f.aspect.width, 4);
  // A full block in its narrowest aspect.
  EXPECT_EQ(blocks_for(s2, 4096, 1).blocks, 1);
  EXPECT_EQ(blocks_for(s2, 4097, 1).blocks, 2);
  // One word still takes a whole block.
  EXPECT_EQ(blocks_for(s2, 1, 1).blocks, 1);
}

TEST(BramGeometry, Virtex2Memories) {
  const BramDevice v2 = virtex2_xc2v1000();
  // 1024x16 fits one 1024x18 block.
  BramFootprint f = blocks_for(v2, 1024, 16);
  EXPECT_EQ(f.blocks, 1);
  EXPECT_EQ(f.aspect.width, 18);
  // 1280x16: 2048x9 -> 1*2 = 2 ties 1024x18 -> 2*1 = 2; 2048x9 is first.
  f = blocks_for(v2, 1280, 16);
  EXPECT_EQ(f.blocks, 2);
  EXPECT_EQ(f.aspect.depth, 2048);
  EXPECT_EQ(f.aspect.width, 9);
  // 512x36 and 16384x1 are one block each.
  EXPECT_EQ(blocks_for(v2, 512, 36).blocks, 1);
  EXPECT_EQ(blocks_for(v2, 16384, 1).blocks, 1);
  // 256x32: 512x36 -> 1.
  EXPECT_EQ(blocks_for(v2, 256, 32).blocks, 1);
}

TEST(BramGeometry, Virtex2PaperLineBuffer) {
  const BramDevice v2 = virtex2_xc2v1000();
  // 31 separate lines of 1280x16: 31 * 2 = 62 blocks, more than the device has.
  EXPECT_EQ(blocks_for_lines(v2, 31, 1280, 16), 62);
  EXPECT_GT(blocks_for_lines(v2, 31, 1280, 16), v2.blocks);
  // As one memory of 31*1280 = 39680 words: 1024x18 -> 39*1 = 39 beats 2048x9 -> 20*2 = 40.
  const BramFootprint f = blocks_for(v2, 31 * 1280, 16);
  EXPECT_EQ(f.blocks, 39);
  EXPECT_EQ(f.aspect.depth, 1024);
  // blocks_for_lines is lines * blocks_for.
  EXPECT_EQ(blocks_for_lines(spartan2_xc2s200(), 3, 640, 9), 9);
}

TEST(BramGeometry, ASmallDualPortMemoryGoesInDistributedRamUpToTheDevicesLutRamPrimitive) {
  // Spartan-II: RAM16X1D only, a slice a bit.  A 16 x 24 FIFO: 24 slices, no block.
  const BramDevice s2 = spartan2_xc2s200(), v2 = virtex2_xc2v1000();
  const BramFootprint small = dual_port_footprint(s2, 16, 24);
  EXPECT_EQ(small.blocks, 0);
  EXPECT_EQ(small.lut_ram_slices, 24);
  EXPECT_EQ(small.aspect.depth, 16) << "RAM16X1D";
  const BramFootprint deeper = dual_port_footprint(s2, 17, 24);
  EXPECT_EQ(deeper.lut_ram_slices, 0) << "past 16 words: block RAM";
  EXPECT_EQ(deeper.blocks, blocks_for(s2, 17, 24).blocks);
  // Virtex-II: up to RAM64X1D (4 slices a bit); 33..64 words take the 64-deep primitive.
  EXPECT_EQ(dual_port_footprint(v2, 32, 24).lut_ram_slices, 48);
  EXPECT_EQ(dual_port_footprint(v2, 40, 24).lut_ram_slices, 96);
  EXPECT_EQ(dual_port_footprint(v2, 64, 24).blocks, 0);
  EXPECT_EQ(dual_port_footprint(v2, 65, 24).blocks, blocks_for(v2, 65, 24).blocks);
  EXPECT_GT(dual_port_footprint(v2, 65, 24).blocks, 0);
}

TEST(BramGeometry, RejectsNonPositiveSizes) {
  const BramDevice s2 = spartan2_xc2s200();
  EXPECT_THROW(blocks_for(s2, 0, 8), std::invalid_argument);
  EXPECT_THROW(blocks_for(s2, 16, 0), std::invalid_argument);
  EXPECT_THROW(blocks_for(s2, -1, 8), std::invalid_argument);
  EXPECT_THROW(blocks_for_lines(s2, 0, 640, 8), std::invalid_argument);
  EXPECT_THROW(blocks_for_lines(s2, 2, 640, -8), std::invalid_argument);
}

}  // namespace
}  // namespace lensvp::models
