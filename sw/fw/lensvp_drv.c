/* Driver of the correction hardware: register accesses through the HAL only. */
#include "lensvp_fw.h"
#include "lensvp_hal.h"
#include "lensvp_regs.h"

static uint32_t rd(uint32_t off) { return hal_read32(LENSVP_REGS_BASE + off); }
static void wr(uint32_t off, uint32_t v) { hal_write32(LENSVP_REGS_BASE + off, v); }

int lensvp_drv_probe(void) { return rd(LENSVP_REG_ID) == LENSVP_ID_VALUE; }

void lensvp_drv_load_lut(const uint16_t table[256]) {
  for (uint32_t i = 0; i < LENSVP_LUT_ENTRIES; ++i)
    hal_write32(LENSVP_LUT_BASE + LENSVP_LUT_STRIDE * i, table[i] & LENSVP_LUT_ENTRY_MASK);
  wr(LENSVP_REG_LUT_CTRL, LENSVP_LUT_CTRL_VALID);
}

void lensvp_drv_write_geometry(const struct lensvp_params *p) {
  wr(LENSVP_REG_CENTRE, ((p->cx2 << LENSVP_CENTRE_CX2_SHIFT) & LENSVP_CENTRE_CX2_MASK) |
                            ((p->cy2 << LENSVP_CENTRE_CY2_SHIFT) & LENSVP_CENTRE_CY2_MASK));
  wr(LENSVP_REG_NORM, p->norm);
  wr(LENSVP_REG_NORM_SHIFT, p->norm_shift & LENSVP_NORM_SHIFT_MASK);
}

void lensvp_drv_write_k(uint32_t k_q16) { wr(LENSVP_REG_K, k_q16); }

void lensvp_drv_enable(unsigned interp, int swap_vsync) {
  wr(LENSVP_REG_CTRL, LENSVP_CTRL_ENABLE | ((interp << LENSVP_CTRL_INTERP_SHIFT) & LENSVP_CTRL_INTERP_MASK) |
                          (swap_vsync ? LENSVP_CTRL_SWAP : 0u));
}

uint32_t lensvp_drv_status(void) { return rd(LENSVP_REG_STATUS); }

uint32_t lensvp_drv_take_irqs(void) {
  const uint32_t pending = rd(LENSVP_REG_IRQ_STATUS);
  if (pending) wr(LENSVP_REG_IRQ_STATUS, pending);
  return pending;
}

int lensvp_drv_pop_key(void) {
  const uint32_t v = rd(LENSVP_REG_KEY);
  return (v & LENSVP_KEY_VALID) ? (int)(v & LENSVP_KEY_CODE_MASK) : -1;
}

void lensvp_drv_set_fw_status(uint32_t v) { wr(LENSVP_REG_FW_STATUS, v); }
