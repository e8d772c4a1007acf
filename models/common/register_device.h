// Base of every memory-mapped device: a TLM target socket in front of a RegisterBank.
// Devices declare their registers from their <device>_regs.def table, expanded by
// common/register_offsets.inc (the `Reg` offsets enum, in the class) and common/register_specs.inc
// (the RegisterSpec list) with RVP_REGS_FILE naming the .def file.
#pragma once

#include <string>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "common/register_bank.h"

namespace rvp {

class RegisterDevice : public sc_core::sc_module {
public:
    tlm_utils::simple_target_socket<RegisterDevice> socket;

    explicit RegisterDevice(sc_core::sc_module_name name)
        : sc_module(name), socket("socket"), registers(basename()) {
        socket.register_b_transport(this, &RegisterDevice::b_transport);
        socket.register_transport_dbg(this, &RegisterDevice::transport_dbg);
    }

protected:
    // Time of the access being served: the initiator's local time (SystemC time + its annotation).
    sc_core::sc_time access_time() const { return sc_core::sc_time_stamp() + access_delay_; }

    RegisterBank registers;

private:
    void b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
        access_delay_ = delay;
        registers.transport(trans);
        access_delay_ = sc_core::SC_ZERO_TIME;
    }
    unsigned transport_dbg(tlm::tlm_generic_payload& trans) { return registers.debug_transport(trans); }

    sc_core::sc_time access_delay_;
};

}  // namespace rvp
