// How a video source (the PAL decoder, the 720p camera) puts one row into the frame store:
// a write burst issued at the row's arrival time on the writer's quantum keeper, synchronised
// when the quantum is used up.  Returns when the burst ends (the writer's local time).
#pragma once

#include <cstdint>
#include <tlm>
#include <tlm_utils/tlm_quantumkeeper.h>

namespace lensvp::models {

template <class Socket>
sc_core::sc_time write_row(Socket& out, tlm_utils::tlm_quantumkeeper& qk, std::uint64_t address, std::uint8_t* data,
                           unsigned bytes, const sc_core::sc_time& arrival, const char* report_id) {
  tlm::tlm_generic_payload gp;
  // A row that arrived while the writer was still held by its previous burst (the port
  // oversubscribed) is written from now: a delay is never negative.
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  sc_core::sc_time delay = arrival > now ? arrival - now : sc_core::SC_ZERO_TIME;
  gp.set_command(tlm::TLM_WRITE_COMMAND);
  gp.set_address(address);
  gp.set_data_ptr(data);
  gp.set_data_length(bytes);
  gp.set_streaming_width(bytes);
  gp.set_byte_enable_ptr(nullptr);
  gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  out->b_transport(gp, delay);
  if (!gp.is_response_ok()) SC_REPORT_ERROR(report_id, "frame-store write failed");
  const sc_core::sc_time end = now + delay;
  qk.set(delay);
  if (qk.need_sync()) qk.sync();
  return end;
}

}  // namespace lensvp::models
