#include "models/cam_rx/cam_rx.h"

#include <algorithm>
#include <cstdio>

#include "core/input_error.h"
#include "core/log.h"

namespace rvp {

namespace {
#define RVP_REGS_FILE "models/cam_rx/cam_rx_regs.def"
#include "models/common/register_fields.inc"
#undef RVP_REGS_FILE

std::string hex(std::uint64_t v) {
    char b[24];
    std::snprintf(b, sizeof b, "0x%08llX", static_cast<unsigned long long>(v));
    return b;
}

// The registers a frame buffer's address comes from, for fault reports.
constexpr const char* kBufferRegisters[CamRx::max_buffers] = {"BUF_ADDR0", "BUF_ADDR1", "BUF_ADDR2", "BUF_ADDR3",
                                                              "BUF_ADDR4", "BUF_ADDR5", "BUF_ADDR6", "BUF_ADDR7"};
DmaPort::Source buffer_source(const CaptureRecord& rec) { return {kBufferRegisters[rec.buffer], rec.address}; }
}  // namespace

const char* outcome_name(CaptureRecord::Outcome outcome) {
    switch (outcome) {
    case CaptureRecord::Outcome::Done: return "done";
    case CaptureRecord::Outcome::Dropped: return "dropped";
    case CaptureRecord::Outcome::Error: return "error";
    }
    return "?";
}

config::ModelSpec CamRx::config_spec(const std::string& name) {
    using config::Kind;
    return {name,
            "Camera capture DMA: DVP bytes -> bursts -> ring of DDR2 frame buffers",
            {{"burst", Kind::Size, "64B", "4B", "4KiB", {}, "Bytes per write burst"},
             {"fifo_depth",
              Kind::Size,
              "2KiB",
              "128B",
              "1MiB",
              {},
              "Line FIFO between the DVP port and the bus (2 KiB = one RAMB36); at least 2 bursts"},
             {"buffers", Kind::Integer, "4", "1", "8", {}, "Frame buffers in the ring (BUF_ADDR0..)"},
             dma_preset_key("a FIFO of fifo_depth, default 2 KiB, writes posted unlimited",
                            "a FIFO of two bursts: one filling from the DVP port while the other is written, "
                            "1 write in flight"),
             dma_write_queue_key("write_queue", "unlimited", "1")}};
}

namespace {
// Both presets write bursts of cam_rx.burst, one at a time; they differ in the FIFO.
DmaSettings cam_rx_dma_settings(const config::Section& cfg) {
    const auto burst = static_cast<unsigned>(cfg.size_bytes("burst"));
    DmaSettings s =
        dma_settings(cfg, {"burst", nullptr, "fifo_depth", "write_queue"},
                     {burst, 1, cfg.size_bytes("fifo_depth"), DmaPort::kUnlimitedWrites}, {burst, 1, 2ull * burst, 1});
    if (s.limits.queue_bytes < 2ull * s.limits.burst_bytes)
        throw InputError(s.queue.where() + ": " + s.queue_name + " (" + std::to_string(s.limits.queue_bytes) +
                         " B) must hold at least two bursts of " + cfg.model() + ".burst (" +
                         std::to_string(s.limits.burst_bytes) + " B, " + cfg.origin("burst").where() + ")");
    return s;
}
}  // namespace

const std::vector<RegisterSpec>& CamRx::register_table() {
#define RVP_REGS_FILE "models/cam_rx/cam_rx_regs.def"
    static const std::vector<RegisterSpec> table = {
#include "models/common/register_specs.inc"
    };
#undef RVP_REGS_FILE
    return table;
}

CamRx::CamRx(sc_core::sc_module_name name, const config::Section& cfg, const MemoryWindow& ddr2)
    : RegisterDevice(name, register_table()),
      dma_settings_(cam_rx_dma_settings(cfg)),
      memory("memory", this->name(), ddr2, dma_settings_.limits),
      ring_size_(static_cast<unsigned>(cfg.integer("buffers"))) {
    // CTRL starts capturing and IRQ_ACK clears status: writes a debugger must not trigger.
    registers.on_write(CTRL, [this](std::uint32_t v) { control(v); });
    registers.on_read(
        STATUS, [this] { return status(); }, RegisterBank::side_effect_free);
    registers.on_write(IRQ_ACK, [this](std::uint32_t v) {
        sticky_ &= ~(v & (IRQ_ACK_DONE | IRQ_ACK_DROPPED | IRQ_ACK_ERROR));
        update_irq();
    });
    registers.on_read(
        BUF_COUNT, [this] { return ring_size_; }, RegisterBank::side_effect_free);
    SC_THREAD(worker);
}

void CamRx::control(std::uint32_t value) {
    const std::uint32_t old = registers.value(CTRL);
    registers.value(CTRL) = value & (CTRL_ENABLE | CTRL_IRQ_EN | CTRL_SINGLE);
    if (!(old & CTRL_ENABLE) && (value & CTRL_ENABLE)) {
        next_buffer_ = 0;
        error_ = false;
    }
    update_irq();
}

std::uint32_t CamRx::status() const {
    std::uint32_t s = sticky_;
    if (capturing_ || (!queue_.empty() && !abandoned(queue_.back().frame))) s |= STATUS_BUSY;
    return s;
}

void CamRx::reset_state() {
    // Frames begun before the reset are abandoned: the worker discards their queued bursts (a write
    // in flight on the bus completes, its buffer stays in the queue until then) and end markers.
    first_live_seq_ = records_.size();
    memory.reset();
    capturing_ = false;
    next_buffer_ = 0;
    error_ = false;
    sticky_ = 0;
    update_irq();
}

void CamRx::update_irq() {
    const bool level =
        (registers.value(CTRL) & CTRL_IRQ_EN) && (sticky_ & (STATUS_DONE | STATUS_DROPPED | STATUS_ERROR));
    if (level == irq_level_) return;
    irq_level_ = level;
    if (irq) irq(level);
}

bool CamRx::frame_start(std::uint64_t index, const sc_core::sc_time& at) {
    capturing_ = false;
    const std::uint32_t ctrl = registers.value(CTRL);
    if (!(ctrl & CTRL_ENABLE) || error_) {
        ++frames_skipped_;
        return false;
    }
    const unsigned buffer = next_buffer_ % ring_size_;
    CaptureRecord rec;
    rec.camera_frame = index;
    rec.buffer = buffer;
    rec.address = registers.value(BUF_ADDR0 + 4 * buffer);
    rec.frame_start = at;
    records_.push_back(rec);
    capture_seq_ = records_.size() - 1;
    capturing_ = true;
    next_buffer_ = (buffer + 1) % ring_size_;
    if (ctrl & CTRL_SINGLE) registers.value(CTRL) = ctrl & ~CTRL_ENABLE;
    // The buffer's first byte: a buffer running past the end faults at its first write outside.
    if (!memory.check(buffer_source(rec), rec.address, 1))
        fault(OutsideDdr2, rec.address, memory.fault().what, capture_seq_);
    return true;
}

void CamRx::line(int y, const std::uint8_t* bytes, std::size_t count, const sc_core::sc_time& first_byte,
                 const sc_core::sc_time& byte_period) {
    if (!capturing_ || aborted_seq_ == capture_seq_) return;
    CaptureRecord& rec = records_[capture_seq_];
    const std::uint32_t stride = registers.value(LINE_STRIDE);
    if (count > stride) {
        fault(LineTooLong, rec.address,
              "line of " + std::to_string(count) + " bytes is longer than LINE_STRIDE (" + std::to_string(stride) + ")",
              capture_seq_);
        return;
    }
    const std::uint64_t base = rec.address + static_cast<std::uint64_t>(y) * stride;
    for (std::size_t offset = 0; offset < count;) {
        const std::size_t n = memory.burst_at(offset, count);
        Burst b;
        b.frame = capture_seq_;
        b.address = base + offset;
        b.data.assign(bytes + offset, bytes + offset + n);
        b.first_arrival = first_byte + byte_period * static_cast<double>(offset);
        b.arrival = first_byte + byte_period * static_cast<double>(offset + n);
        b.byte_period = byte_period;
        queue_.push_back(std::move(b));
        offset += n;
    }
    rec.last_dvp_byte = first_byte + byte_period * static_cast<double>(count);
    horizon_ = std::max(horizon_, rec.last_dvp_byte);
    kick_.notify(sc_core::SC_ZERO_TIME);
}

void CamRx::frame_end(std::uint64_t, const sc_core::sc_time& at) {
    if (!capturing_) return;
    capturing_ = false;
    if (aborted_seq_ == capture_seq_) return;
    Burst marker;
    marker.frame = capture_seq_;
    marker.end_of_frame = true;
    marker.arrival = at;
    queue_.push_back(std::move(marker));
    kick_.notify(sc_core::SC_ZERO_TIME);
}

void CamRx::sync_to(const sc_core::sc_time& t) {
    if (t > sc_core::sc_time_stamp()) wait(t - sc_core::sc_time_stamp());
}

std::uint64_t CamRx::fifo_bytes_at(const sc_core::sc_time& t) const {
    std::uint64_t bytes = 0;
    for (const Burst& b : queue_) {
        if (b.end_of_frame || b.frame == aborted_seq_) continue;
        if (t <= b.first_arrival) break;  // later bursts arrive later still
        const std::uint64_t in = static_cast<std::uint64_t>((t - b.first_arrival) / b.byte_period);
        bytes += std::min<std::uint64_t>(in, b.data.size());
    }
    return bytes;
}

void CamRx::fault(ErrorCode code, std::uint64_t address, const std::string& why, std::uint64_t seq) {
    ++errors_;
    sticky_ |= STATUS_ERROR;
    registers.value(ERROR_ADDR) = static_cast<std::uint32_t>(address);
    registers.value(ERROR_CODE) = code;
    registers.value(CTRL) &= ~CTRL_ENABLE;
    error_ = true;
    records_[seq].outcome = CaptureRecord::Outcome::Error;
    if (tracer_)
        tracer_->instant(trace_frames_, "error", sc_core::sc_time_stamp())
            .arg("frame", records_[seq].camera_frame)
            .arg("code", static_cast<unsigned>(code))
            .arg_hex("address", address);
    aborted_seq_ = seq;
    if (seq == capture_seq_) capturing_ = false;
    log::error(basename(), "capture fault at " + hex(address) + ": " + why + "; capture stopped (STATUS.ERROR)");
    update_irq();
}

void CamRx::drop(const std::string& why) {
    const std::uint64_t seq = queue_.front().frame;
    CaptureRecord& rec = records_[seq];
    rec.outcome = CaptureRecord::Outcome::Dropped;
    aborted_seq_ = seq;
    ++frames_dropped_;
    ++registers.value(DROPPED_COUNT);
    sticky_ |= STATUS_DROPPED;
    // The dropped frame's buffer is reused by the next frame, unless that one has begun already.
    if (seq == records_.size() - 1) next_buffer_ = rec.buffer;
    log::warning(basename(), "camera frame " + std::to_string(rec.camera_frame) + " dropped: " + why);
    if (trace_fifo_) trace_fifo_.sample(sc_core::sc_time_stamp(), 0);  // the frame's bytes are discarded
    if (tracer_)
        tracer_->span(trace_frames_, "dropped", rec.frame_start, sc_core::sc_time_stamp())
            .arg("frame", rec.camera_frame)
            .arg("buffer", rec.buffer)
            .arg("why", why);
    update_irq();
}

void CamRx::finish_frame(const sc_core::sc_time&) {
    const Burst& marker = queue_.front();
    CaptureRecord& rec = records_[marker.frame];
    if (rec.outcome != CaptureRecord::Outcome::Done) return;
    ++frames_done_;
    ++registers.value(FRAME_COUNT);
    registers.value(LAST_BUFFER) = rec.buffer;
    registers.value(FRAME_BYTES) = static_cast<std::uint32_t>(rec.bytes);
    sticky_ |= STATUS_DONE;
    update_irq();
    if (trace_fifo_) trace_fifo_.sample(sc_core::sc_time_stamp(), 0);  // the frame's last byte is written
    if (tracer_)                                                       // VSYNC to the frame's last write in DDR2
        tracer_->span(trace_frames_, "capture", rec.frame_start, rec.last_write_done)
            .arg("frame", rec.camera_frame)
            .arg("buffer", rec.buffer)
            .arg_hex("address", rec.address)
            .arg("bytes", rec.bytes)
            .arg("bursts", rec.bursts)
            .arg_us("write_wait_us", rec.write_wait);
}

void CamRx::worker() {
    for (;;) {
        while (queue_.empty()) wait(kick_);
        Burst& b = queue_.front();
        if (b.frame == aborted_seq_ || abandoned(b.frame)) {
            queue_.pop_front();
            continue;
        }
        if (b.end_of_frame) {
            // Frame done when its last byte is in and its last write has completed.
            sync_to(std::max(b.arrival, channel_free_));
            finish_frame(sc_core::sc_time_stamp());
            queue_.pop_front();
            continue;
        }
        const std::uint64_t frame = b.frame;
        const std::uint64_t address = b.address;
        const sc_core::sc_time issue = std::max({b.arrival, channel_free_, sc_core::sc_time_stamp()});
        const unsigned length = static_cast<unsigned>(b.data.size());
        sc_core::sc_time delay = issue - sc_core::sc_time_stamp();
        const DmaPort::Result result = memory.transfer(tlm::TLM_WRITE_COMMAND, buffer_source(records_[frame]), address,
                                                       b.data.data(), length, delay);
        const sc_core::sc_time done = sc_core::sc_time_stamp() + delay;
        if (abandoned(frame)) {  // the device was reset while the write was on the bus
            channel_free_ = done;
            queue_.pop_front();
            continue;
        }
        if (!result) {
            // At the write's issue when it never left (outside DDR2), at its answer otherwise.
            sync_to(done);
            fault(memory.fault().kind == DmaPort::FaultKind::Outside ? OutsideDdr2 : BusError, address,
                  memory.fault().what, frame);
            continue;
        }
        channel_free_ = done;
        CaptureRecord& rec = records_[frame];
        rec.write_wait += done - issue;
        rec.last_write_done = done;
        rec.bytes += length;
        ++rec.bursts;
        ++bursts_;
        bytes_written_ += length;
        // Bytes arriving before `done` belong to lines the camera announces by then.
        if (done > horizon_) sync_to(done);
        const std::uint64_t held = fifo_bytes_at(done);
        max_fifo_bytes_ = std::max(max_fifo_bytes_, held);
        if (trace_fifo_) trace_fifo_.sample(done, held);
        if (held > memory.limits().queue_bytes && aborted_seq_ != frame) {
            sync_to(done);
            drop("the FIFO would hold " + std::to_string(held) + " bytes (depth " +
                 std::to_string(memory.limits().queue_bytes) + ") before the write to " + hex(address) + " completed");
        }
        queue_.pop_front();
    }
}

void CamRx::set_tracer(trace::Tracer* tracer) {
    tracer_ = tracer;
    if (tracer_) trace_frames_ = tracer_->track(basename(), "frames");
    // Transaction level: the FIFO's fill as each write completes (what the drop decision looks at).
    if (tracer_ && tracer_->at(trace::Level::Transaction))
        trace_fifo_ = trace::LevelCounter(*tracer_, trace_frames_, "fifo", "bytes");
    // Command level only: at transaction level the DDR2 track of this initiator shows the same writes.
    memory.trace_bursts(tracer_, basename());
}

nlohmann::ordered_json CamRx::metrics() const {
    nlohmann::ordered_json frames = nlohmann::ordered_json::array();
    for (const CaptureRecord& r : records_)
        frames.push_back({{"camera_frame", r.camera_frame},
                          {"buffer", r.buffer},
                          {"address", r.address},
                          {"outcome", outcome_name(r.outcome)},
                          {"frame_start_s", r.frame_start.to_seconds()},
                          {"last_dvp_byte_s", r.last_dvp_byte.to_seconds()},
                          {"last_write_done_s", r.last_write_done.to_seconds()},
                          {"write_wait_s", r.write_wait.to_seconds()},
                          {"bytes", r.bytes},
                          {"bursts", r.bursts}});
    nlohmann::ordered_json m = {{"frames_done", frames_done_},
                                {"frames_dropped", frames_dropped_},
                                {"frames_skipped", frames_skipped_},
                                {"errors", errors_},
                                {"bytes_written", bytes_written_},
                                {"bursts", bursts_},
                                {"max_fifo_bytes", max_fifo_bytes_},
                                {"fifo_depth", memory.limits().queue_bytes},
                                {"burst_bytes", memory.limits().burst_bytes},
                                {"buffers", ring_size_},
                                {"records", frames}};
    // A limited write queue only: reports of the unlimited (pipelined) engine stay as they were.
    if (memory.limits().write_queue != DmaPort::kUnlimitedWrites) {
        m["write_queue"] = memory.limits().write_queue;
        m["max_writes_in_flight"] = memory.max_writes_in_flight();
    }
    return m;
}

}  // namespace rvp
