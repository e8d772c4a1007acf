#include "models/ddr2/ddr2.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <new>

#include "models/common/tlm_memory.h"

namespace rvp {

namespace {
enum class Ddr2Model { Functional, Timed };
constexpr auto kDdr2Models =
    config::choices<Ddr2Model>({{"functional", Ddr2Model::Functional}, {"timed", Ddr2Model::Timed}});
enum class Arbitration { RoundRobin, FixedPriority };
constexpr auto kArbitrations = config::choices<Arbitration>(
    {{"round_robin", Arbitration::RoundRobin}, {"fixed_priority", Arbitration::FixedPriority}});
}  // namespace

config::ModelSpec Ddr2::config_spec() {
    using config::Kind;
    config::ModelSpec spec{
        "ddr2",
        "DDR2 SODIMM (MT4HTF3264HY-53E, 256 MB) behind the memory controller",
        {{"model", Kind::Choice, kDdr2Models.name(Ddr2Model::Functional), "", "", kDdr2Models.names(),
          "functional: fixed latency per access, DMI (fast firmware runs); timed: bank state machines, "
          "refresh, arbitration"},
         {"latency",
          Kind::Time,
          "60ns",
          "0s",
          "10us",
          {},
          "Functional model: latency of every access (about tRCD + CL + burst at DDR2-533)"}}};
    for (auto& key : ddr2::timing_key_specs()) spec.keys.push_back(key);
    for (auto& key : ddr2::ControllerConfig::key_specs()) spec.keys.push_back(key);
    for (auto& key : ddr2::MigConfig::key_specs()) spec.keys.push_back(key);
    spec.keys.push_back({"ports",
                         Kind::Integer,
                         "1",
                         "1",
                         "8",
                         {},
                         "Timed model: controller ports; initiator binding i uses port min(i, ports - 1)"});
    spec.keys.push_back({"arbitration", Kind::Choice, kArbitrations.name(Arbitration::RoundRobin), "", "",
                         kArbitrations.names(),
                         "Timed model: which waiting port the controller serves next (fixed_priority: port 0 first)"});
    spec.keys.push_back({"queue_depth",
                         Kind::Integer,
                         "4",
                         "1",
                         "64",
                         {},
                         "Timed model: requests a port holds; writes are posted while there is room"});
    spec.keys.push_back({"trace_bandwidth_window",
                         Kind::Time,
                         "100us",
                         "1us",
                         "1s",
                         {},
                         "--trace: the window of the per-initiator bandwidth counters (bytes whose last data beat "
                         "falls in each window, core/trace.md)"});
    return spec;
}

struct Ddr2::ReadWaiter {
    sc_core::sc_event done;
    ddr2::AccessResult result;
};

void Ddr2::Free::operator()(std::uint8_t* p) const { std::free(p); }

Ddr2::Ddr2(sc_core::sc_module_name name, const config::Section& cfg)
    : sc_module(name),
      socket("socket"),
      timed_(cfg.choice(kDdr2Models, "model") == Ddr2Model::Timed),
      latency_(sc_core::sc_time::from_value(static_cast<sc_dt::uint64>(cfg.time_ps("latency")))),
      controller_(cfg),
      capacity_(controller_.geometry().capacity()),
      round_robin_(cfg.choice(kArbitrations, "arbitration") == Arbitration::RoundRobin),
      queue_depth_(static_cast<std::size_t>(cfg.integer("queue_depth"))),
      ports_(static_cast<std::size_t>(cfg.integer("ports"))),
      trace_bandwidth_window_(
          sc_core::sc_time::from_value(static_cast<sc_dt::uint64>(cfg.time_ps("trace_bandwidth_window")))) {
    storage_.reset(static_cast<std::uint8_t*>(std::calloc(capacity_, 1)));
    if (!storage_) throw std::bad_alloc();
    socket.register_b_transport(this, &Ddr2::b_transport);
    socket.register_get_direct_mem_ptr(this, &Ddr2::get_direct_mem_ptr);
    socket.register_transport_dbg(this, &Ddr2::transport_dbg);
    SC_HAS_PROCESS(Ddr2);
    if (timed_) SC_THREAD(scheduler);
}

Ddr2::~Ddr2() = default;

sc_core::sc_time Ddr2::cycle_time(std::int64_t cycle) const {
    return sc_core::sc_time::from_value(static_cast<sc_dt::uint64>(cycle * controller_.timing().tck_ps));
}

void Ddr2::b_transport(int id, tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
    const std::uint64_t address = trans.get_address();
    const unsigned length = trans.get_data_length();
    const tlm::tlm_response_status status = check_memory_access(trans, capacity_);
    if (status != tlm::TLM_OK_RESPONSE) {
        ++errors_;
        trans.set_response_status(status);
        return;
    }
    if (trans.get_command() == tlm::TLM_IGNORE_COMMAND) {  // the memory targets' rule: nothing moves or counts
        trans.set_response_status(tlm::TLM_OK_RESPONSE);
        return;
    }
    if (!timed_) {
        // Exactly what the platform's RAM model does, so functional runs keep their timing.
        copy_memory_data(trans, storage_.get() + address);
        (trans.is_read() ? reads_ : writes_)++;
        bytes_ += length;
        {
            Request request;
            request.is_write = trans.is_write();
            request.length = length;
            request.initiator = id;
            request.reached = sc_core::sc_time_stamp() + delay;
            Ddr2AccessInfo info;
            info.transfer = info.latency = latency_;
            count_initiator(request, info, request.reached + latency_);
        }
        delay += latency_;
        if (auto* info = trans.get_extension<Ddr2AccessInfo>()) {
            *info = Ddr2AccessInfo{};
            info->transfer = info->latency = latency_;
        }
        // No queue: the write is complete as it arrives (a write limit never holds a functional run up).
        if (auto* completion = trans.get_extension<WriteCompletion>();
            completion && completion->sink && trans.is_write()) {
            completion->told = true;
            completion->sink->write_completed(sc_core::sc_time_stamp() + delay - latency_);
        }
        if (trace_transactions_) {
            const sc_core::sc_time start = sc_core::sc_time_stamp() + delay - latency_;
            tracer_
                ->span(trace_lanes(id).lane_for(start, start + latency_), trans.is_read() ? "read" : "write", start,
                       start + latency_)
                .arg_hex("addr", address);
        }
        trans.set_dmi_allowed(true);
        trans.set_response_status(tlm::TLM_OK_RESPONSE);
        return;
    }
    // Serve requests in SystemC time order: consume the initiator's local time offset first.
    if (delay != sc_core::SC_ZERO_TIME) wait(delay);
    delay = sc_core::SC_ZERO_TIME;
    timed_transport(id, trans);
}

void Ddr2::timed_transport(int id, tlm::tlm_generic_payload& trans) {
    PortState& port = ports_[static_cast<std::size_t>(std::min<int>(id, ports() - 1))];
    const sc_core::sc_time reached = sc_core::sc_time_stamp();
    while (port.queue.size() >= queue_depth_) wait(port.room);
    const sc_core::sc_time queued = sc_core::sc_time_stamp();
    const std::int64_t tck = controller_.timing().tck_ps;
    const auto now_ps = static_cast<std::int64_t>(queued.value());

    copy_memory_data(trans, storage_.get() + trans.get_address());  // storage is functional: the data is right at once,
                                                                    // the timing comes from the controller
    Request request;
    request.is_write = trans.is_write();
    request.address = trans.get_address();
    request.length = trans.get_data_length();
    request.arrival = (now_ps + tck - 1) / tck;  // the next clock edge
    request.queued_at = queued;
    request.reached = reached;
    request.initiator = id;
    ReadWaiter waiter;
    if (!request.is_write) request.waiter = &waiter;
    Ddr2AccessInfo* info = trans.get_extension<Ddr2AccessInfo>();
    if (auto* completion = trans.get_extension<WriteCompletion>(); completion && completion->sink && request.is_write) {
        request.sink = completion->sink;
        completion->told = true;
    }
    port.queue.push_back(request);
    ++waiting_;
    arrival_.notify(sc_core::SC_ZERO_TIME);  // a delta later, so requests of the same instant compete

    port.port_wait_sum_ns += (queued - reached).to_seconds() * 1e9;
    if (request.is_write) {
        if (info) {
            *info = Ddr2AccessInfo{};
            info->port_wait = queued - reached;
            info->posted = info->timed = true;
        }
    } else {
        wait(waiter.done);
        if (info) fill_info(*info, request, waiter.result, sc_core::sc_time_stamp());
    }
    trans.set_dmi_allowed(false);
    trans.set_response_status(tlm::TLM_OK_RESPONSE);
}

void Ddr2::fill_info(Ddr2AccessInfo& info, const Request& request, const ddr2::AccessResult& r,
                     const sc_core::sc_time& done) const {
    info = Ddr2AccessInfo{};
    info.timed = true;
    info.port_wait = request.queued_at - request.reached;
    info.queue_wait = cycle_time(r.arrival + r.queue_cycles) - request.queued_at;  // includes the edge alignment
    info.front_end = cycle_time(r.front_end_cycles);
    info.refresh_wait = cycle_time(r.refresh_cycles);
    info.bank_wait = cycle_time(r.bank_cycles);
    info.transfer = cycle_time(r.transfer_cycles);
    info.fifo_full_wait = cycle_time(r.fifo_full_cycles);
    info.turnaround_wait = cycle_time(r.turnaround_cycles);
    info.latency = done - request.reached;
    info.outcome = r.outcome;
    info.bursts = r.bursts;
    info.hits = r.hits;
    info.misses = r.misses;
    info.conflicts = r.conflicts;
}

int Ddr2::pick_port() {
    const int n = ports();
    int candidates = 0;
    for (const PortState& port : ports_) candidates += !port.queue.empty();
    if (candidates > 1) ++contended_decisions_;
    for (int k = 0; k < n; ++k) {
        const int p = round_robin_ ? (next_port_ + k) % n : k;
        if (!ports_[static_cast<std::size_t>(p)].queue.empty()) {
            if (round_robin_) next_port_ = (p + 1) % n;
            return p;
        }
    }
    return -1;
}

void Ddr2::scheduler() {
    for (;;) {
        while (waiting_ == 0) wait(arrival_);
        const int p = pick_port();
        PortState& port = ports_[static_cast<std::size_t>(p)];
        const Request request = port.queue.front();
        port.queue.pop_front();
        --waiting_;
        port.room.notify(sc_core::SC_ZERO_TIME);

        const ddr2::AccessResult r =
            controller_.access(request.arrival, request.address, request.is_write, request.length);
        const sc_core::sc_time now = sc_core::sc_time_stamp();
        const sc_core::sc_time done = cycle_time(r.completion);
        if (trace_transactions_) trace_access(request, r, done);
        Ddr2AccessInfo served;
        fill_info(served, request, r, done);
        count_initiator(request, served, done);
        if (trace_commands_) trace_commands();
        if (request.waiter) {
            request.waiter->result = r;
            request.waiter->done.notify(done - now);
        }
        if (request.sink) request.sink->write_completed(done);
        (request.is_write ? writes_ : reads_)++;
        (request.is_write ? port.writes : port.reads)++;
        ++port.requests;
        bytes_ += request.length;
        if (first_arrival_ < 0) first_arrival_ = request.arrival;
        last_completion_ = std::max(last_completion_, r.completion);
        const double latency_ns = (done - request.queued_at).to_seconds() * 1e9;
        port.latency_sum_ns += latency_ns;
        port.latency_max_ns = std::max(port.latency_max_ns, latency_ns);
        port.queue_wait_sum_ns += (cycle_time(r.arrival + r.queue_cycles) - request.queued_at).to_seconds() * 1e9;

        // The next decision: when this request's last column command has issued.
        const sc_core::sc_time next = cycle_time(r.last_column);
        if (next > now) wait(next - now);
        if (waiting_ > 0) wait(sc_core::SC_ZERO_TIME);  // let requests of this instant join before picking
    }
}

void Ddr2::count_initiator(const Request& request, const Ddr2AccessInfo& info, const sc_core::sc_time& done) {
    initiator_stats_.record(request.initiator, request.is_write, request.length, request.reached, info);
    if (trace_bandwidth_.on()) trace_bandwidth_.add(request.initiator, request.is_write, request.length, done);
}

void Ddr2::set_tracer(trace::Tracer* tracer, std::vector<std::string> initiators) {
    tracer_ = tracer;
    trace_transactions_ = tracer_ && tracer_->at(trace::Level::Transaction);
    trace_commands_ = timed_ && tracer_ && tracer_->at(trace::Level::Command);
    if (!initiators.empty()) initiator_names_ = std::move(initiators);
    if (tracer_ && !trace_bandwidth_.on())
        trace_bandwidth_.start(*tracer_, tracer_->track(basename(), "bandwidth"), initiator_names_,
                               trace_bandwidth_window_);
    controller_.set_command_log(trace_commands_ ? &trace_command_log_ : nullptr);
    if (!trace_commands_) return;
    trace_bank_tracks_.clear();
    for (int b = 0; b < controller_.geometry().banks; ++b)
        trace_bank_tracks_.push_back(tracer_->track(basename(), "bank " + std::to_string(b)));
    trace_bank_tracks_.push_back(tracer_->track(basename(), "all banks"));
}

trace::Lanes& Ddr2::trace_lanes(int initiator) {
    const auto i = static_cast<std::size_t>(initiator);
    while (trace_lanes_.size() <= i) {
        const std::size_t b = trace_lanes_.size();
        const std::string who = b < initiator_names_.size() ? initiator_names_[b] : "binding " + std::to_string(b);
        trace_lanes_.emplace_back(*tracer_, basename(), who);
    }
    return trace_lanes_[i];
}

void Ddr2::trace_access(const Request& request, const ddr2::AccessResult& r, const sc_core::sc_time& done) {
    // The latency's parts as Ddr2AccessInfo gives them to a reading initiator.
    const sc_core::sc_time arbitration = cycle_time(r.arrival + r.queue_cycles) - request.reached;
    const sc_core::sc_time refresh = cycle_time(r.refresh_cycles), row = cycle_time(r.bank_cycles);
    // Named after the largest wait; a row hit waited for nothing but its own CAS latency and data.
    enum Reason { RowHit, RowMiss, RowConflict, Refresh, Arbitration };
    Reason reason = RowHit;
    sc_core::sc_time largest = sc_core::SC_ZERO_TIME;
    if (row > largest) {
        largest = row;
        reason = r.outcome == ddr2::RowOutcome::Conflict ? RowConflict : RowMiss;
    }
    if (refresh > largest) {
        largest = refresh;
        reason = Refresh;
    }
    // Less than a clock of it is only the wait for the next controller clock edge, not arbitration.
    if (arbitration > largest && arbitration >= cycle_time(1)) reason = Arbitration;
    static constexpr const char* kNames[2][5] = {
        {"read: row hit", "read: row miss", "read: row conflict", "read: refresh", "read: arbitration"},
        {"write: row hit", "write: row miss", "write: row conflict", "write: refresh", "write: arbitration"}};
    trace::Event e = tracer_->span(trace_lanes(request.initiator).lane_for(request.reached, done),
                                   kNames[request.is_write ? 1 : 0][reason], request.reached, done);
    if (request.length != 64) e.arg("bytes", request.length);
    // Transaction level has ~100 k of these per camera frame: the reason in the name and the latency
    // as the span must do there (a 10-frame trace stays under 100 MB); command level adds the details.
    if (!trace_commands_) return;
    e.arg_hex("addr", request.address);
    if (arbitration > sc_core::SC_ZERO_TIME) e.arg_us("arbitration_us", arbitration);
    if (refresh > sc_core::SC_ZERO_TIME) e.arg_us("refresh_us", refresh);
    if (row > sc_core::SC_ZERO_TIME) e.arg_us("row_us", row);
}

void Ddr2::trace_commands() {
    const sc_core::sc_time tck = cycle_time(1);
    for (const ddr2::Command& c : trace_command_log_) {
        const std::size_t track = c.bank >= 0 ? static_cast<std::size_t>(c.bank) : trace_bank_tracks_.size() - 1;
        trace::Event e = tracer_->span(trace_bank_tracks_[track], ddr2::command_name(c.kind), cycle_time(c.cycle),
                                       cycle_time(c.cycle) + tck);
        if (c.row >= 0) e.arg("row", c.row);
        if (c.column >= 0) e.arg("column", c.column);
    }
    trace_command_log_.clear();
}

bool Ddr2::get_direct_mem_ptr(int, tlm::tlm_generic_payload&, tlm::tlm_dmi& dmi) {
    if (timed_) {
        // Deny the whole window so initiators do not ask again for every address.
        dmi.set_start_address(0);
        dmi.set_end_address(capacity_ - 1);
        dmi.set_granted_access(tlm::tlm_dmi::DMI_ACCESS_NONE);
        return false;
    }
    ++dmi_grants_;
    dmi.set_dmi_ptr(storage_.get());
    dmi.set_start_address(0);
    dmi.set_end_address(capacity_ - 1);
    dmi.set_granted_access(tlm::tlm_dmi::DMI_ACCESS_READ_WRITE);
    dmi.set_read_latency(latency_);
    dmi.set_write_latency(latency_);
    return true;
}

unsigned Ddr2::transport_dbg(int, tlm::tlm_generic_payload& trans) {
    const std::uint64_t address = trans.get_address();
    if (address >= capacity_) return 0;
    const unsigned length =
        static_cast<unsigned>(std::min<std::uint64_t>(trans.get_data_length(), capacity_ - address));
    if (trans.is_read())
        std::memcpy(trans.get_data_ptr(), storage_.get() + address, length);
    else if (trans.is_write())
        std::memcpy(storage_.get() + address, trans.get_data_ptr(), length);
    else
        return 0;
    return length;
}

nlohmann::ordered_json Ddr2::metrics() const {
    nlohmann::ordered_json m;
    m["model"] = kDdr2Models.name(timed_ ? Ddr2Model::Timed : Ddr2Model::Functional);
    m["size_bytes"] = capacity_;
    m["reads"] = reads_;
    m["writes"] = writes_;
    m["bytes"] = bytes_;
    m["dmi_grants"] = dmi_grants_;
    m["errors"] = errors_;
    if (!timed_) {
        m["initiators"] = initiator_stats_.metrics(initiator_names_, sc_core::sc_time_stamp());
        m["latency_percentile_resolution"] = LogHistogram::kResolution;
        return m;
    }
    const ddr2::ControllerStats& s = controller_.stats();
    const ddr2::Timing& t = controller_.timing();
    if (controller_.kind() == ddr2::ControllerKind::Mig) m["controller"] = "mig";  // ideal reports stay as they were
    m["bursts"] = s.bursts;
    m["row_hits"] = s.hits;
    m["row_misses"] = s.misses;
    m["row_conflicts"] = s.conflicts;
    m["refreshes"] = s.refreshes;
    m["contended_decisions"] = contended_decisions_;
    const double span_s = first_arrival_ < 0 ? 0.0 : cycle_time(last_completion_ - first_arrival_).to_seconds();
    m["busy_span_s"] = span_s;
    m["bandwidth_MBps"] = span_s > 0 ? static_cast<double>(bytes_) / span_s / 1e6 : 0.0;
    m["peak_bandwidth_MBps"] = 2.0 * ddr2::Geometry::beat_bytes / (static_cast<double>(t.tck_ps) * 1e-12) / 1e6;
    m["data_bus_utilization"] =
        last_completion_ > first_arrival_ && first_arrival_ >= 0
            ? static_cast<double>(s.data_cycles) / static_cast<double>(last_completion_ - first_arrival_)
            : 0.0;
    nlohmann::ordered_json ports = nlohmann::ordered_json::array();
    for (const PortState& p : ports_) {
        const double n = p.requests ? static_cast<double>(p.requests) : 1.0;
        ports.push_back({{"requests", p.requests},
                         {"reads", p.reads},
                         {"writes", p.writes},
                         {"mean_latency_ns", p.latency_sum_ns / n},
                         {"max_latency_ns", p.latency_max_ns},
                         {"mean_arbitration_wait_ns", p.queue_wait_sum_ns / n},
                         {"port_full_wait_ns", p.port_wait_sum_ns}});
    }
    m["ports"] = ports;
    m["initiators"] = initiator_stats_.metrics(initiator_names_, sc_core::sc_time_stamp());
    m["latency_percentile_resolution"] = LogHistogram::kResolution;
    return m;
}

}  // namespace rvp
