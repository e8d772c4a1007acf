// When a debug transaction happens in the initiator's view of time. A loosely-timed initiator (the
// CPU) runs ahead of SystemC's kernel time by up to its quantum, so a device answering a debug
// read at kernel time shows a stale time-derived value (CLINT mtime read 0 in gdb while the
// firmware already saw it count). The initiator attaches its local-time offset to the payload;
// RegisterDevice serves the debug access as if it came at kernel time + offset, as b_transport does
// with the annotated delay. Without the extension the access is at kernel time.
#pragma once

#include <systemc>
#include <tlm>

namespace rvp {

struct DebugAccessTime : tlm::tlm_extension<DebugAccessTime> {
    sc_core::sc_time offset;  // initiator's local time - sc_time_stamp()

    explicit DebugAccessTime(const sc_core::sc_time& local_offset = sc_core::SC_ZERO_TIME) : offset(local_offset) {}
    tlm::tlm_extension_base* clone() const override { return new DebugAccessTime(offset); }
    void copy_from(const tlm::tlm_extension_base& other) override {
        offset = static_cast<const DebugAccessTime&>(other).offset;
    }
};

}  // namespace rvp
