// Block-RAM geometry of an FPGA family: how many physical blocks a memory of D words x W bits
// takes.  Plain C++ (no SystemC) so the resource budget can be computed anywhere (CLI, tests).
#pragma once

#include <string>
#include <vector>

namespace lensvp::models {

// One configuration of a block's data port: depth words of width bits.
struct Aspect {
  int depth;
  int width;
};

struct BramDevice {
  std::string name;
  int blocks;      // block RAMs on the device
  int block_bits;  // data bits per block (parity bits count on Virtex-II: 18 Kbit)
  std::vector<Aspect> aspects;  // in the vendor's order: deep/narrow first
  int multipliers = 0;  // hard 18x18 multipliers beside the block RAMs (Virtex-II MULT18X18; Spartan-II none)
  // Distributed (LUT) RAM: the deepest dual-port primitive (Spartan-II RAM16X1D; Virtex-II up to
  // RAM64X1D), 16 words a slice for each bit, and the device's slices.
  int lut_ram_depth = 0;
  int slices = 0;
};

// RC100's FPGA: 14 blocks of 4 Kbit (Spartan-II has no x32 aspect).
BramDevice spartan2_xc2s200();
// The 2010 paper's FPGA: 40 blocks of 18 Kbit (x9/x18/x36 use the parity bits).
BramDevice virtex2_xc2v1000();

struct BramFootprint {
  int blocks;     // physical blocks used
  Aspect aspect;  // the aspect every block is configured as
  int lut_ram_slices = 0;  // > 0: in distributed RAM instead (blocks 0): the slices it takes
};

// A D x W memory in aspect d x w takes ceil(D/d) * ceil(W/w) blocks (blocks side by side
// for width, stacked for depth).  The aspect needing fewest blocks wins; ties go to the
// first aspect in the device's list.  Throws std::invalid_argument for non-positive sizes.
BramFootprint blocks_for(const BramDevice& dev, int depth_words, int width_bits);

// A small dual-port memory (a FIFO between two clock domains): in distributed RAM when it is no
// deeper than the device's dual-port LUT-RAM primitive — one primitive a bit, no read
// multiplexer, depth/16 slices a bit rounded up to the primitive (16, 32, 64 words) — else in
// block RAM as blocks_for.  A block RAM holds 4 or 18 Kbit whatever is used of it; a 16 x 24
// FIFO in LUT RAM is 24 slices (1 % of the XC2S200's), in blocks 2 of its 14.
BramFootprint dual_port_footprint(const BramDevice& dev, int depth_words, int width_bits);

// A line buffer of `lines` separate memories of words_per_line x width_bits (one per line,
// so that every line can be read in the same clock): lines * blocks_for(...).blocks.
int blocks_for_lines(const BramDevice& dev, int lines, int words_per_line, int width_bits);

}  // namespace lensvp::models
