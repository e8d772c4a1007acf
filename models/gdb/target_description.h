// The target description (target.xml) gdb reads through qXfer:features:read: an RV32 core with
// single-precision floating point and machine-mode CSRs. Register numbers follow debug.h
// (x0-x31 = 0-31, pc = 32, f0-f31 = 33-64, CSR n = 65 + n), which is also GDB's own RISC-V numbering.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rvp::gdb {

constexpr unsigned kPcRegno = 32;
constexpr unsigned kFirstFpRegno = 33;
constexpr unsigned kFirstCsrRegno = 65;
// The 'g' packet carries x0-x31, pc and f0-f31; everything after goes through 'p'/'P'.
constexpr unsigned kGPacketRegisters = 65;

constexpr unsigned csr_regno(std::uint32_t csr) { return kFirstCsrRegno + csr; }

struct CsrName {
    const char* name;
    std::uint32_t number;
};

// Always described: the machine-mode CSRs every firmware debug session needs.
const std::vector<CsrName>& required_csrs();
// Described only when the CPU can read them (probed when the description is built).
const std::vector<CsrName>& optional_csrs();

// The XML document; `csrs` lists the CSRs of the org.gnu.gdb.riscv.csr feature (fflags, frm and
// fcsr always sit in the FPU feature).
std::string riscv32_target_xml(const std::vector<CsrName>& csrs);

}  // namespace rvp::gdb
