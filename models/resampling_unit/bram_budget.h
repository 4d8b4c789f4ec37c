// Block RAMs of a resampling unit (Přibyl & Zemčík 2010, Table 2): the line buffer, the two
// displacement units' coefficient memories (rectangles x 41 bits: D0, DC0, DR, DDC) and the
// two FIR banks (phases x taps x 16 bits).  One costing for the board and for `lensvp mesh`.
#pragma once

#include "block_ram/bram_geometry.h"
#include "line_buffer/line_buffer.h"

namespace lensvp::models {

struct BramBudget {
  int line_buffer = 0, mesh = 0, fir_bank = 0;
  int total() const { return line_buffer + mesh + fir_bank; }
};
BramBudget bram_budget(const BramDevice& dev, const LineBufferGeometry& buffer, int mesh_rects, int phases);
// The paper's configuration (Table 2: 256x1024 grey, 31 lines, 64-px squares, 7 taps x 16 phases):
// 14 + 4 + 2 = 20 blocks of the XC2V1000's 40.
BramBudget paper_bram_budget(const BramDevice& dev);

}  // namespace lensvp::models
