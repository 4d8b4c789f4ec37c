// One decoded rv32imc/Zicsr instruction as text, in the GNU assembler's syntax with ABI
// register names ("lw a5, 12(sp)", "beq a0, zero, 0x000000c4"): for --itrace.  Compressed
// instructions show as their base instruction (the core decodes them so).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "rv32_cpu/rv32_core.h"

namespace lensvp::rv32 {

std::string disassemble(const Core::Decoded& d, std::uint32_t pc);
// The same into buf (NUL-terminated, cut to size); returns its length.
std::size_t disassemble(const Core::Decoded& d, std::uint32_t pc, char* buf, std::size_t size);
// The register the instruction writes (0: none - stores, branches, fences, writes to x0).
unsigned written_register(const Core::Decoded& d);
const char* abi_name(unsigned reg);

}  // namespace lensvp::rv32
