/* Planted bug: a bring-up of the correction through the shipped driver (sw/fw/lensvp_drv.c)
 * that enables it before the LUT is loaded and LUT_CTRL.VALID set.  The hardware refuses:
 * CTRL.ENABLE stays 0, STATUS.ERR_NO_LUT and IRQ_STATUS.ERROR are set, nothing is ever
 * corrected.  The firmware does not look at STATUS and serves vsyncs for ever (no verdict).
 * Expected: --fail-on-error exits 5; without it, --require-verdict exits 6 at the run's end. */
#include "lensvp_fw.h"
#include "lensvp_hal.h"
#include "lensvp_regs.h"
#include "lensvp_test.h"

#define MIE_MEIE (UINT32_C(1) << 11)

static uint16_t lut[LENSVP_LUT_ENTRIES];
static struct lensvp_params params;
static uint32_t vsyncs;

int main(void) {
  lensvp_params_init(&params, 640, 480, LENSVP_FW_NORM_CORNER);
  lensvp_drv_write_geometry(&params);
  lensvp_drv_write_k(19661); /* 0.3 */
  lensvp_drv_enable(LENSVP_INTERP_CACHE1, 0); /* the bug: the LUT is not valid yet */
  lensvp_lut_build(lut);
  lensvp_drv_load_lut(lut);

  /* Vsyncs wake wfi (mie.MEIE) and are served here, mstatus.MIE off, as lensvp_fw_main does. */
  hal_write32(LENSVP_REGS_BASE + LENSVP_REG_IRQ_MASK, LENSVP_IRQ_VSYNC);
  __asm__ volatile("csrs mie, %0" : : "r"(MIE_MEIE));
  for (;;) {
    hal_wait_for_interrupt();
    if (lensvp_drv_take_irqs() & LENSVP_IRQ_VSYNC) ++vsyncs;
  }
}
