#include "diagram/board_diagram.h"
#include "fileio/safe_file.h"
#include <unistd.h>
#include <fcntl.h>

#include <cxxabi.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <typeinfo>

#include <tlm>
#include <tlm_utils/multi_socket_bases.h>

#include "common/hex.h"
#include "router/router.h"
#include "tlm_check/tlm_checker.h"

extern char** environ;

namespace lensvp::platform {

namespace {

using FwIf = tlm::tlm_fw_transport_if<>;
using TlmCheckerType = models::TlmChecker;

// The model's class, without namespaces or template arguments: "FrameStore", "VgaDac".
std::string class_name(const sc_core::sc_object& o) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> d(abi::__cxa_demangle(typeid(o).name(), nullptr, nullptr, &status), std::free);
  std::string s = status == 0 && d ? d.get() : typeid(o).name();
  if (auto t = s.find('<'); t != std::string::npos) s.resize(t);
  if (auto c = s.rfind("::"); c != std::string::npos) s = s.substr(c + 2);
  return s;
}

// The object an interface pointer stands for, whatever base it was reached through.
template <class T>
const void* identity(T* p) {
  return dynamic_cast<const void*>(p);
}

struct Walk {
  std::vector<const sc_core::sc_module*> modules;
  std::vector<const sc_core::sc_object*> initiators;  // TLM initiator sockets (single and multi)
  std::map<const void*, const sc_core::sc_object*> target_of;  // interface -> target socket
  std::vector<const sc_core::sc_port_base*> bool_ports;

  // A protocol checker (checked build) is a wire in the drawing: not a module, its `in` is
  // followed through to what its `out` is bound to.
  static bool is_checker(const sc_core::sc_object* o) { return dynamic_cast<const TlmCheckerType*>(o) != nullptr; }

