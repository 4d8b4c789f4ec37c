// The stimulus module of the SystemC model tests: a TLM initiator whose thread runs the
// test's body, with helpers for the transactions the tests send.  Bind `socket` to the
// model's target socket, set `body`, call sc_start() once.
//
// Every helper returns the response status and leaves the annotated delay (starting from
// zero unless the caller passes one in) in `delay` or, for the delay-less ones, last_delay.
// Words are 4-byte little-endian.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>

namespace lensvp::test {

struct TestInitiator : sc_core::sc_module {
  tlm_utils::simple_initiator_socket<TestInitiator> socket;
  std::function<void(TestInitiator&)> body;
  sc_core::sc_time last_delay;  // what the target annotated in the last access
  std::vector<std::pair<sc_dt::uint64, sc_dt::uint64>> invalidated;  // DMI ranges withdrawn

  SC_HAS_PROCESS(TestInitiator);
  explicit TestInitiator(sc_core::sc_module_name n) : sc_module(n), socket("socket") {
    socket.register_invalidate_direct_mem_ptr(this, &TestInitiator::invalidate);
    SC_THREAD(run);
  }
  void run() {
    if (body) body(*this);
  }
  void invalidate(sc_dt::uint64 start, sc_dt::uint64 end) { invalidated.emplace_back(start, end); }

  // A raw b_transport of `len` bytes at `data`.  `delay` goes in as the initiator's local
  // time offset and comes back as the target annotated it.
  tlm::tlm_response_status transport(tlm::tlm_command cmd, std::uint64_t addr, unsigned char* data, unsigned int len,
                                     sc_core::sc_time& delay, const unsigned char* be = nullptr,
                                     unsigned int be_len = 0, unsigned int streaming = 0,
                                     std::uint64_t* addr_after = nullptr) {
    tlm::tlm_generic_payload t;
    t.set_command(cmd);
    t.set_address(addr);
    t.set_data_ptr(data);
    t.set_data_length(len);
    t.set_streaming_width(streaming ? streaming : len);
    t.set_byte_enable_ptr(const_cast<unsigned char*>(be));
    t.set_byte_enable_length(be_len);
    t.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    socket->b_transport(t, delay);
    last_delay = delay;
    if (addr_after) *addr_after = t.get_address();
    return t.get_response_status();
  }

  // n words at addr (a burst); `length` overrides the byte count (default 4n).
  tlm::tlm_response_status transact(tlm::tlm_command cmd, std::uint64_t addr, std::vector<std::uint32_t>& words,
                                    sc_core::sc_time& delay, unsigned int length = 0, const unsigned char* be = nullptr,
                                    unsigned int be_len = 0, unsigned int streaming = 0) {
    const unsigned int len = length ? length : static_cast<unsigned int>(words.size() * 4);
    std::vector<unsigned char> bytes(std::max<std::size_t>(words.size() * 4, len) + 8, 0);
    for (std::size_t i = 0; i < words.size(); ++i)
      for (int b = 0; b < 4; ++b) bytes[4 * i + b] = static_cast<unsigned char>(words[i] >> (8 * b));
    delay = sc_core::SC_ZERO_TIME;
    const tlm::tlm_response_status st = transport(cmd, addr, bytes.data(), len, delay, be, be_len, streaming);
    if (cmd == tlm::TLM_READ_COMMAND && st == tlm::TLM_OK_RESPONSE)
      for (std::size_t i = 0; i < words.size(); ++i)
        words[i] = std::uint32_t(bytes[4 * i]) | std::uint32_t(bytes[4 * i + 1]) << 8 |
                   std::uint32_t(bytes[4 * i + 2]) << 16 | std::uint32_t(bytes[4 * i + 3]) << 24;
    return st;
  }
  tlm::tlm_response_status write(std::uint64_t addr, std::vector<std::uint32_t> words, sc_core::sc_time& delay) {
    return transact(tlm::TLM_WRITE_COMMAND, addr, words, delay);
  }
  tlm::tlm_response_status read(std::uint64_t addr, std::vector<std::uint32_t>& words, sc_core::sc_time& delay) {
    return transact(tlm::TLM_READ_COMMAND, addr, words, delay);
  }

  // One word of `len` bytes (default 4); `addr_after` gets the address the target left.
  tlm::tlm_response_status access(tlm::tlm_command cmd, std::uint64_t addr, std::uint32_t& word,
                                  sc_core::sc_time& delay, unsigned int len = 4, std::uint64_t* addr_after = nullptr,
                                  const unsigned char* be = nullptr) {
    std::vector<unsigned char> bytes(std::max(len, 4u) + 8, 0);
    for (int b = 0; b < 4; ++b) bytes[std::size_t(b)] = static_cast<unsigned char>(word >> (8 * b));
    delay = sc_core::SC_ZERO_TIME;
    const tlm::tlm_response_status st =
        transport(cmd, addr, bytes.data(), len, delay, be, be ? 4 : 0, 0, addr_after);
    if (cmd == tlm::TLM_READ_COMMAND)
      word = std::uint32_t(bytes[0]) | std::uint32_t(bytes[1]) << 8 | std::uint32_t(bytes[2]) << 16 |
             std::uint32_t(bytes[3]) << 24;
    return st;
  }
  // The same without a delay argument (it is left in last_delay).
  tlm::tlm_response_status access(tlm::tlm_command cmd, std::uint64_t addr, std::uint32_t& word, unsigned int len = 4,
                                  const unsigned char* be = nullptr) {
    sc_core::sc_time d;
    return access(cmd, addr, word, d, len, nullptr, be);
  }
  tlm::tlm_response_status write(std::uint64_t addr, std::uint32_t word, sc_core::sc_time& delay) {
    return access(tlm::TLM_WRITE_COMMAND, addr, word, delay);
  }
  tlm::tlm_response_status read(std::uint64_t addr, std::uint32_t& word, sc_core::sc_time& delay) {
    return access(tlm::TLM_READ_COMMAND, addr, word, delay);
  }

  // Register-style accesses that must succeed (a failure is a test failure).
  std::uint32_t rd(std::uint64_t addr) {
    std::uint32_t v = 0;
    EXPECT_EQ(access(tlm::TLM_READ_COMMAND, addr, v), tlm::TLM_OK_RESPONSE) << "read 0x" << std::hex << addr;
    return v;
  }
  void wr(std::uint64_t addr, std::uint32_t v) {
    EXPECT_EQ(access(tlm::TLM_WRITE_COMMAND, addr, v), tlm::TLM_OK_RESPONSE) << "write 0x" << std::hex << addr;
  }

  // DMI request for addr.
  bool dmi(std::uint64_t addr, tlm::tlm_dmi& d, tlm::tlm_command cmd = tlm::TLM_READ_COMMAND) {
    tlm::tlm_generic_payload t;
    t.set_command(cmd);
    t.set_address(addr);
    return socket->get_direct_mem_ptr(t, d);
  }

  // Debug transport of len bytes; returns the bytes the target transferred.
  unsigned int debug(tlm::tlm_command cmd, std::uint64_t addr, unsigned char* data, unsigned int len) {
    tlm::tlm_generic_payload t;
    t.set_command(cmd);
    t.set_address(addr);
    t.set_data_ptr(data);
    t.set_data_length(len);
    return socket->transport_dbg(t);
  }
};

}  // namespace lensvp::test
