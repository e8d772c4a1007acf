// What each DDR2 initiator (socket binding) got from the memory, split by command (read, write):
// bytes, bandwidth, the latency distribution and the waits by reason (the parts of Ddr2AccessInfo),
// and the same bytes over time as Perfetto counter samples. A request counts when the controller
// serves it, as the model's totals do, so the figures of all initiators sum to them exactly.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <systemc>

#include "models/common/log_histogram.h"
#include "models/ddr2/ddr2_access_info.h"
#include "core/tracer.h"

namespace rvp::ddr2 {

// The parts of a served request's latency, in the order the report lists them (Ddr2AccessInfo).
enum class WaitPart { PortWait, QueueWait, FrontEnd, FifoFull, Turnaround, Bank, Refresh, Transfer };
inline constexpr std::size_t kWaitParts = 8;
const char* wait_part_name(WaitPart part);  // the Ddr2AccessInfo member: "port_wait", "queue_wait", ...

class InitiatorStats {
public:
    // One served request of `binding` that reached its port at `reached`: `info` as the model fills
    // it for a reading initiator (also for writes, which the initiator itself does not wait for).
    void record(int binding, bool is_write, std::uint64_t bytes, const sc_core::sc_time& reached,
                const Ddr2AccessInfo& info);

    // {"<name>": {"read_bytes", "written_bytes", "read": {...}, "write": {...}}, ...} for every named
    // binding and every binding that was served (unnamed: "binding_N"); `run_time` divides the
    // bytes into the bandwidth over the run.
    nlohmann::ordered_json metrics(const std::vector<std::string>& names, const sc_core::sc_time& run_time) const;

private:
    struct Direction {
        std::uint64_t requests = 0, bytes = 0;
        LogHistogram latency;                              // SystemC resolution units
        std::array<sc_core::sc_time, kWaitParts> waits{};  // summed
        // Time with at least one request of this stream in the memory (from reaching the port to
        // the last data beat): an initiator's requests reach their port in time order.
        sc_core::sc_time busy, busy_until;
    };
    struct Binding {
        Direction read, write;
    };
    std::vector<Binding> bindings_;
};

// DDR2 bytes per initiator and command over fixed windows of simulated time, as counter samples in
// the trace: one counter "<initiator> bytes per <window>" per binding with the arguments "read" and
// "write", each value the bytes per window of the windows from the sample's time to the next sample
// (a window with the same bytes as the one before gets no sample of its own; windows without bytes
// are zero; each series ends with a zero sample), so every series is a step function whose integral
// (value x time to the next sample / window) is the initiator's bytes exactly.
class BandwidthTrace {
public:
    // Off until started. `names` as InitiatorStats takes them.
    void start(trace::Tracer& tracer, const trace::Track& track, std::vector<std::string> names,
               const sc_core::sc_time& window);
    bool on() const { return tracer_ != nullptr; }
    // A request served now whose last data beat is at `done` (a stream's times may step back by
    // less than a window when requests complete out of order: those bytes go to its current window).
    void add(int binding, bool is_write, std::uint64_t bytes, const sc_core::sc_time& done);
    // Writes the windows still open (the tracer's finish calls it).
    void finish();

private:
    struct Series {
        std::string name;
        std::int64_t window = -1;  // index of the open window; -1: none yet
        std::uint64_t read = 0, write = 0;
        bool emitted = false;  // a sample was written, with these values:
        std::uint64_t last_read = 0, last_write = 0;
    };
    void emit(Series& s);
    Series& series(int binding);

    trace::Tracer* tracer_ = nullptr;
    trace::Track track_;
    std::vector<std::string> names_;
    sc_core::sc_time window_;
    std::vector<Series> series_;
};

}  // namespace rvp::ddr2
