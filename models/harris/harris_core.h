// The Harris corner core as the SoC sees it: registers for the firmware, a read DMA that streams the
// frame (or the intermediate store) from DDR2 into the pipeline, write DMAs for the store, the corner
// map and the corner list, and a done interrupt. Inside, a HarrisBackend (the Verilated RTL or the
// TLM model) is clocked in batches; SystemC time advances once per batch, and when the read DMA is
// late the pipeline stands still (a stall, attributed to the DDR2's reason for the delay).
//
// Every run leaves a HarrisRun record whose stage durations sum exactly to its span, start to the
// firmware's acknowledgement; vp/platform/corner_latency builds the per-frame report from them.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <systemc>
#include <tlm>

#include "models/common/dma_port.h"
#include "models/common/register_device.h"
#include "core/run_control.h"
#include "models/harris/harris_backend.h"
#include "rtl/harris/ref/harris_keys.h"
#include "core/config.h"
#include "core/tracer.h"

namespace rvp {

// Why the pipeline waited for DDR2 (the read it waited for, or the write queue that was full): the
// parts of the DDR2's own breakdown (Ddr2AccessInfo). Access (CAS latency, data, read path) stays last:
// it takes what proportional charging leaves over.
enum class Ddr2WaitReason { Arbitration, Refresh, RowMiss, FrontEnd, FifoFull, Turnaround, Access };
inline constexpr std::size_t kDdr2WaitReasons = 7;
const char* ddr2_wait_reason_name(Ddr2WaitReason reason);

struct HarrisRun {
    std::uint32_t frame_addr = 0;
    int width = 0, height = 0;
    sc_core::sc_time start;         // firmware wrote CTRL.START
    sc_core::sc_time done;          // results in DDR2, interrupt raised
    sc_core::sc_time acknowledged;  // firmware cleared STATUS.DONE
    bool acknowledged_yet = false;
    std::uint64_t cycles = 0;        // all passes, stalls included
    std::uint64_t stall_cycles = 0;  // clocks the pipeline waited for DDR2
    std::uint64_t pixels = 0;        // width x height per pass, summed
    std::uint64_t corners = 0;
    // Stages (they sum to done - start): pipeline work only; waits are under ddr2_wait.
    sc_core::sc_time stage1, intermediate_store, stage2, nms, result_write;
    std::array<sc_core::sc_time, kDdr2WaitReasons> ddr2_wait{};
    sc_core::sc_time interrupt_to_firmware() const { return acknowledged - done; }
    nlohmann::ordered_json to_json() const;
};

class HarrisCore : public RegisterDevice {
public:
    static const std::vector<RegisterSpec>& register_table();
#define RVP_REGS_FILE "models/harris/harris_regs.def"
#include "models/common/register_offsets.inc"
#undef RVP_REGS_FILE

    // The keys of model "harris": the core's (rtl/harris/ref/harris_keys.h) and its DMA limits.
    static config::ModelSpec config_spec();

    // The DMA engines' limits by preset (harris.dma). pipelined, as modelled so far: 64-byte bursts,
    // one read in flight, a 4 KiB read-ahead FIFO (one RAMB36). simple: one 64-byte burst buffered.
    static constexpr DmaPort::Limits kDmaPipelined{64, 1, 4096};
    static constexpr DmaPort::Limits kDmaSimple{64, 1, 64, 1};
    static constexpr unsigned kMaxOutstanding = 16;

private:
    DmaSettings dma_settings_;  // before `dma`: the port is built from it

public:
    // The DMA engines' port onto DDR2 (its socket binds to a DDR2 controller port).
    DmaPort dma;

    SC_HAS_PROCESS(HarrisCore);
    // `cfg` is model "harris"; `ddr2` (CPU view) is the window every buffer must lie in.
    HarrisCore(sc_core::sc_module_name name, const config::Section& cfg, RunControl& run, const MemoryWindow& ddr2);

    std::function<void(bool)> irq;  // level, to the interrupt controller

    const std::vector<HarrisRun>& runs() const { return runs_; }
    nlohmann::ordered_json metrics() const;
    // One line per run that found fewer corners than harris.min_corners (none when it is 0).
    std::vector<std::string> low_corner_warnings() const;
    // Speed report only (the report's `host` section): wall time spent from START to DONE, which
    // includes whatever else the VP simulated meanwhile, and the core clocks run in it.
    nlohmann::ordered_json host_metrics() const;
    // Timeline trace: each run with its stages as spans and the firmware's acknowledgement (frame
    // level), the pipeline's DDR2 stalls (transaction level); nullptr = off. Before sc_start.
    void set_tracer(trace::Tracer* tracer);

