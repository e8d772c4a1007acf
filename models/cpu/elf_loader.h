// ELF32 RISC-V executable reader (own code, no libelf) and a loader that writes the image through a
// TLM debug transport, so the same address map as the CPU's bus decides where the bytes go.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <tlm>

namespace rvp {

struct ElfSegment {
    std::uint32_t address = 0;        // load (physical) address, p_paddr
    std::uint32_t memory_size = 0;    // p_memsz: bytes beyond `bytes` are zero-filled (.bss)
    std::vector<std::uint8_t> bytes;  // p_filesz bytes from the file
};

struct ElfImage {
    std::string path;
    std::uint32_t entry = 0;
    std::vector<ElfSegment> segments;             // PT_LOAD segments with a non-zero p_memsz
    std::map<std::string, std::uint32_t> symbols;  // .symtab: name -> value (functions, objects, labels)
};

// Throws rvp::InputError("<path>: <reason>") for anything that is not a well-formed little-endian
// ELF32 RISC-V executable for this CPU (no double-float ABI).
ElfImage read_elf(const std::string& path);
// The same checks on bytes already in memory (`path` only names the source in messages).
ElfImage parse_elf(const std::vector<std::uint8_t>& file, const std::string& path);

// Writes every segment (file bytes, then zeros up to p_memsz) with transport_dbg. Throws
// InputError("<path>: segment 0x... - 0x... lies outside mapped memory") when a write is not
// accepted completely.
void load_elf(const ElfImage& image, tlm::tlm_fw_transport_if<>& debug_target);

}  // namespace rvp
