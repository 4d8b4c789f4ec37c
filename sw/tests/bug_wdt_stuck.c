/* Planted bug: the firmware arms its watchdog, then waits for the correction unit to report
 * RUNNING - but never enabled it, so the poll never ends and nothing kicks the watchdog.
 * Expected: exit 8, "watchdog expired ... at pc ... (wait_running+...)". */
#include "lensvp_board.h"
#include "lensvp_hal.h"
#include "lensvp_test.h"

__attribute__((noinline)) static void wait_running(void) {
  while (!(hal_read32(LENSVP_REGS_BASE + LENSVP_REG_STATUS) & LENSVP_STATUS_RUNNING)) {
  }
}

int main(void) {
  hal_write32(LENSVP_WDT_BASE + LENSVP_WDT_TIMEOUT, 5000); /* 5 ms */
  hal_write32(LENSVP_WDT_BASE + LENSVP_WDT_CTRL, LENSVP_WDT_CTRL_EN);
  wait_running();
  hal_write32(LENSVP_WDT_BASE + LENSVP_WDT_KICK, LENSVP_WDT_KICK_KEY);
  return 0;
}
