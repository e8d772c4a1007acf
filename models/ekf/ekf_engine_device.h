// The EKF engine as the SoC sees it: registers for the firmware, the on-chip state store (EKF_BRAM,
// a memory window for the CPU), a DMA initiator for a store in DDR2, and a done interrupt. Inside, an
// engine backend (the Verilated RTL, or the C++ model of its arithmetic with its cycle formula) runs
// one operation (PREDICT, ADD_LANDMARK, UPDATE: rtl/ekf/ref/ekf_engine_ref.h) per START.
//
// SystemC time advances once per batch of engine clocks (at most 512); the store's placement
// (ekf.sigma) changes only the time an operation takes, never its results.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "models/common/dma_port.h"
#include "models/common/register_device.h"
#include "core/run_control.h"
#include "models/ekf/ekf_backends.h"
#include "models/ekf/ekf_store_port.h"
#include "rtl/ekf/ref/ekf_engine_ref.h"
#include "rtl/ekf/ref/ekf_keys.h"
#include "core/config.h"
#include "core/tracer.h"

namespace rvp {

struct EkfOperation {
    std::uint32_t op = 0, n = 0, slot = 0;
    sc_core::sc_time start;          // firmware wrote CTRL.START
    sc_core::sc_time done;           // last write in the store, interrupt raised
    std::uint64_t cycles = 0;        // engine clocks, stalls included (the CYCLES register)
    std::uint64_t stall_cycles = 0;  // clocks the engine waited for its store
    nlohmann::ordered_json to_json() const;
};

class EkfEngine : public RegisterDevice {
public:
    static const std::vector<RegisterSpec>& register_table();
#define RVP_REGS_FILE "models/ekf/ekf_regs.def"
#include "models/common/register_offsets.inc"
#undef RVP_REGS_FILE

    // The keys of model "ekf": the filter's and the engine's (rtl/ekf/ref/ekf_keys.h) and the DMA
    // limits of the store in DDR2.
    static config::ModelSpec config_spec();

private:
    DmaSettings dma_settings_;  // before `dma`: the port is built from it

public:
    // The store in DDR2 (ekf.sigma = ddr2): the port's socket binds to a DDR2 controller port.
    DmaPort dma;
    // EKF_BRAM: the on-chip store as the CPU sees it (offsets into the window; DMI and debug access).
    tlm_utils::simple_target_socket<EkfEngine> bram;

    SC_HAS_PROCESS(EkfEngine);
    // `cfg` is model "ekf". `ddr2` (CPU view) is the window a DDR2 store must lie in;
    // [bram_base, +bram_size) is EKF_BRAM's window (CPU view). Throws InputError when a store of
    // 3 + 3 * ekf.max_landmarks rows does not fit the window with ekf.sigma = bram.
    EkfEngine(sc_core::sc_module_name name, const config::Section& cfg, RunControl& run, const MemoryWindow& ddr2,
              std::uint64_t bram_base, std::uint64_t bram_size);
    ~EkfEngine() override;

    std::function<void(bool)> irq;  // level, to the interrupt controller

    std::uint8_t* bram_data() { return reinterpret_cast<std::uint8_t*>(bram_words_.data()); }
    std::uint64_t bram_size() const { return 4ull * bram_words_.size(); }
    bool sigma_in_bram() const { return sigma_in_bram_; }

    const std::vector<EkfOperation>& operations() const { return operations_; }
    nlohmann::ordered_json metrics() const;
    // Speed report only: wall time spent from START to DONE (which includes whatever else the VP
    // simulated meanwhile) and the engine clocks run in it.
    nlohmann::ordered_json host_metrics() const;
    // Timeline trace (frame level): one span per operation, START to DONE; nullptr = off.
    void set_tracer(trace::Tracer* tracer);

private:
    void sequencer();  // SC_THREAD: one operation per START
    void reset_state() override;
    void control_write(std::uint32_t value);
    void status_write(std::uint32_t value);
    void refuse(const std::string& why);
    void update_irq();
    ekf::EngineCommand latch_command();
    void load_association_row(std::uint32_t value);
    // OP 3: the association unit over the store; false when it was refused. publish_association
    // puts a finished one's result in the ASSOC_* registers.
    bool run_association(const ekf::EngineCommand& engine_cmd, std::uint64_t store_address, EkfOperation& record,
                         ekf::AssocResult& result);
    void publish_association(const ekf::AssocResult& result);

    void bram_b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
    bool bram_get_dmi(tlm::tlm_generic_payload& trans, tlm::tlm_dmi& dmi);
    unsigned bram_debug(tlm::tlm_generic_payload& trans);

    RunControl& run_;
    ekf::EngineModel backend_kind_;
    bool sigma_in_bram_;
    std::uint32_t max_landmarks_;
    sc_core::sc_time period_;
    std::uint64_t bram_base_;
    std::vector<std::uint32_t> bram_words_;  // little-endian host: byte view = the CPU's view

    ekf::DmaLink link_;
    std::unique_ptr<ekf::StorePort> port_;
    std::unique_ptr<ekf::EkfBackend> backend_;

    bool busy_ = false, done_ = false, error_ = false, irq_enable_ = false;
    sc_core::sc_event start_event_;
    std::uint64_t epoch_ = 0;  // counts resets; an operation begun before one is abandoned
    bool draining_ = false;    // the sequencer is in an operation's engine run
    bool restart_ = false;     // START arrived while an abandoned operation was still draining
    std::vector<EkfOperation> operations_;
    std::vector<ekf::AssocRow> assoc_table_ = std::vector<ekf::AssocRow>(ekf::kAssocMaxLandmarks);
    std::uint64_t refused_ = 0;
    double host_seconds_ = 0;

    trace::Tracer* tracer_ = nullptr;
    trace::Track trace_track_;
};

}  // namespace rvp
