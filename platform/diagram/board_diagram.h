// The board as the model elaborated it, in Graphviz dot: every module of the SystemC object
// hierarchy, every TLM socket binding (initiator -> target, resolved from the sockets'
// interfaces; the router's bindings carry its address regions), every bool signal (the
// interrupt lines) from the ports that write it to the ports that read it, and the clock
// domains the board names.  Nothing here is drawn by hand: a binding added to a board shows
// up, a binding removed disappears.
#pragma once

#include <string>
#include <vector>

#include <systemc>

namespace lensvp::platform {

// A clock and the modules it drives.  Modules are clustered under their domain; a module in
// no domain (a bus, the boot master) is drawn outside them.
struct ClockDomain {
  std::string name;
  double mhz = 0;
  std::vector<const sc_core::sc_object*> modules;
};

// One binding found by the walk, as drawn: initiator socket -> target socket (or port ->
// signal -> port for a bool signal).
struct DiagramEdge {
  std::string from_module, from_socket, to_module, to_socket, label;
  bool signal = false;  // an interrupt/bool line, not a TLM binding
};

struct BoardDiagram {
  std::vector<std::string> modules;  // hierarchical names, in elaboration order
  std::vector<DiagramEdge> edges;
  std::vector<std::string> unresolved;  // initiator sockets whose target was not found
  std::string dot;
};

// Walks `board` after elaboration (call it once sc_start has begun: bindings are complete).
BoardDiagram draw_board(const sc_core::sc_module& board, const std::vector<ClockDomain>& clocks);

// Throws std::runtime_error unless path ends .dot or .svg (checked before anything is built).
void check_diagram_path(const std::string& path);

// Writes FILE.dot as is, or FILE.svg rendered by Graphviz's `dot` (written beside as a
// temporary file and renamed when complete).  Throws std::runtime_error saying what failed.
void write_diagram(const std::string& path, const std::string& dot);

}  // namespace lensvp::platform
