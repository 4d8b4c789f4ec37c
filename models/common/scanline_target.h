// What every scanline target (the interpolator's coordinate input, the output FIFO, the VGA
// DAC, the 720p sink) answers before it looks at a line: a scanline is one write of a whole
// line — a read is a command error, byte enables a byte-enable error, a streaming width other
// than the data length a burst error.  An ignore command is no access: OK, nothing done.
// Returns true when the target goes on with the write.
#pragma once

#include <tlm>

namespace lensvp::models {

inline bool accept_scanline_write(tlm::tlm_generic_payload& gp) {
  if (gp.is_read()) {
    gp.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
    return false;
  }
  if (gp.get_byte_enable_ptr()) {
    gp.set_response_status(tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
    return false;
  }
  if (gp.get_streaming_width() != gp.get_data_length()) {
    gp.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
    return false;
  }
  if (gp.get_command() == tlm::TLM_IGNORE_COMMAND) {
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
    return false;
  }
  return true;
}

}  // namespace lensvp::models
