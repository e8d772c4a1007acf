// The Verilated association unit (rtl/ekf/verilog/ekf_assoc.v) and a clock-by-clock driver around
// it, on the engine's memory port (EkfRtlMemory; the unit only reads). Safe to include from SystemC
// code: the Verilated headers stay in ekf_assoc_rtl.cpp.
#pragma once

#include <cstdint>
#include <memory>

#include "rtl/ekf/ref/ekf_assoc_ref.h"
#include "rtl/ekf/rtl_model/ekf_rtl.h"

namespace rvp::ekf {

class EkfAssocRtl {
public:
    EkfAssocRtl();
    ~EkfAssocRtl();
    EkfAssocRtl(const EkfAssocRtl&) = delete;
    EkfAssocRtl& operator=(const EkfAssocRtl&) = delete;

    void reset();
    // Writes the command's first N table rows through the table port (in the SoC each word is one
    // register write of the CPU: no unit clocks are counted), then latches the command (one clock).
    // A refused command leaves the unit idle with error() set; throws std::logic_error while busy.
    void start(const AssocCommand& cmd);
    // Clocks the unit until it finishes or max_cycles clocks have passed (stall_cycles: clocks it
    // waited for a store word an ideal memory would have delivered; cycles = ideal + stalls).
    EkfRtlBatch run(std::uint64_t max_cycles, EkfRtlMemory& memory);
    bool busy() const;
    bool error() const;
    AssocResult result() const;  // valid once not busy after an accepted start()

private:
    struct Model;
    std::unique_ptr<Model> model_;
};

}  // namespace rvp::ekf
