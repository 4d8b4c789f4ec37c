#include "tlm_check/tlm_checker.h"

#include <algorithm>
#include <cstring>
#include <sstream>

namespace lensvp::models {

std::uint64_t TlmChecker::total_ = 0;

const char* TlmChecker::to_string(Rule r) {
  switch (r) {
    case Rule::command: return "command";
    case Rule::data_ptr: return "data_ptr";
    case Rule::data_length: return "data_length";
    case Rule::streaming_width: return "streaming_width";
    case Rule::byte_enables: return "byte_enables";
    case Rule::response_on_entry: return "response_on_entry";
    case Rule::dmi_allowed_on_entry: return "dmi_allowed_on_entry";
    case Rule::negative_delay: return "negative_delay";
    case Rule::response_set: return "response_set";
    case Rule::attributes_changed: return "attributes_changed";
    case Rule::delay_decreased: return "delay_decreased";
    case Rule::ignore_touched_data: return "ignore_touched_data";
    case Rule::dmi_range: return "dmi_range";
    case Rule::dmi_grant: return "dmi_grant";
    case Rule::dmi_not_invalidated: return "dmi_not_invalidated";
    case Rule::invalidate_range: return "invalidate_range";
    case Rule::debug_count: return "debug_count";
    case Rule::kCount: break;
  }
  return "?";
}

TlmChecker::Request::Request(const tlm::tlm_generic_payload& gp)
    : cmd(gp.get_command()), address(gp.get_address()), data(gp.get_data_ptr()), length(gp.get_data_length()),
      streaming(gp.get_streaming_width()), be(gp.get_byte_enable_ptr()), be_length(gp.get_byte_enable_length()) {}

bool TlmChecker::Request::operator==(const Request& o) const {
  return cmd == o.cmd && address == o.address && data == o.data && length == o.length && streaming == o.streaming &&
         be == o.be && be_length == o.be_length;
}

TlmChecker::TlmChecker(sc_core::sc_module_name name) : sc_module(name), in("in"), out("out") {
  in.bind(*this);
  out.bind(*this);
}

std::uint64_t TlmChecker::violations() const {
  std::uint64_t n = 0;
  for (std::uint64_t c : counts_) n += c;
  return n;
}

bool TlmChecker::negative(const sc_core::sc_time& t) { return t.value() >> 63; }

void TlmChecker::violation(Rule r, const tlm::tlm_generic_payload* gp, const std::string& what) {
  ++counts_[std::size_t(r)];
  ++total_;
  std::ostringstream m;
  m << name() << ": " << to_string(r) << ": " << what;
  if (gp)
    m << " (" << (gp->is_read() ? "read" : gp->is_write() ? "write" : "ignore") << " at 0x" << std::hex
      << gp->get_address() << std::dec << ", " << gp->get_data_length() << " bytes)";
  SC_REPORT_ERROR(kMsgId, m.str().c_str());
}

void TlmChecker::check_request(const tlm::tlm_generic_payload& gp, bool debug) {
  const tlm::tlm_command cmd = gp.get_command();
  if (cmd != tlm::TLM_READ_COMMAND && cmd != tlm::TLM_WRITE_COMMAND && cmd != tlm::TLM_IGNORE_COMMAND)
    violation(Rule::command, &gp, "command attribute not read, write or ignore");
  if (!debug && gp.get_data_length() == 0) violation(Rule::data_length, &gp, "data length 0");
  if (cmd != tlm::TLM_IGNORE_COMMAND && gp.get_data_length() > 0 && !gp.get_data_ptr())
    violation(Rule::data_ptr, &gp, "no data pointer");
  if (!debug && gp.get_streaming_width() == 0) violation(Rule::streaming_width, &gp, "streaming width 0");
  if (gp.get_byte_enable_ptr() && gp.get_byte_enable_length() == 0)
    violation(Rule::byte_enables, &gp, "byte-enable pointer with byte-enable length 0");
}

void TlmChecker::b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay) {
  check_request(gp, false);
  if (gp.get_response_status() != tlm::TLM_INCOMPLETE_RESPONSE)
    violation(Rule::response_on_entry, &gp, std::string("response status on entry ") + gp.get_response_string());
  if (gp.is_dmi_allowed()) violation(Rule::dmi_allowed_on_entry, &gp, "DMI-allowed hint set on entry");
  if (negative(delay)) violation(Rule::negative_delay, &gp, "negative delay from the initiator (" + delay.to_string() + ")");
  const Request before(gp);
  const sc_core::sc_time delay_in = delay, now_in = sc_core::sc_time_stamp();
  const bool ignore = gp.get_command() == tlm::TLM_IGNORE_COMMAND && gp.get_data_ptr();
  if (ignore) ignore_copy_.assign(gp.get_data_ptr(), gp.get_data_ptr() + gp.get_data_length());

  out->b_transport(gp, delay);

  if (gp.get_response_status() == tlm::TLM_INCOMPLETE_RESPONSE)
    violation(Rule::response_set, &gp, "the target left TLM_INCOMPLETE_RESPONSE");
  if (!(Request(gp) == before)) violation(Rule::attributes_changed, &gp, "the target changed a request attribute");
  if (negative(delay_in)) {
    // already reported
  } else if (negative(delay)) {
    violation(Rule::negative_delay, &gp, "negative delay from the target (" + delay.to_string() + ")");
  } else if (sc_core::sc_time_stamp() + delay < now_in + delay_in) {
    // (a target that waits returns the delay less the time it waited: the annotated moment,
    // simulated time + delay, is what may not go back)
    violation(Rule::delay_decreased, &gp, "delay " + delay_in.to_string() + " came back as " + delay.to_string());
  }
  if (ignore && !ignore_copy_.empty() && std::memcmp(ignore_copy_.data(), gp.get_data_ptr(), ignore_copy_.size()) != 0)
    violation(Rule::ignore_touched_data, &gp, "an ignore command changed the data array");
}

