#include "models/ekf/ekf_backends.h"

#include <algorithm>

#include "rtl/ekf/rtl_model/ekf_assoc_rtl.h"
#include "rtl/ekf/rtl_model/ekf_rtl.h"

namespace rvp::ekf {

namespace {

std::uint64_t clocks_in(const sc_core::sc_time& t, const sc_core::sc_time& period) {
    const sc_dt::uint64 p = period.value();
    return (t.value() + p - 1) / p;  // rounded up: the engine acts on clock edges
}

class RtlBackend : public EkfBackend {
public:
    RtlBackend(StorePort& port, RunControl& run) : port_(port), run_(run) {}
    const char* name() const override { return "verilated ekf_engine"; }

    Outcome run(const EngineCommand& cmd, std::uint64_t store_address, sc_core::sc_time period) override {
        port_.begin(cmd.capacity, store_traffic(cmd), store_address);
        rtl_.start(cmd);
        return clock(rtl_, period);
    }

    Outcome associate(const AssocCommand& cmd, std::uint64_t store_address, sc_core::sc_time period,
                      AssocResult& result) override {
        port_.begin(cmd.capacity, assoc_store_traffic(cmd), store_address);
        assoc_.start(cmd);
        const Outcome out = clock(assoc_, period);
        result = assoc_.result();
        return out;
    }

private:
    // Clocks `unit` (EkfRtl or EkfAssocRtl) against the port until it is done, in batches.
    template <typename Unit>
    Outcome clock(Unit& unit, sc_core::sc_time period) {
        Outcome out;
        // While the DMA is held up by a full memory queue the engine stands still: whole clocks.
        auto charge_block = [&](const sc_core::sc_time& blocked) {
            if (blocked == sc_core::SC_ZERO_TIME) return;
            const std::uint64_t clocks = clocks_in(blocked, period);
            wait(period * static_cast<double>(clocks) - blocked);
            out.cycles += clocks;
            out.stall_cycles += clocks;
        };
        while (!run_.stopped()) {
            const std::uint64_t safe = port_.safe_clocks(kBatchClocks);
            EkfRtlBatch batch;
            if (safe == 0) {
                // The next word is on its way: wait for it, then clock the engine through those
                // clocks with the old view of the store (it stalls when it asks for the word).
                const sc_core::sc_time waited_from = sc_core::sc_time_stamp();
                port_.wait_for_data();
                if (run_.stopped()) break;
                const sc_core::sc_time waited = sc_core::sc_time_stamp() - waited_from;
                const std::uint64_t clocks = clocks_in(waited, period);
                if (clocks == 0) continue;
                wait(period * static_cast<double>(clocks) - waited);
                batch = unit.run(clocks, port_);
            } else {
                batch = unit.run(safe, port_);
                if (batch.cycles) wait(period * static_cast<double>(batch.cycles));
            }
            out.cycles += batch.cycles;
            out.stall_cycles += batch.stall_cycles;
            charge_block(port_.after_batch());
            if (batch.done) break;
        }
        if (!run_.stopped()) charge_block(port_.finish());
        return out;
    }

    EkfRtl rtl_;
    EkfAssocRtl assoc_;
    StorePort& port_;
    RunControl& run_;
};

class TlmBramBackend : public EkfBackend {
public:
    TlmBramBackend(std::vector<std::uint32_t>& words, RunControl& run) : words_(words), run_(run) {}
    const char* name() const override { return "ekf engine C++ model"; }

    Outcome run(const EngineCommand& cmd, std::uint64_t store_address, sc_core::sc_time period) override {
        // The block RAM answers every read the next clock: the ideal schedule is the RTL's.
        const std::uint64_t cycles = ideal_cycles(cmd);
        wait(period * static_cast<double>(cycles));
        if (run_.stopped()) return {};
        // The store changes at once, at DONE (the RTL changes it as it goes; the firmware reads it
        // only after DONE).
        execute(cmd, words_.data() + store_address / 4);
        return {cycles, 0};
    }

    Outcome associate(const AssocCommand& cmd, std::uint64_t store_address, sc_core::sc_time period,
                      AssocResult& result) override {
        const std::uint64_t cycles = assoc_ideal_cycles(cmd);
        wait(period * static_cast<double>(cycles));
        if (run_.stopped()) return {};
        result = ekf::associate(cmd, words_.data() + store_address / 4);
        return {cycles, 0};
    }

private:
    std::vector<std::uint32_t>& words_;
    RunControl& run_;
};

class TlmDdr2Backend : public EkfBackend {
public:
    TlmDdr2Backend(Ddr2StorePort& port, DmaLink& link, RunControl& run) : port_(port), link_(link), run_(run) {}
    const char* name() const override { return "ekf engine C++ model"; }

    Outcome run(const EngineCommand& cmd, std::uint64_t store_address, sc_core::sc_time period) override {
        return timed(cmd.capacity, store_traffic(cmd), ideal_cycles(cmd), store_address, period,
                     [&] { execute(cmd, scratch_.data()); });
    }

    Outcome associate(const AssocCommand& cmd, std::uint64_t store_address, sc_core::sc_time period,
                      AssocResult& result) override {
        return timed(cmd.capacity, assoc_store_traffic(cmd), assoc_ideal_cycles(cmd), store_address, period,
                     [&] { result = ekf::associate(cmd, scratch_.data()); });
    }

private:
    // Reads the words of `traffic` through the debug path, computes, then sends the same traffic
    // through the DMA, timed: the arbiter sees it and the writes carry the results.
    template <typename Compute>
    Outcome timed(std::uint32_t capacity, const std::vector<StoreSpan>& traffic, std::uint64_t ideal,
                  std::uint64_t store_address, sc_core::sc_time period, Compute compute) {
        const sc_core::sc_time start = sc_core::sc_time_stamp();
        scratch_.resize(store_words(capacity));
        for (const StoreSpan& span : traffic)
            if (!span.write &&
                !link_.debug(tlm::TLM_READ_COMMAND, store_address + 4ull * span.first_word,
                             reinterpret_cast<std::uint8_t*>(scratch_.data() + span.first_word), 4 * span.words))
                return {};
        compute();
        port_.replay(capacity, traffic, store_address, scratch_);
        if (run_.stopped()) return {};
        // The later of compute (from the first word's arrival: the pipeline cannot start before)
        // and memory, on a clock edge.
        const std::uint64_t compute_clocks = clocks_in(port_.first_data() - start, period) + ideal;
        const std::uint64_t memory = clocks_in(sc_core::sc_time_stamp() - start, period);
        const std::uint64_t cycles = std::max(compute_clocks, memory);
        wait(start + period * static_cast<double>(cycles) - sc_core::sc_time_stamp());
        return {cycles, cycles - ideal};
    }

    Ddr2StorePort& port_;
    DmaLink& link_;
    RunControl& run_;
    std::vector<std::uint32_t> scratch_;
};

}  // namespace

std::unique_ptr<EkfBackend> make_rtl_backend(StorePort& port, RunControl& run) {
    return std::make_unique<RtlBackend>(port, run);
}
std::unique_ptr<EkfBackend> make_tlm_bram_backend(std::vector<std::uint32_t>& words, RunControl& run) {
    return std::make_unique<TlmBramBackend>(words, run);
}
std::unique_ptr<EkfBackend> make_tlm_ddr2_backend(Ddr2StorePort& port, DmaLink& link, RunControl& run) {
    return std::make_unique<TlmDdr2Backend>(port, link, run);
}

}  // namespace rvp::ekf
