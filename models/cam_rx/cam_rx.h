// cam_rx: the capture DMA behind one camera's DVP port. It packs each active line's bytes into
// bursts of `burst` bytes, holds them in a FIFO of `fifo_depth` bytes and writes them through its
// own TLM initiator socket into a ring of frame buffers in DDR2 (BUF_ADDR0.., `buffers` of them).
//
// A burst's write is issued when its last byte has arrived (line start + bytes x byte period) and
// the previous write has completed (one write in flight, as on a single write channel). If the FIFO
// would hold more than `fifo_depth` bytes before a write completes, the frame is DROPPED: counted
// (DROPPED_COUNT, metrics), never reported done, and capture resumes at the next VSYNC into the same
// buffer. A write outside DDR2 or answered with an error stops the capture with STATUS.ERROR,
// ERROR_ADDR / ERROR_CODE and a log line naming the address; the run goes on.
//
// Addresses in registers are CPU-view (0x8xxxxxxx); the DMA port turns them into offsets into the
// memory window the platform gives (DDR2's row of the address map).
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/common/dma_port.h"
#include "models/common/register_device.h"
#include "models/ov7720/dvp_sink.h"
#include "core/tracer.h"
#include "core/config.h"

namespace rvp {

// One captured (or attempted) frame, for latency reports.
struct CaptureRecord {
    enum class Outcome { Done, Dropped, Error };
    std::uint64_t camera_frame = 0;    // the camera's frame index
    unsigned buffer = 0;               // ring index
    std::uint64_t address = 0;         // buffer address (CPU view)
    sc_core::sc_time frame_start;      // VSYNC
    sc_core::sc_time last_dvp_byte;    // end of the last byte's period on the DVP bus
    sc_core::sc_time last_write_done;  // completion of the frame's last write
    sc_core::sc_time write_wait;       // sum over writes of (accepted - issued)
    std::uint64_t bytes = 0, bursts = 0;
    Outcome outcome = Outcome::Done;
};
const char* outcome_name(CaptureRecord::Outcome outcome);

class CamRx : public RegisterDevice, public DvpSink {
public:
    static constexpr unsigned max_buffers = 8;
    enum ErrorCode : std::uint32_t { NoError = 0, OutsideDdr2 = 1, BusError = 2, LineTooLong = 3 };

    static config::ModelSpec config_spec(const std::string& name);  // cam_rx_left / cam_rx_right
    static const std::vector<RegisterSpec>& register_table();
#define RVP_REGS_FILE "models/cam_rx/cam_rx_regs.def"
#include "models/common/register_offsets.inc"
#undef RVP_REGS_FILE

    SC_HAS_PROCESS(CamRx);
    // `ddr2` (CPU view) is the window the frame buffers must lie in.
    CamRx(sc_core::sc_module_name name, const config::Section& cfg, const MemoryWindow& ddr2);

private:
    DmaSettings dma_settings_;  // before `memory`: the port is built from it

public:
    // Bursts of cam_rx.burst, one write in flight, a FIFO of cam_rx.fifo_depth (or the cam_rx.dma
    // preset's: simple = two bursts).
    DmaPort memory;
    std::function<void(bool)> irq;  // level

    // DvpSink
    bool frame_start(std::uint64_t index, const sc_core::sc_time& at) override;
    void line(int y, const std::uint8_t* bytes, std::size_t count, const sc_core::sc_time& first_byte,
              const sc_core::sc_time& byte_period) override;
    void frame_end(std::uint64_t index, const sc_core::sc_time& at) override;

    const std::vector<CaptureRecord>& records() const { return records_; }
    nlohmann::ordered_json metrics() const;
    // Timeline trace: captured, dropped and failed frames (frame level), write bursts (command
    // level); nullptr = off. Before sc_start.
    void set_tracer(trace::Tracer* tracer);

private:
    struct Burst {
        std::uint64_t frame = 0;    // capture sequence number
        bool end_of_frame = false;  // marker: the frame's last byte has arrived
        std::uint64_t address = 0;  // CPU view
        std::vector<std::uint8_t> data;
        sc_core::sc_time first_arrival, arrival, byte_period;  // first / last byte in
    };
    void worker();  // SC_THREAD: issues the writes
    void control(std::uint32_t value);
    std::uint32_t status() const;
    void reset_state() override;
    void fault(ErrorCode code, std::uint64_t address, const std::string& why, std::uint64_t seq);
    void drop(const std::string& why);
    void finish_frame(const sc_core::sc_time& at);
    void update_irq();
    std::uint64_t fifo_bytes_at(const sc_core::sc_time& t) const;
    void sync_to(const sc_core::sc_time& t);

    unsigned ring_size_;
    std::deque<Burst> queue_;
    sc_core::sc_event kick_;
    sc_core::sc_time channel_free_, horizon_;
    // Capture state: the frame being received (capturing_) and the one the writes belong to.
    bool capturing_ = false;
    std::uint64_t capture_seq_ = 0;  // sequence number of the frame being received
    bool active_aborted_ = false;    // the worker's current frame was dropped or faulted
    std::uint64_t aborted_seq_ = ~0ull;
    std::uint64_t first_live_seq_ = 0;  // frames with a lower sequence number began before a reset
    bool abandoned(std::uint64_t seq) const { return seq < first_live_seq_; }
    unsigned next_buffer_ = 0;
    bool error_ = false;
    std::uint32_t sticky_ = 0;
    bool irq_level_ = false;
    std::vector<CaptureRecord> records_;
    std::size_t current_record_ = 0;  // index in records_ of the frame being received
    std::uint64_t frames_done_ = 0, frames_dropped_ = 0, frames_skipped_ = 0, errors_ = 0, bytes_written_ = 0,
                  bursts_ = 0;
    std::uint64_t max_fifo_bytes_ = 0;

    trace::Tracer* tracer_ = nullptr;
    trace::Track trace_frames_;
    trace::LevelCounter trace_fifo_;  // transaction level
};

}  // namespace rvp
