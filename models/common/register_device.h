// Base of every memory-mapped device: a TLM target socket in front of a RegisterBank.
// Devices declare their registers from their <device>_regs.def table, expanded by
// common/register_offsets.inc (the `Reg` offsets enum, in the class) and common/register_specs.inc
// (the RegisterSpec list) with RVP_REGS_FILE naming the .def file; the bank holds the whole table
// and the device attaches callbacks by Reg (registers.on_read / on_write).
//
// Reset line: reset() is the device's reset input, driven by the platform (Soc::reset_devices) or a
// test. It is a method, not an sc_in<bool>: the project wires device lines as calls (interrupts are
// std::function), a port would have to be bound in every test bench, and a call acts at once, from a
// process or between sc_start calls, with no delta cycle in which the device half-runs. It puts the
// registers back to their reset values, then the device's reset_state() puts everything else
// (FIFOs, internal state, pending events, interrupt lines) as it is after power-up.
#pragma once

#include <string>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "models/common/debug_access_time.h"
#include "models/common/register_bank.h"

namespace rvp {

class RegisterDevice : public sc_core::sc_module {
public:
    tlm_utils::simple_target_socket<RegisterDevice> socket;

    RegisterDevice(sc_core::sc_module_name name, const std::vector<RegisterSpec>& table)
        : sc_module(name), socket("socket"), registers(basename(), table) {
        socket.register_b_transport(this, &RegisterDevice::b_transport);
        socket.register_transport_dbg(this, &RegisterDevice::transport_dbg);
    }

    // The reset line, asserted and released at once.
    void reset() {
        registers.reset();
        reset_state();
    }
    const std::vector<RegisterSpec>& register_specs() const { return registers.specs(); }
    // What a bus read of the register at `offset` would return now, without side effects.
    std::uint32_t peek_register(std::uint32_t offset) const { return registers.peek(offset); }

protected:
    // Everything but the registers' stored values back to power-up: FIFOs, state, events, lines.
    virtual void reset_state() = 0;

    // Time of the access being served: the initiator's local time (SystemC time + its annotation).
    sc_core::sc_time access_time() const { return sc_core::sc_time_stamp() + access_delay_; }

    RegisterBank registers;

private:
    void b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
        access_delay_ = delay;
        registers.transport(trans);
        access_delay_ = sc_core::SC_ZERO_TIME;
    }
    // A debug access happens at the initiator's local time when it says so (debug_access_time.h),
    // so time-derived registers (mtime) show what the firmware would read now.
    unsigned transport_dbg(tlm::tlm_generic_payload& trans) {
        const auto* at = trans.get_extension<DebugAccessTime>();
        access_delay_ = at ? at->offset : sc_core::SC_ZERO_TIME;
        const unsigned bytes = registers.debug_transport(trans);
        access_delay_ = sc_core::SC_ZERO_TIME;
        return bytes;
    }

    sc_core::sc_time access_delay_;
};

}  // namespace rvp
