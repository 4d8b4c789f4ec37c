#include "vga_dac/vga_dac.h"

namespace lensvp::models {

VgaDac::VgaDac(sc_core::sc_module_name name, VgaTiming timing, int channels)
    : sc_module(name), in("in"), timing_(timing), channels_(channels),
      display_(timing.h_active, timing.v_active, channels, "lensvp/vga_dac") {
  in.register_b_transport(this, &VgaDac::b_transport);
}

void VgaDac::b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time&) {
  ScanlineExt* ext = nullptr;
  gp.get_extension(ext);
  const std::size_t bytes = std::size_t(timing_.h_active) * std::size_t(channels_);
  if (!ext || !gp.is_write() || gp.get_data_length() != bytes || ext->row < 0 || ext->row >= timing_.v_active) {
    gp.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    return;
  }
  // Underruns: pixel x is ready at first_ready + x·interval, shown at pixel_time(f, y, x).
  display_.show_row(*ext, gp.get_data_ptr(),
                    late_pixels(ext->first_ready, ext->pixel_interval, timing_.pixel_time(ext->frame, ext->row, 0),
                                timing_.pixel_clock.period(), timing_.h_active));
  gp.set_response_status(tlm::TLM_OK_RESPONSE);
}

void VgaDac::end_frame(int f) {
  const DisplayedFrame& shown = display_.end_frame(f);
  if (on_frame) on_frame(shown);
}

}  // namespace lensvp::models
