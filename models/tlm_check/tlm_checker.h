// A pass-through TLM-2.0 base-protocol checker for loosely-timed paths: put between an
// initiator socket and a target socket, it forwards b_transport, get_direct_mem_ptr and
// transport_dbg down and invalidate_direct_mem_ptr up, unchanged, and reports every rule of
// the base protocol (IEEE 1666-2011 §11, §14) that either side breaks with
// SC_REPORT_ERROR(kMsgId, ...) — by default an exception, so a checked run fails on it.
//
// Rules (the `Rule` enum names them; README.md says what each one means):
//   initiator, before the call: command, data pointer, data length, streaming width and byte
//   enables set and consistent, response status TLM_INCOMPLETE_RESPONSE, DMI-allowed false,
//   delay non-negative (an sc_time that wrapped below zero is "negative");
//   target, after the call: response status set, request attributes unchanged, the delay
//   non-negative and not decreased, an ignore command leaves the data array alone;
//   DMI: the returned range contains the address (granted or denied), start <= end, a grant
//   has a pointer and an access type, and a target that hands out a different pointer for an
//   address it granted before has invalidated that range first; invalidations have start <= end;
//   debug transport: request attributes unchanged, the count returned within the data length,
//   an ignore command leaves the data array alone.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <systemc>
#include <tlm>

namespace lensvp::models {

class TlmChecker : public sc_core::sc_module,
                   public tlm::tlm_fw_transport_if<>,
                   public tlm::tlm_bw_transport_if<> {
 public:
  static constexpr const char* kMsgId = "lensvp/tlm_check";

  enum class Rule {
    command,               // command is read, write or ignore
    data_ptr,              // a data pointer for a non-empty read or write
    data_length,           // data length > 0 (b_transport)
    streaming_width,       // streaming width > 0
    byte_enables,          // a byte-enable pointer comes with a length > 0
    response_on_entry,     // the initiator sets TLM_INCOMPLETE_RESPONSE
    dmi_allowed_on_entry,  // the initiator clears the DMI-allowed hint
    negative_delay,        // an annotated delay below zero (wrapped)
    response_set,          // the target set the response status
    attributes_changed,    // the target changed a request attribute
    delay_decreased,       // the target gave back a smaller delay than it was given
    ignore_touched_data,   // an ignore command changed the data array
    dmi_range,             // the DMI range does not contain the address, or start > end
    dmi_grant,             // a grant without a pointer or an access type
    dmi_not_invalidated,   // a new pointer for a granted range that was never invalidated
    invalidate_range,      // an invalidation with start > end
    debug_count,           // transport_dbg returned more than the data length
    kCount
  };
  static const char* to_string(Rule r);

  tlm::tlm_target_socket<> in;      // bind the initiator here
  tlm::tlm_initiator_socket<> out;  // and this to the target

  explicit TlmChecker(sc_core::sc_module_name name);

  // Violations seen by this checker, by rule, and by every checker in the process.
  std::uint64_t violations(Rule r) const { return counts_[std::size_t(r)]; }
  std::uint64_t violations() const;
  static std::uint64_t total_violations() { return total_; }

  // tlm_fw_transport_if
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay) override;
  bool get_direct_mem_ptr(tlm::tlm_generic_payload& gp, tlm::tlm_dmi& dmi) override;
  unsigned int transport_dbg(tlm::tlm_generic_payload& gp) override;
  tlm::tlm_sync_enum nb_transport_fw(tlm::tlm_generic_payload& gp, tlm::tlm_phase& phase,
                                     sc_core::sc_time& t) override;
  // tlm_bw_transport_if
  void invalidate_direct_mem_ptr(sc_dt::uint64 start, sc_dt::uint64 end) override;
  tlm::tlm_sync_enum nb_transport_bw(tlm::tlm_generic_payload& gp, tlm::tlm_phase& phase,
                                     sc_core::sc_time& t) override;

 private:
  // The request attributes a target must not change.
  struct Request {
    tlm::tlm_command cmd;
    std::uint64_t address;
    unsigned char* data;
    unsigned int length, streaming;
    unsigned char* be;
    unsigned int be_length;
    explicit Request(const tlm::tlm_generic_payload& gp);
    bool operator==(const Request& o) const;
  };
  struct Grant {
    std::uint64_t start, end;
    unsigned char* ptr;
  };

  void violation(Rule r, const tlm::tlm_generic_payload* gp, const std::string& what);
  void check_request(const tlm::tlm_generic_payload& gp, bool debug);
  static bool negative(const sc_core::sc_time& t);

  std::uint64_t counts_[std::size_t(Rule::kCount)] = {};
  std::vector<Grant> grants_;  // DMI ranges handed out and not invalidated
  std::vector<unsigned char> ignore_copy_;
  static std::uint64_t total_;
};

}  // namespace lensvp::models