    // Which clocks `--wave harris[:window]` dumps: those of runs first..last (counted from 0 in start
    // order, refused runs not counted), or those with a clock edge in [first, last] ps of simulated time.
    struct WaveWindow {
        bool by_run = true;
        std::uint64_t first = 0, last = UINT64_MAX;
    };
    // Records an FST waveform of the Verilated core into `fst_path` (harris.model must be rtl: the
    // TLM backend has no signals). Before sc_start. Throws InputError naming harris.model otherwise.
    void record_wave(const std::string& fst_path, const WaveWindow& window);
    // With record_wave: clock edges of the core that fell in the window (0: the FST holds no cycle).
    std::uint64_t wave_edges() const { return wave_edges_; }

private:
    struct Buffer {
        DmaPort::Source source;
        std::uint64_t bytes;
    };
    // The registers of one run, read once when it starts: a firmware write during the run does not
    // change it (as on a core that latches its configuration at START).
    struct Job {
        int width = 0, height = 0;
        harris::HarrisParams params;
        std::uint64_t frame = 0, store = 0, map = 0, corners = 0;
        std::uint32_t corner_max = 0;
    };
    struct BurstWait {
        std::size_t end_byte;
        std::array<sc_core::sc_time, kDdr2WaitReasons> split;
    };

    void sequencer();  // SC_THREAD: runs the passes of each started frame
    void read_dma();   // one per outstanding read: streams the current pass's input into input_
    void reset_state() override;
    void control_write(std::uint32_t value);
    void status_write(std::uint32_t value);
    bool refuse(const std::string& why);  // bad register values: STATUS.ERROR, no run
    bool check_buffers(const std::vector<Buffer>& buffers);
    void run_pass(harris::Pass pass, const DmaPort::Source& input, sc_core::sc_time period, const Job& job,
                  HarrisRun& record);
    // Writes the whole bursts of `bytes` past `written` (all of it if `flush`); returns the time the
    // memory held the DMA up (a full write queue).
    sc_core::sc_time write_out(std::vector<std::uint8_t>& bytes, std::size_t& written, const DmaPort::Source& base,
                               bool flush);
    // One DMA transaction; on a bus error ends the run (exit 3) and returns false.
    bool transfer(tlm::tlm_command command, const DmaPort::Source& source, std::uint64_t address, std::uint8_t* data,
                  unsigned length, std::array<sc_core::sc_time, kDdr2WaitReasons>* split);
    bool peek(const DmaPort::Source& source, std::vector<std::uint8_t>& bytes);  // debug read, for the TLM backend
    void update_irq();
    void count_wave_edges(const sc_core::sc_time& first_edge, const sc_core::sc_time& period, std::uint64_t cycles);
    sc_core::sc_time clock_ceil(const sc_core::sc_time& t, const sc_core::sc_time& period) const;

    RunControl& run_;
    std::unique_ptr<harris::HarrisBackend> backend_;
    harris::Backend backend_kind_;
    config::Origin backend_origin_;
    int min_corners_;
    std::optional<WaveWindow> wave_;
    std::uint64_t wave_edges_ = 0;
    bool store_onchip_;
    sc_core::sc_time stage1_period_, stage2_period_;

    bool busy_ = false, done_ = false, error_ = false, overflow_ = false, irq_enable_ = false;
    sc_core::sc_event start_event_;
    std::uint64_t epoch_ = 0;  // counts resets; a run begun before one is abandoned
    bool draining_ = false;    // the sequencer is in a run's passes
    bool restart_ = false;     // START arrived while an abandoned run was still draining
    std::vector<HarrisRun> runs_;

    // The pass being streamed: input_ fills from the front as the read DMA's bursts arrive.
    std::vector<std::uint8_t> input_;
    DmaPort::Source input_source_;  // the register that gave the pass's input, and its value
    std::size_t input_arrived_ = 0, input_consumed_ = 0;
    // The readers take bursts in address order (read_issued_ bytes handed out so far) but may finish
    // out of order; input_arrived_ grows over the bursts finished without a gap.
    std::size_t read_issued_ = 0;
    std::vector<std::optional<BurstWait>> bursts_done_;  // by burst index, until input_arrived_ passes it
    std::size_t bursts_arrived_ = 0;                     // bursts below input_arrived_
    std::deque<BurstWait> burst_waits_;                  // DDR2 reasons of bursts not consumed yet
    sc_core::sc_event read_start_, input_arrived_event_, input_consumed_event_;
    bool reading_ = false;

    double host_seconds_ = 0;
    double host_cpu_seconds_ = 0;
    std::uint64_t runs_refused_ = 0, bursts_read_ = 0, bursts_written_ = 0;
    unsigned reads_in_flight_ = 0, max_reads_in_flight_ = 0;

    // Tracing (null: off). A run's stage spans are kept until the run ends, then written after the
    // run's own span (the viewer nests them under it).
    struct StageSpan {
        const char* name;
        sc_core::sc_time start, end;
    };
    void trace_pass(harris::Pass pass, const HarrisRun& before, const HarrisRun& after,
                    const sc_core::sc_time& pass_start, const sc_core::sc_time& drain_start);
    void trace_stall(const sc_core::sc_time& start, const sc_core::sc_time& end,
                     const std::array<sc_core::sc_time, kDdr2WaitReasons>& split, bool write_queue_full);
    trace::Tracer* tracer_ = nullptr;
    bool trace_stalls_ = false;
    trace::Track trace_runs_, trace_acks_, trace_stalls_track_;
    std::vector<StageSpan> trace_stages_;
    trace::LevelCounter trace_write_queue_, trace_read_ahead_;  // transaction, command level
};

}  // namespace rvp
