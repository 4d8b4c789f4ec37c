/* Bare-metal entry on the rv32 target: the RC100 configuration, then the firmware.
 * A calibrated image: -DLENSVP_FW_CALIBRATED='"fw.h"' with the header written by
 * `lensvp calibrate --fw-header fw.h` boots with its k, centre and normalisation. */
#include "lensvp_fw.h"
#ifdef LENSVP_FW_CALIBRATED
#include LENSVP_FW_CALIBRATED
#endif

void lensvp_start(void) {
#ifdef LENSVP_FW_CALIBRATED_CONFIG
  struct lensvp_fw_config c = LENSVP_FW_CALIBRATED_CONFIG;
#else
  struct lensvp_fw_config c;
  lensvp_fw_default_config(&c);
#endif
  lensvp_fw_main(&c);
}
