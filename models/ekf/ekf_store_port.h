// The EKF engine's memory port onto its state store, for the two placements (ekf.sigma):
//
// - BramStorePort: the on-chip store, a dual-port block RAM: one read and one write per clock, read
//   data the clock after the request. It never makes the engine wait.
// - Ddr2StorePort: the store in DDR2, through the device's DMA initiator. Reads come in 64-byte lines
//   fetched ahead of the engine in the order of its address generator (store_traffic()), several
//   lines in flight, each a TLM read whose return (or annotated delay) says when it arrives; the
//   engine stalls when the word it asks for has not arrived. Writes merge into 64-byte posted bursts.
//
// The device clocks the engine in batches. Before each batch it asks the port how many clocks the
// engine can run without needing data that has not arrived (safe_clocks); after it, the port posts
// the merged writes and refills its read-ahead (after_batch). Inside a batch the port's view of
// what has arrived is frozen at the batch's start, so a line is used from the first batch that
// starts after it arrived.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <string>
#include <unordered_map>
#include <vector>

#include <systemc>
#include <tlm>

#include "models/common/dma_port.h"
#include "core/run_control.h"
#include "rtl/ekf/ref/ekf_engine_ref.h"
#include "rtl/ekf/rtl_model/ekf_rtl.h"

namespace rvp::ekf {

class StorePort : public EkfRtlMemory {
public:
    // Prepares for one operation on the store of `capacity` rows at `store_address` (CPU view for
    // DDR2, bytes into the on-chip window for BRAM) whose reads and writes are `traffic`, in order
    // (store_traffic() of an engine operation, assoc_store_traffic() of an association).
    virtual void begin(std::uint32_t capacity, const std::vector<StoreSpan>& traffic, std::uint64_t store_address) = 0;
    // Clocks the engine can run from now without asking for a word that has not arrived, at most `cap`;
    // 0 when the next word it will read is still on its way. Refreshes the port's view of arrivals.
    virtual std::uint64_t safe_clocks(std::uint64_t cap) = 0;
    // Waits (SystemC time) until the word the engine waits for has arrived.
    virtual void wait_for_data() = 0;
    // Posts the writes merged so far and refills the read-ahead; returns the time a full memory
    // queue held the DMA up (the engine stands still meanwhile). Call from the device's thread.
    virtual sc_core::sc_time after_batch() = 0;
    // Ends the operation: flushes the last writes (returns the time that took).
    virtual sc_core::sc_time finish() = 0;
    // Engine reads served a value the engine itself wrote earlier in the same operation.
    std::uint64_t forwarded_reads = 0;
};

class BramStorePort : public StorePort {
public:
    explicit BramStorePort(std::vector<std::uint32_t>& words) : words_(words) {}
    void begin(std::uint32_t capacity, const std::vector<StoreSpan>& traffic, std::uint64_t store_address) override;
    std::uint64_t safe_clocks(std::uint64_t cap) override { return cap; }
    void wait_for_data() override {}
    sc_core::sc_time after_batch() override { return sc_core::SC_ZERO_TIME; }
    sc_core::sc_time finish() override { return sc_core::SC_ZERO_TIME; }

    bool read_request(std::uint32_t word) override;
    bool read_response(std::uint32_t& bits) override;
    bool write(std::uint32_t word, std::uint32_t bits) override;

private:
    std::vector<std::uint32_t>& words_;
    std::size_t base_ = 0;               // first word of the store in the window
    std::deque<std::uint32_t> pending_;  // read data captured at the request's clock
};

// The DMA link a Ddr2StorePort issues its transactions on: the device's DMA port, and what a
// fault does to the EKF (it ends the run: a bus error).
struct DmaLink {
    DmaPort* port = nullptr;
    RunControl* run = nullptr;
    std::uint64_t state_addr = 0;  // STATE_ADDR of the operation: fault reports name it
    std::uint64_t lines_read = 0, bursts_written = 0;
    // One transaction; on an error response ends the run (a bus error) and returns false. `delay`
    // receives the target's annotation (the functional DDR2's latency; the timed one returns late).
    bool transfer(tlm::tlm_command command, std::uint64_t address, std::uint8_t* data, unsigned length,
                  sc_core::sc_time& delay);
    // Debug (untimed) access, for the TLM engine's data.
    bool debug(tlm::tlm_command command, std::uint64_t address, std::uint8_t* data, unsigned length);
};

class Ddr2StorePort : public StorePort {
public:
    static constexpr unsigned kLineBytes = 64;      // one BL8 burst of the 64-bit DDR2 rank
    static constexpr unsigned kOpenWriteLines = 4;  // write-combining buffer: 256 bytes
    // The DMA port's limits by preset (ekf.dma): one line per transaction in both. pipelined, as
    // modelled so far: 4 line reads in flight (the DDR2 port queue depth), a read-ahead buffer of 32
    // lines (2 KiB); simple: one line read in flight into a buffer of one line.
    static constexpr DmaPort::Limits kDmaPipelined{kLineBytes, 4, 32 * kLineBytes};
    static constexpr DmaPort::Limits kDmaSimple{kLineBytes, 1, kLineBytes, 1};
    static constexpr unsigned kMaxOutstanding = 16;

