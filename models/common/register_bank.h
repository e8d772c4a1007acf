// A device's registers, declared once in a table (offset, reset value, access, documentation) with
// read/write callbacks. The same table (a <device>_regs.def X-macro file) gives the firmware's
// offsets and the model README's register table (a test checks the README against it).
//
// Bus rules, as on the board's 32-bit peripheral bus: only aligned 32-bit accesses; any other width
// or an offset with no register answers TLM_ADDRESS_ERROR_RESPONSE. Writes to read-only registers
// are ignored and reads of write-only registers return 0 (as AXI-Lite peripherals do), logged once.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <tlm>

namespace rvp {

enum class Access { RO, WO, RW };

const char* access_name(Access access);

struct RegisterSpec {
    const char* name;
    std::uint32_t offset;
    std::uint32_t reset;
    Access access;
    const char* doc;
};

class RegisterBank {
public:
    using ReadFn = std::function<std::uint32_t()>;
    using WriteFn = std::function<void(std::uint32_t)>;

    explicit RegisterBank(std::string device) : device_(std::move(device)) {}

    // A register without callbacks keeps its value in the bank (reset value first).
    void add(const RegisterSpec& spec, ReadFn read = {}, WriteFn write = {});
    void reset();

    // The stored value of a callback-less register (the device's own view; no access rules).
    std::uint32_t& value(std::uint32_t offset);
    const std::vector<RegisterSpec>& specs() const { return specs_; }

    // Serves one transaction addressed relative to the device's base; never throws.
    void transport(tlm::tlm_generic_payload& trans);
    // Debug access (no side effects on read of callback registers is not guaranteed by devices,
    // so debug reads return stored values only; callback registers read through their callback).
    unsigned debug_transport(tlm::tlm_generic_payload& trans);

private:
    struct Entry {
        RegisterSpec spec;
        ReadFn read;
        WriteFn write;
        std::uint32_t stored;
    };
    Entry* find(std::uint32_t offset);
    void warn_once(const std::string& what);

    std::string device_;
    std::vector<RegisterSpec> specs_;
    std::map<std::uint32_t, Entry> entries_;
    std::set<std::string> warned_;
};

}  // namespace rvp