  void visit(const sc_core::sc_object* o) {
    auto* m = dynamic_cast<const sc_core::sc_module*>(o);
    if (m && !is_checker(m)) modules.push_back(m);
    if (auto* s = dynamic_cast<const tlm::tlm_base_socket_if*>(o)) {
      const auto cat = s->get_socket_category();
      if (cat & tlm::TLM_INITIATOR_SOCKET) {
        if (!is_checker(o->get_parent_object())) initiators.push_back(o);
      } else if (cat == tlm::TLM_MULTI_TARGET_SOCKET) {
        auto* multi = dynamic_cast<tlm_utils::multi_target_base_if<>*>(const_cast<sc_core::sc_object*>(o));
        if (multi)
          for (auto* b : multi->get_binders()) target_of.emplace(identity(b), o);
      } else if (cat == tlm::TLM_TARGET_SOCKET) {
        auto* e = dynamic_cast<const sc_core::sc_export_base*>(o);
        if (e && e->get_interface()) target_of.emplace(identity(e->get_interface()), o);
      }
    } else if (auto* p = dynamic_cast<const sc_core::sc_port_base*>(o)) {
      if (dynamic_cast<const sc_core::sc_signal_in_if<bool>*>(p->get_interface())) bool_ports.push_back(p);
    }
    for (auto* c : o->get_child_objects()) visit(c);
  }
};

// The interfaces an initiator socket is bound to, in bind order.
std::vector<const void*> bound_interfaces(const sc_core::sc_object* socket) {
  std::vector<const void*> out;
  auto* mutable_socket = const_cast<sc_core::sc_object*>(socket);
  if (auto* multi = dynamic_cast<tlm_utils::multi_init_base_if<>*>(mutable_socket)) {
    for (auto* fw : multi->get_sockets()) out.push_back(identity(fw));
  } else if (auto* port = dynamic_cast<sc_core::sc_port_b<FwIf>*>(mutable_socket)) {
    for (int i = 0; i < port->size(); ++i) out.push_back(identity((*port)[i]));
  }
  return out;
}

const sc_core::sc_object* owner(const sc_core::sc_object* o) { return o->get_parent_object(); }

// The target socket an interface leads to, through any protocol checkers on the way.
const sc_core::sc_object* target_socket(const Walk& w, const void* iface) {
  for (int hops = 0; hops < 8; ++hops) {
    auto t = w.target_of.find(iface);
    if (t == w.target_of.end()) return nullptr;
    auto* checker = dynamic_cast<const models::TlmChecker*>(owner(t->second));
    if (!checker) return t->second;
    const auto next = bound_interfaces(&checker->out);
    if (next.size() != 1) return nullptr;
    iface = next.front();
  }
  return nullptr;
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

}  // namespace

BoardDiagram draw_board(const sc_core::sc_module& board, const std::vector<ClockDomain>& clocks) {
  Walk w;
  for (auto* c : board.get_child_objects()) w.visit(c);
  BoardDiagram d;
  std::set<const sc_core::sc_object*> has_children;
  for (auto* m : w.modules) {
    d.modules.push_back(m->name());
    if (m->get_parent_object() != &board) has_children.insert(m->get_parent_object());
  }

  // Bindings.
  for (auto* init : w.initiators) {
    const auto targets = bound_interfaces(init);
    const auto* router = dynamic_cast<const models::Router*>(owner(init));
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const sc_core::sc_object* t = target_socket(w, targets[i]);
      if (!t) {
        d.unresolved.push_back(init->name());
        continue;
      }
      DiagramEdge e{owner(init)->name(), init->basename(), owner(t)->name(), t->basename(), ""};
      e.label = e.from_socket + " -> " + e.to_socket;
      if (router)
        for (const auto& r : router->regions())
          if (r.target_index == i) e.label += "\\n" + r.name + " " + models::hex32(r.base) + "-" + models::hex32(r.last());
      d.edges.push_back(e);
    }
  }
  // Bool signals: every writing port to every reading port.
  std::map<const sc_core::sc_object*, std::pair<std::vector<const sc_core::sc_port_base*>, std::vector<const sc_core::sc_port_base*>>> lines;
  std::vector<const sc_core::sc_object*> line_order;
  for (auto* p : w.bool_ports) {
    auto* sig = dynamic_cast<const sc_core::sc_object*>(p->get_interface());
    if (!sig) continue;
    if (!lines.count(sig)) line_order.push_back(sig);
    const bool writes = dynamic_cast<const sc_core::sc_inout<bool>*>(p) != nullptr;
    (writes ? lines[sig].first : lines[sig].second).push_back(p);
  }
  for (auto* sig : line_order)
    for (auto* wp : lines[sig].first)
      for (auto* rp : lines[sig].second) {
        std::string label = sig->basename();
        if (label != wp->basename() || label != rp->basename()) label += ": " + std::string(wp->basename()) + " -> " + rp->basename();
        d.edges.push_back({owner(wp)->name(), wp->basename(), owner(rp)->name(), rp->basename(), label, true});
      }