bool TlmChecker::get_direct_mem_ptr(tlm::tlm_generic_payload& gp, tlm::tlm_dmi& dmi) {
  if (gp.get_command() != tlm::TLM_READ_COMMAND && gp.get_command() != tlm::TLM_WRITE_COMMAND)
    violation(Rule::command, &gp, "DMI request neither read nor write");
  const Request before(gp);
  const std::uint64_t addr = gp.get_address();
  const bool ok = out->get_direct_mem_ptr(gp, dmi);
  if (!(Request(gp) == before)) violation(Rule::attributes_changed, &gp, "the target changed a DMI request attribute");
  const std::uint64_t start = dmi.get_start_address(), end = dmi.get_end_address();
  if (start > end || addr < start || addr > end) {
    std::ostringstream m;
    m << (ok ? "granted" : "denied") << " range [0x" << std::hex << start << ", 0x" << end
      << "] does not contain the address";
    violation(Rule::dmi_range, &gp, m.str());
    return ok;
  }
  if (!ok) return ok;
  if (!dmi.get_dmi_ptr() || dmi.get_granted_access() == tlm::tlm_dmi::DMI_ACCESS_NONE) {
    violation(Rule::dmi_grant, &gp, "a grant without a pointer or an access type");
    return ok;
  }
  for (auto it = grants_.begin(); it != grants_.end();) {
    if (it->start <= end && start <= it->end) {
      const std::uint64_t a = std::max(start, it->start);
      if (it->ptr + (a - it->start) != dmi.get_dmi_ptr() + (a - start)) {
        std::ostringstream m;
        m << "address 0x" << std::hex << a << " granted at another pointer before, never invalidated";
        violation(Rule::dmi_not_invalidated, &gp, m.str());
      }
      it = grants_.erase(it);
    } else {
      ++it;
    }
  }
  grants_.push_back({start, end, dmi.get_dmi_ptr()});
  return ok;
}

unsigned int TlmChecker::transport_dbg(tlm::tlm_generic_payload& gp) {
  check_request(gp, true);
  const Request before(gp);
  const bool ignore = gp.get_command() == tlm::TLM_IGNORE_COMMAND && gp.get_data_ptr();
  if (ignore) ignore_copy_.assign(gp.get_data_ptr(), gp.get_data_ptr() + gp.get_data_length());
  const unsigned int n = out->transport_dbg(gp);
  if (!(Request(gp) == before)) violation(Rule::attributes_changed, &gp, "the target changed a debug request attribute");
  if (n > before.length)
    violation(Rule::debug_count, &gp, "transport_dbg returned " + std::to_string(n) + " bytes");
  if (ignore && !ignore_copy_.empty() && std::memcmp(ignore_copy_.data(), gp.get_data_ptr(), ignore_copy_.size()) != 0)
    violation(Rule::ignore_touched_data, &gp, "a debug ignore command changed the data array");
  return n;
}

void TlmChecker::invalidate_direct_mem_ptr(sc_dt::uint64 start, sc_dt::uint64 end) {
  if (start > end) violation(Rule::invalidate_range, nullptr, "invalidation with start > end");
  grants_.erase(std::remove_if(grants_.begin(), grants_.end(),
                               [&](const Grant& g) { return g.start <= end && start <= g.end; }),
                grants_.end());
  in->invalidate_direct_mem_ptr(start, end);
}

// Approximately-timed paths are not part of the platform: passed through unchecked.
tlm::tlm_sync_enum TlmChecker::nb_transport_fw(tlm::tlm_generic_payload& gp, tlm::tlm_phase& phase,
                                               sc_core::sc_time& t) {
  return out->nb_transport_fw(gp, phase, t);
}

tlm::tlm_sync_enum TlmChecker::nb_transport_bw(tlm::tlm_generic_payload& gp, tlm::tlm_phase& phase,
                                               sc_core::sc_time& t) {
  return in->nb_transport_bw(gp, phase, t);
}

}  // namespace lensvp::models
