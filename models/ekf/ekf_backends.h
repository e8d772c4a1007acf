// The two ways an EKF operation is simulated (ekf.model), behind one interface:
// - rtl: the Verilated engine (rtl/ekf/rtl_model), clocked in batches of at most 512 clocks against
//   the store's memory port; SystemC time advances once per batch.
// - tlm: execute() (the engine's exact arithmetic) on the store and ideal_cycles() for the time; with
//   the store in DDR2 the operation's store_traffic() is also sent through the DMA, and the operation
//   takes the later of the compute time and the memory time.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <systemc>

#include "core/run_control.h"
#include "models/ekf/ekf_store_port.h"
#include "rtl/ekf/ref/ekf_assoc_ref.h"
#include "rtl/ekf/ref/ekf_engine_ref.h"

namespace rvp::ekf {

class EkfBackend {
public:
    struct Outcome {
        std::uint64_t cycles = 0, stall_cycles = 0;
    };
    virtual ~EkfBackend() = default;
    virtual const char* name() const = 0;
    // Runs `cmd` (accepted by refusal()) on the store at `store_address` (the port's addressing),
    // advancing SystemC time: call from an SC_THREAD. Returns early when the run stops.
    virtual Outcome run(const EngineCommand& cmd, std::uint64_t store_address, sc_core::sc_time period) = 0;
    // The association unit beside the engine (OP 3 ASSOCIATE, accepted by assoc_refusal()), on the
    // same store and port, the same way: the Verilated unit, or associate() and assoc_ideal_cycles().
    virtual Outcome associate(const AssocCommand& cmd, std::uint64_t store_address, sc_core::sc_time period,
                              AssocResult& result) = 0;
};

// Clocks per batch: SystemC time advances once per batch (at 100 MHz, 5.12 us).
constexpr std::uint64_t kBatchClocks = 512;

std::unique_ptr<EkfBackend> make_rtl_backend(StorePort& port, RunControl& run);
// `words`: the on-chip window (store_address is a byte offset into it).
std::unique_ptr<EkfBackend> make_tlm_bram_backend(std::vector<std::uint32_t>& words, RunControl& run);
// The store in DDR2: data through `link`'s debug path, timing from the port's traffic replay.
std::unique_ptr<EkfBackend> make_tlm_ddr2_backend(Ddr2StorePort& port, DmaLink& link, RunControl& run);

}  // namespace rvp::ekf