    // Spawns the line fetchers (one per outstanding read the link's port allows) and sizes the
    // read-ahead buffer from the port's queue_bytes (whole lines; a line read again while still in it
    // is not fetched again): construct during elaboration.
    Ddr2StorePort(DmaLink& link, const std::string& name);

    void begin(std::uint32_t capacity, const std::vector<StoreSpan>& traffic, std::uint64_t store_address) override;
    std::uint64_t safe_clocks(std::uint64_t cap) override;
    void wait_for_data() override;
    sc_core::sc_time after_batch() override;
    sc_core::sc_time finish() override;

    bool read_request(std::uint32_t word) override;
    bool read_response(std::uint32_t& bits) override;
    bool write(std::uint32_t word, std::uint32_t bits) override;

    // The TLM engine's traffic: streams the operation's reads through the read-ahead as fast as the
    // memory delivers them and posts its writes (data from `result`, the store after execute())
    // in 64-byte bursts, in store_traffic() order. Returns when the last read has arrived and the
    // last write is posted.
    void replay(std::uint32_t capacity, const std::vector<StoreSpan>& traffic, std::uint64_t store_address,
                const std::vector<std::uint32_t>& result);
    // When the last replay's first read arrived: the engine cannot start computing before.
    sc_core::sc_time first_data() const { return first_data_; }

    std::uint64_t out_of_order_reads = 0;  // engine reads outside the read-ahead's sequence

private:
    // One fetch of a line into the read-ahead buffer (slot index % buffer_lines_).
    struct Line {
        std::uint64_t address;  // first byte fetched (line-aligned, clipped to the store)
        unsigned bytes;
        std::size_t last_use = 0;  // the last read run served from it: its slot is free after that
        bool arrived = false;
    };
    // Consecutive engine reads of one line, in the engine's order.
    struct ReadRun {
        std::size_t line;
        std::uint32_t words;
        bool usable = false;  // its line had arrived when the current batch started
    };
    struct OpenLine {
        std::uint64_t address;
        std::array<std::uint8_t, kLineBytes> data{};
        std::array<bool, kLineBytes / 4> valid{};
    };
    struct Burst {
        std::uint64_t address;
        std::vector<std::uint8_t> data;
    };

    void fetcher();
    void build_sequence(const std::vector<StoreSpan>& traffic);
    std::uint64_t line_of_run(std::size_t run) const {
        return lines_[runs_[run].line].address & ~std::uint64_t{kLineBytes - 1};
    }
    std::size_t consumed_runs() const;
    bool slot_free(std::size_t line) const;
    std::uint64_t word_address(std::uint32_t word) const { return store_address_ + 4ull * word; }
    void close_line(std::size_t open_index);
    sc_core::sc_time post_writes();

    DmaLink& link_;
    sc_core::sc_time first_data_;
    std::uint64_t store_address_ = 0, store_end_ = 0;
    std::uint64_t generation_ = 0;  // operation count: a fetch from an earlier operation is dropped

    std::vector<Line> lines_;    // the read-ahead's fetches for the operation, in order
    std::vector<ReadRun> runs_;  // the engine's reads, in order
    std::size_t head_ = 0;       // the run the engine reads from
    std::uint32_t head_used_ = 0;
    std::size_t issued_ = 0;  // lines handed to fetchers
    unsigned in_flight_ = 0;
    std::size_t buffer_lines_;  // read-ahead lines
    std::vector<std::array<std::uint8_t, kLineBytes>> buffers_;
    sc_core::sc_event fetch_event_, arrival_event_;

    // A read outside the sequence (only if the engine's order ever differs from store_traffic()):
    // fetched on demand after the batch.
    bool demand_pending_ = false, demand_ready_ = false;
    std::uint64_t demand_line_ = 0;
    std::array<std::uint8_t, kLineBytes> demand_data_{};

    std::deque<std::uint32_t> responses_;
    // Words the engine wrote in this operation (served to its own later reads: coherence).
    std::unordered_map<std::uint32_t, std::uint32_t> written_;

    // Write combining: a few open lines (oldest first) and the bursts closed since the last post.
    std::vector<OpenLine> open_;
    std::vector<Burst> closed_;
};

}  // namespace rvp::ekf
