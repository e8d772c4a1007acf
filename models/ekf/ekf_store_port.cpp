// sc_spawn of the line fetchers needs the dynamic-process API.
#define SC_INCLUDE_DYNAMIC_PROCESSES
#include "models/ekf/ekf_store_port.h"

#include <algorithm>
#include <cstring>

namespace rvp::ekf {

// --- BRAM ------------------------------------------------------------------------------------------

void BramStorePort::begin(std::uint32_t, const std::vector<StoreSpan>&, std::uint64_t store_address) {
    base_ = static_cast<std::size_t>(store_address / 4);
    pending_.clear();
}

bool BramStorePort::read_request(std::uint32_t word) {
    // The RAM latches the word at the request's clock edge; the engine sees it one clock later.
    pending_.push_back(words_[base_ + word]);
    return true;
}

bool BramStorePort::read_response(std::uint32_t& bits) {
    if (pending_.empty()) return false;
    bits = pending_.front();
    pending_.pop_front();
    return true;
}

bool BramStorePort::write(std::uint32_t word, std::uint32_t bits) {
    words_[base_ + word] = bits;
    return true;
}

// --- DMA link --------------------------------------------------------------------------------------

bool DmaLink::transfer(tlm::tlm_command command, std::uint64_t address, std::uint8_t* data, unsigned length,
                       sc_core::sc_time& delay) {
    delay = sc_core::SC_ZERO_TIME;
    const DmaPort::Result result = port->transfer(command, {"STATE_ADDR", state_addr}, address, data, length, delay);
    if (result) return true;
    if (result.kind == DmaPort::Result::Fault) run->fail(StopKind::BusError, port->fault().message);
    return false;
}

bool DmaLink::debug(tlm::tlm_command command, std::uint64_t address, std::uint8_t* data, unsigned length) {
    if (port->debug(command, {"STATE_ADDR", state_addr}, address, data, length)) return true;
    run->fail(StopKind::BusError, port->fault().message);
    return false;
}

// --- DDR2 ------------------------------------------------------------------------------------------

Ddr2StorePort::Ddr2StorePort(DmaLink& link, const std::string& name)
    : link_(link), buffer_lines_(link.port->limits().queue_bytes / kLineBytes), buffers_(buffer_lines_) {
    for (unsigned i = 0; i < link_.port->limits().outstanding; ++i)
        sc_core::sc_spawn([this] { fetcher(); }, (name + "_fetch" + std::to_string(i)).c_str());
}

void Ddr2StorePort::build_sequence(const std::vector<StoreSpan>& traffic) {
    lines_.clear();
    runs_.clear();
    constexpr std::uint64_t kMask = ~std::uint64_t{kLineBytes - 1};
    for (const StoreSpan& span : traffic) {
        if (span.write) continue;
        std::uint64_t address = word_address(span.first_word);
        const std::uint64_t end = address + 4ull * span.words;
        while (address < end) {
            const std::uint64_t line = address & kMask;
            const std::uint64_t chunk_end = std::min(end, line + kLineBytes);
            const auto words = static_cast<std::uint32_t>((chunk_end - address) / 4);
            address = chunk_end;
            if (!runs_.empty() && line_of_run(runs_.size() - 1) == line) {
                runs_.back().words += words;  // consecutive reads of one line: one run
                continue;
            }
            // A line still in the buffer (one of the last buffer_lines_ fetched) is not fetched again.
            std::size_t index = lines_.size();
            for (std::size_t back = 0; back < std::min(lines_.size(), buffer_lines_); ++back)
                if ((lines_[lines_.size() - 1 - back].address & kMask) == line) {
                    index = lines_.size() - 1 - back;
                    break;
                }
            if (index == lines_.size()) {
                const std::uint64_t first = std::max(line, store_address_);
                lines_.push_back({first, static_cast<unsigned>(std::min(line + kLineBytes, store_end_) - first)});
            }
            runs_.push_back({index, words});
        }
    }
    for (std::size_t r = 0; r < runs_.size(); ++r) lines_[runs_[r].line].last_use = r;
}

void Ddr2StorePort::begin(std::uint32_t capacity, const std::vector<StoreSpan>& traffic, std::uint64_t store_address) {
    ++generation_;
    store_address_ = store_address;
    store_end_ = store_address + 4ull * store_words(capacity);
    build_sequence(traffic);
    head_ = issued_ = 0;
    head_used_ = 0;
    responses_.clear();
    written_.clear();
    open_.clear();
    closed_.clear();
    demand_pending_ = demand_ready_ = false;
    fetch_event_.notify(sc_core::SC_ZERO_TIME);
}

std::size_t Ddr2StorePort::consumed_runs() const {
    return head_ + (head_ < runs_.size() && head_used_ >= runs_[head_].words ? 1 : 0);
}

bool Ddr2StorePort::slot_free(std::size_t line) const {
    // Line k takes the slot of line k - buffer_lines_: free once that line's last run is read.
    return line < buffer_lines_ || consumed_runs() > lines_[line - buffer_lines_].last_use;
}

void Ddr2StorePort::fetcher() {
    while (true) {
        while (issued_ >= lines_.size() || !slot_free(issued_)) wait(fetch_event_);
        const std::size_t index = issued_++;
        const std::uint64_t generation = generation_;
        ++in_flight_;
        std::array<std::uint8_t, kLineBytes> data{};
        const Line line = lines_[index];
        sc_core::sc_time delay;
        const bool ok = link_.transfer(tlm::TLM_READ_COMMAND, line.address, data.data(), line.bytes, delay);
        // The data is there when the target's annotation has passed (the timed DDR2 returns late instead).
        if (delay != sc_core::SC_ZERO_TIME) wait(delay);
        --in_flight_;
        if (ok && generation == generation_) {
            ++link_.lines_read;
            std::memcpy(buffers_[index % buffer_lines_].data(), data.data(), line.bytes);
            lines_[index].arrived = true;
        }
        arrival_event_.notify();
        if (!ok) return;
    }
}

std::uint64_t Ddr2StorePort::safe_clocks(std::uint64_t cap) {
    // The engine asks for at most one word per clock, in store_traffic() order: it cannot reach a
    // word beyond the arrived lines within as many clocks as they hold unread words.
    std::uint64_t words = 0;
    std::size_t i = head_;
    for (; i < runs_.size() && lines_[runs_[i].line].arrived; ++i) {
        runs_[i].usable = true;
        words += runs_[i].words - (i == head_ ? head_used_ : 0);
    }
    if (demand_ready_) return 1;        // an out-of-order line: one clock, then back to the sequence
    if (i == runs_.size()) return cap;  // every read left has arrived
    // Stop halfway so the lines consumed in the batch are refetched while the other half is read.
    if (words == 0) return 0;
    return std::min<std::uint64_t>(cap, std::max<std::uint64_t>(1, words / 2));
}

void Ddr2StorePort::wait_for_data() {
    std::size_t i = head_;
    while (i < runs_.size() && runs_[i].usable) ++i;
    if (i < runs_.size())
        while (!lines_[runs_[i].line].arrived && !link_.run->stopped()) wait(arrival_event_);
}

bool Ddr2StorePort::read_request(std::uint32_t word) {
    const std::uint64_t address = word_address(word);
    const std::uint64_t line = address & ~std::uint64_t{kLineBytes - 1};
    auto serve = [&](const std::uint8_t* data, std::uint64_t data_address) {
        std::uint32_t bits;
        if (const auto it = written_.find(word); it != written_.end()) {
            bits = it->second;
            ++forwarded_reads;
        } else {
            std::memcpy(&bits, data + (address - data_address), 4);
        }
        responses_.push_back(bits);
        return true;
    };
    if (demand_ready_ && demand_line_ == line) {
        demand_ready_ = false;
        return serve(demand_data_.data(), line);
    }
    std::size_t i = head_;
    // The engine moves on to the next run when it reads a word of another line.
    while (i < runs_.size() && runs_[i].usable &&
           (line_of_run(i) != line || (i == head_ && head_used_ >= runs_[i].words)))
        ++i;
    if (i < runs_.size() && runs_[i].usable && line_of_run(i) == line) {
        if (i != head_) {
            head_ = i;
            head_used_ = 0;
        }
        ++head_used_;
        const Line& l = lines_[runs_[i].line];
        return serve(buffers_[runs_[i].line % buffer_lines_].data(), l.address);
    }
    // Not arrived yet (a stall), or a word the sequence does not predict.
    bool predicted = false;
    for (std::size_t j = i; j < runs_.size() && j < i + 2 * buffer_lines_ && !predicted; ++j)
        predicted = line_of_run(j) == line;
    if (!predicted && !demand_pending_) {
        ++out_of_order_reads;
        demand_pending_ = true;
        demand_line_ = line;
    }
    return false;
}

bool Ddr2StorePort::read_response(std::uint32_t& bits) {
    if (responses_.empty()) return false;
    bits = responses_.front();
    responses_.pop_front();
    return true;
}

bool Ddr2StorePort::write(std::uint32_t word, std::uint32_t bits) {
    written_[word] = bits;
    const std::uint64_t address = word_address(word);
    const std::uint64_t line = address & ~std::uint64_t{kLineBytes - 1};
    std::size_t k = 0;
    while (k < open_.size() && open_[k].address != line) ++k;
    if (k == open_.size()) {
        if (open_.size() == kOpenWriteLines) {
            close_line(0);  // the oldest
            --k;
        }
        open_.push_back({line});
    }
    OpenLine& open = open_[k];
    const std::size_t offset = address - line;
    std::memcpy(open.data.data() + offset, &bits, 4);
    open.valid[offset / 4] = true;
    if (std::all_of(open.valid.begin(), open.valid.end(), [](bool v) { return v; })) close_line(k);
    return true;
}

void Ddr2StorePort::close_line(std::size_t open_index) {
    const OpenLine& open = open_[open_index];
    // One burst per contiguous run of written words (a partial line is a shorter burst).
    for (std::size_t w = 0; w < open.valid.size();) {
        if (!open.valid[w]) {
            ++w;
            continue;
        }
        std::size_t end = w;
        while (end < open.valid.size() && open.valid[end]) ++end;
        closed_.push_back(
            {open.address + 4 * w, std::vector<std::uint8_t>(open.data.begin() + 4 * w, open.data.begin() + 4 * end)});
        w = end;
    }
    open_.erase(open_.begin() + static_cast<std::ptrdiff_t>(open_index));
}

sc_core::sc_time Ddr2StorePort::post_writes() {
    const sc_core::sc_time before = sc_core::sc_time_stamp();
    for (Burst& burst : closed_) {
        sc_core::sc_time delay;
        // Posted: only the time the call itself blocked (a full controller queue) holds the engine.
        if (!link_.transfer(tlm::TLM_WRITE_COMMAND, burst.address, burst.data.data(),
                            static_cast<unsigned>(burst.data.size()), delay))
            break;
        ++link_.bursts_written;
    }
    closed_.clear();
    return sc_core::sc_time_stamp() - before;
}

sc_core::sc_time Ddr2StorePort::after_batch() {
    const sc_core::sc_time before = sc_core::sc_time_stamp();
    post_writes();
    fetch_event_.notify(sc_core::SC_ZERO_TIME);
    if (demand_pending_ && !link_.run->stopped()) {
        // The engine is stalled on this line: fetch it now and wait for it.
        demand_pending_ = false;
        const std::uint64_t first = std::max(demand_line_, store_address_);
        const auto bytes = static_cast<unsigned>(std::min(demand_line_ + kLineBytes, store_end_) - first);
        sc_core::sc_time delay;
        if (link_.transfer(tlm::TLM_READ_COMMAND, first, demand_data_.data() + (first - demand_line_), bytes, delay)) {
            if (delay != sc_core::SC_ZERO_TIME) wait(delay);
            ++link_.lines_read;
            demand_ready_ = true;
        }
    }
    return sc_core::sc_time_stamp() - before;
}

sc_core::sc_time Ddr2StorePort::finish() {
    const sc_core::sc_time before = sc_core::sc_time_stamp();
    while (!open_.empty()) close_line(0);
    post_writes();
    // Reads still in flight (only if the engine skipped part of the sequence) must not land in the
    // next operation's buffers.
    issued_ = lines_.size();
    while (in_flight_ > 0) wait(arrival_event_);
    return sc_core::sc_time_stamp() - before;
}

void Ddr2StorePort::replay(std::uint32_t capacity, const std::vector<StoreSpan>& traffic, std::uint64_t store_address,
                           const std::vector<std::uint32_t>& result) {
    begin(capacity, traffic, store_address);
    first_data_ = sc_core::sc_time_stamp();
    bool first = true;
    for (const StoreSpan& span : traffic) {
        if (link_.run->stopped()) return;
        if (!span.write) {
            // Consume the span's reads as soon as their lines arrive.
            std::uint32_t words = span.words;
            while (words > 0 && head_ < runs_.size()) {
                while (!lines_[runs_[head_].line].arrived && !link_.run->stopped()) wait(arrival_event_);
                if (link_.run->stopped()) return;
                if (first) first_data_ = sc_core::sc_time_stamp();
                first = false;
                const std::uint32_t take = std::min(words, runs_[head_].words - head_used_);
                words -= take;
                head_used_ += take;
                if (head_used_ == runs_[head_].words) {
                    ++head_;
                    head_used_ = 0;
                    fetch_event_.notify(sc_core::SC_ZERO_TIME);
                }
            }
            continue;
        }
        for (std::uint32_t w = span.first_word; w < span.first_word + span.words; ++w) write(w, result[w]);
        post_writes();
    }
    finish();
}

}  // namespace rvp::ekf
