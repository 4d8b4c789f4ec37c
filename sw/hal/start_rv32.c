/* Bare-metal entry on the rv32 target: the RC100 configuration, then the firmware. */
#include "lensvp_fw.h"

void lensvp_start(void) {
  struct lensvp_fw_config c;
  lensvp_fw_default_config(&c);
  lensvp_fw_main(&c);
}
