// A PS/2-style keyboard: key presses at given simulated times, delivered to the control
// registers' key FIFO (ControlRegs::push_key, which raises IRQ KEY).  Fed from a script
// file of "time_ms key" lines ('#' starts a comment; keys are single characters, e.g. + -).
#pragma once

#include <string>
#include <systemc>
#include <vector>

#include "control_regs/control_regs.h"

namespace lensvp::platform {

struct KeyEvent {
  double time_ms;
  char key;
};

// Parses a key script; throws std::invalid_argument naming the file and line on a bad line.
// A key script larger than this (or with a line over 4096 characters) is refused.
constexpr std::size_t kMaxKeyScriptBytes = 1 << 20;
std::vector<KeyEvent> read_key_script(const std::string& path);

class Keyboard : public sc_core::sc_module {
 public:
  SC_HAS_PROCESS(Keyboard);
  Keyboard(sc_core::sc_module_name name, models::ControlRegs& regs, std::vector<KeyEvent> events);
  std::size_t delivered() const { return delivered_; }

 private:
  void run();
  models::ControlRegs& regs_;
  std::vector<KeyEvent> events_;
  std::size_t delivered_ = 0;
};

}  // namespace lensvp::platform
