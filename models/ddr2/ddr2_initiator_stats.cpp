#include "models/ddr2/ddr2_initiator_stats.h"

#include <algorithm>

#include "core/config.h"

namespace rvp::ddr2 {

const char* wait_part_name(WaitPart part) {
    switch (part) {
    case WaitPart::PortWait: return "port_wait";
    case WaitPart::QueueWait: return "queue_wait";
    case WaitPart::FrontEnd: return "front_end";
    case WaitPart::FifoFull: return "fifo_full_wait";
    case WaitPart::Turnaround: return "turnaround_wait";
    case WaitPart::Bank: return "bank_wait";
    case WaitPart::Refresh: return "refresh_wait";
    case WaitPart::Transfer: return "transfer";
    }
    return "?";
}

namespace {
std::string binding_name(const std::vector<std::string>& names, std::size_t b) {
    return b < names.size() ? names[b] : "binding_" + std::to_string(b);
}

double to_ns(std::uint64_t units) {
    return static_cast<double>(units) * sc_core::sc_get_time_resolution().to_seconds() * 1e9;
}

double megabytes_per_s(std::uint64_t bytes, const sc_core::sc_time& time) {
    return time > sc_core::SC_ZERO_TIME ? static_cast<double>(bytes) / time.to_seconds() / 1e6 : 0.0;
}
}  // namespace

void InitiatorStats::record(int binding, bool is_write, std::uint64_t bytes, const sc_core::sc_time& reached,
                            const Ddr2AccessInfo& info) {
    const auto b = static_cast<std::size_t>(binding);
    if (bindings_.size() <= b) bindings_.resize(b + 1);
    Direction& d = is_write ? bindings_[b].write : bindings_[b].read;
    ++d.requests;
    d.bytes += bytes;
    d.latency.add(info.latency.value());
    const sc_core::sc_time parts[kWaitParts] = {info.port_wait,      info.queue_wait,      info.front_end,
                                                info.fifo_full_wait, info.turnaround_wait, info.bank_wait,
                                                info.refresh_wait,   info.transfer};
    for (std::size_t i = 0; i < kWaitParts; ++i) d.waits[i] += parts[i];
    // The union of [reached, done) over the stream's requests.
    const sc_core::sc_time done = reached + info.latency;
    if (done > d.busy_until) {
        d.busy += done - std::max(reached, d.busy_until);
        d.busy_until = done;
    }
}

nlohmann::ordered_json InitiatorStats::metrics(const std::vector<std::string>& names,
                                               const sc_core::sc_time& run_time) const {
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    const auto direction = [&](const Direction& d) {
        const LogHistogram& h = d.latency;
        nlohmann::ordered_json waits;
        const double n = d.requests ? static_cast<double>(d.requests) : 1.0;
        for (std::size_t i = 0; i < kWaitParts; ++i)
            waits[wait_part_name(static_cast<WaitPart>(i))] = d.waits[i].to_seconds() * 1e9 / n;
        return nlohmann::ordered_json{{"requests", d.requests},
                                      {"bandwidth_MBps", megabytes_per_s(d.bytes, run_time)},
                                      {"busy_s", d.busy.to_seconds()},
                                      {"busy_bandwidth_MBps", megabytes_per_s(d.bytes, d.busy)},
                                      {"latency_ns",
                                       {{"min", to_ns(h.min())},
                                        {"mean", to_ns(1) * h.mean()},
                                        {"p50", to_ns(h.percentile(0.50))},
                                        {"p95", to_ns(h.percentile(0.95))},
                                        {"p99", to_ns(h.percentile(0.99))},
                                        {"max", to_ns(h.max())}}},
                                      {"mean_wait_ns", waits}};
    };
    const std::size_t count = std::max(names.size(), bindings_.size());
    for (std::size_t b = 0; b < count; ++b) {
        const Binding& s = b < bindings_.size() ? bindings_[b] : Binding{};
        out[binding_name(names, b)] = {{"read_bytes", s.read.bytes},
                                       {"written_bytes", s.write.bytes},
                                       {"read", direction(s.read)},
                                       {"write", direction(s.write)}};
    }
    return out;
}

void BandwidthTrace::start(trace::Tracer& tracer, const trace::Track& track, std::vector<std::string> names,
                           const sc_core::sc_time& window) {
    tracer_ = &tracer;
    track_ = track;
    names_ = std::move(names);
    window_ = window;
    tracer.at_finish([this](const sc_core::sc_time&) { finish(); });
}

BandwidthTrace::Series& BandwidthTrace::series(int binding) {
    const auto b = static_cast<std::size_t>(binding);
    while (series_.size() <= b) {
        Series s;
        s.name = binding_name(names_, series_.size()) + " bytes per " +
                 config::format_time_ps(static_cast<std::int64_t>(window_.to_seconds() * 1e12 + 0.5));
        series_.push_back(std::move(s));
    }
    return series_[b];
}

void BandwidthTrace::emit(Series& s) {
    // A counter holds its value until the next sample: a window like the one before needs none.
    if (s.emitted && s.read == s.last_read && s.write == s.last_write) return;
    s.emitted = true;
    s.last_read = s.read;
    s.last_write = s.write;
    tracer_
        ->counter(track_, s.name, sc_core::sc_time::from_value(window_.value() * static_cast<sc_dt::uint64>(s.window)))
        .arg("read", s.read)
        .arg("write", s.write);
}

void BandwidthTrace::add(int binding, bool is_write, std::uint64_t bytes, const sc_core::sc_time& done) {
    Series& s = series(binding);
    const auto window = static_cast<std::int64_t>(done.value() / window_.value());
    if (window > s.window) {
        if (s.window >= 0) {
            emit(s);
            if (window > s.window + 1) {  // the windows between carry nothing
                s.window += 1;
                s.read = s.write = 0;
                emit(s);
            }
        }
        s.window = window;
        s.read = s.write = 0;
    }
    (is_write ? s.write : s.read) += bytes;
}

void BandwidthTrace::finish() {
    for (Series& s : series_) {
        if (s.window < 0) continue;
        emit(s);
        s.window += 1;
        s.read = s.write = 0;
        emit(s);
        s.window = -1;
    }
}

}  // namespace rvp::ddr2