  // Graphviz: clock domains as clusters, modules with modules inside as nested clusters.
  std::map<const sc_core::sc_object*, std::size_t> domain_of;
  for (std::size_t i = 0; i < clocks.size(); ++i)
    for (auto* m : clocks[i].modules)
      if (m) domain_of.emplace(m, i);
  std::ostringstream g;
  g << "// " << board.name() << " as elaborated: lensvp run --diagram (generated, do not edit)\n";
  g << "digraph " << quoted(board.name()) << " {\n  rankdir=LR;\n  compound=true;\n  label=" << quoted(board.name())
    << ";\n  labelloc=t;\n  node [shape=box, style=rounded, fontname=Helvetica, fontsize=11];\n"
    << "  edge [fontname=Helvetica, fontsize=9];\n";
  std::function<void(const sc_core::sc_module*, const std::string&)> emit = [&](const sc_core::sc_module* m,
                                                                                 const std::string& indent) {
    const std::string node = quoted(m->name());
    const std::string label = quoted(std::string(m->basename()) + "\\n" + class_name(*m));
    if (!has_children.count(m)) {
      g << indent << node << " [label=" << label << "];\n";
      return;
    }
    g << indent << "subgraph " << quoted(std::string("cluster_") + m->name()) << " {\n"
      << indent << "  label=" << quoted(m->basename()) << ";\n  " << indent << "style=rounded;\n";
    g << indent << "  " << node << " [label=" << label << "];\n";
    for (auto* c : w.modules)
      if (c->get_parent_object() == m) emit(c, indent + "  ");
    g << indent << "}\n";
  };
  for (std::size_t i = 0; i < clocks.size(); ++i) {
    std::ostringstream mhz;
    mhz << clocks[i].mhz;
    g << "  subgraph " << quoted("cluster_clock_" + clocks[i].name) << " {\n    label="
      << quoted(clocks[i].name + " clock, " + mhz.str() + " MHz") << ";\n    style=dashed;\n    color=gray40;\n";
    for (auto* m : w.modules)
      if (m->get_parent_object() == &board) {
        auto it = domain_of.find(m);
        if (it != domain_of.end() && it->second == i) emit(m, "    ");
      }
    g << "  }\n";
  }
  for (auto* m : w.modules)
    if (m->get_parent_object() == &board && !domain_of.count(m)) emit(m, "  ");
  for (const auto& e : d.edges) {
    g << "  " << quoted(e.from_module) << " -> " << quoted(e.to_module) << " [label=" << quoted(e.label);
    if (e.signal) g << ", style=dashed, color=firebrick, fontcolor=firebrick";
    g << "];\n";
  }
  g << "}\n";
  d.dot = g.str();
  return d;
}

namespace {
bool ends_with(const std::string& path, const std::string& ext) {
  return path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
}
}  // namespace

void check_diagram_path(const std::string& path) {
  if (!ends_with(path, ".dot") && !ends_with(path, ".svg"))
    throw std::runtime_error("--diagram '" + path + "': give a file ending .dot (Graphviz source) or .svg (rendered)");
}

void write_diagram(const std::string& path, const std::string& dot) {
  check_diagram_path(path);
  // Written as every output is (fileio: a unique temporary beside the file, renamed on
  // success; a device or FIFO in place): no fixed temporary name another file could stand at.
  const auto refused = [&](const std::runtime_error& e) { return std::runtime_error(std::string("--diagram: ") + e.what()); };
  if (!ends_with(path, ".svg")) {
    try {
      fileio::write_file(path, dot);
    } catch (const std::runtime_error& e) {
      throw refused(e);
    }
    return;
  }
  // SVG: Graphviz's dot reads the source on its standard input (a pipe filled before it starts:
  // a board's source is a few KB) and writes the temporary.
  std::unique_ptr<fileio::ForeignOutput> out;
  try {
    out = std::make_unique<fileio::ForeignOutput>(path, ".svg");
  } catch (const std::runtime_error& e) {
    throw refused(e);
  }
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("--diagram " + path + ": cannot make a pipe for Graphviz's dot");
  ::fcntl(fds[1], F_SETPIPE_SZ, 1 << 20);
  const bool filled = ::write(fds[1], dot.data(), dot.size()) == ssize_t(dot.size());
  ::close(fds[1]);
  if (!filled) {
    ::close(fds[0]);
    throw std::runtime_error("--diagram " + path + ": the board's Graphviz source is too large to render");
  }
  std::vector<std::string> args{"dot", "-Tsvg", "-o", out->write_path()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  pid_t pid = 0;
  int status = -1;
  const int spawned = posix_spawnp(&pid, "dot", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (spawned == 0) waitpid(pid, &status, 0);
  if (spawned != 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(spawned != 0 ? "--diagram " + path +
                                                ": rendering SVG needs Graphviz's `dot` (apt-get install graphviz); "
                                                "or give a .dot file"
                                          : "--diagram " + path + ": Graphviz's dot failed to render it");
  try {
    out->commit();
  } catch (const std::runtime_error& e) {
    throw refused(e);
  }
}

}  // namespace lensvp::platform
