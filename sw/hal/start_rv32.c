/* Bare-metal entry on the rv32 target: the RC100 configuration, then the firmware.
 * A calibrated image: -DLENSVP_FW_CALIBRATED='"fw.h"' with the header written by
 * `lensvp calibrate --fw-header fw.h` boots with its k, centre and normalisation. */
#include "lensvp_fw.h"
#ifdef LENSVP_FW_CALIBRATED
#include LENSVP_FW_CALIBRATED
#ifndef LENSVP_FW_CALIBRATED_APPLY
#error "LENSVP_FW_CALIBRATED names a header without LENSVP_FW_CALIBRATED_APPLY (write it with lensvp calibrate --fw-header)"
#endif
#endif

void lensvp_start(void) {
  struct lensvp_fw_config c;
  lensvp_fw_default_config(&c);
#ifdef LENSVP_FW_CALIBRATED
  LENSVP_FW_CALIBRATED_APPLY(&c);  /* k, centre, size, normalisation; the rest stay the defaults */
#endif
  lensvp_fw_main(&c);
}
