/* lensvp_boot.h - what the loader hands the bare-metal firmware at reset.
 *
 * The image reserves `lensvp_boot_block` (section .boot_block, not cleared by the start-up
 * code).  A loader that wants the firmware to boot with another configuration (the virtual
 * platform does, for the run's --k, --interp, --swap, ... options) writes the configuration
 * and LENSVP_BOOT_MAGIC there before reset; with any other magic the image boots with its own
 * configuration (the defaults, or the one a --fw-header build compiled in).
 */
#ifndef LENSVP_BOOT_H
#define LENSVP_BOOT_H

#include <stdint.h>

#include "lensvp_fw.h"

#define LENSVP_BOOT_MAGIC UINT32_C(0x4C425431) /* "LBT1" */

struct lensvp_boot_block {
  uint32_t magic;
  struct lensvp_fw_config config;
};

/* Where an exception (not an interrupt) stopped the firmware; zero while none happened. */
struct lensvp_trap_record {
  uint32_t mcause, mepc, mtval;
};

#endif /* LENSVP_BOOT_H */
