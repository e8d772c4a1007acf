// The DDR2 SODIMM behind its memory controller, as a TLM-2.0 target (SystemC name "ddr2").
//
// ddr2.model = functional: what the platform's RAM model does (fixed `latency`, DMI granted), for
// fast firmware runs. ddr2.model = timed: no DMI; every access goes through the controller
// (ddr2_controller.h) and the initiator is annotated with the latency the bank state machines give.
//
// Timed mode: every initiator binds `socket` once; binding i uses port min(i, ports - 1). A
// request first consumes its annotated delay (temporal decoupling), then enters its port's queue
// (queue_depth entries; a full queue blocks the initiator). Writes are posted: b_transport returns
// as soon as the write is queued (a WriteCompletion extension's sink learns when it completed). Reads return when
// their last data beat has arrived. Whenever the controller can take the next request (the previous one's last column
// command has issued), the arbiter picks among the ports with requests waiting: round_robin, or fixed_priority (port 0
// first). Addresses are offsets into the DDR2 (the router subtracts the base).
#pragma once

#include <cstdint>
#include <deque>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <systemc>
#include <tlm>
#include <tlm_utils/multi_passthrough_target_socket.h>

#include "models/common/write_completion.h"
#include "models/ddr2/ddr2_access_info.h"
#include "models/ddr2/ddr2_controller.h"
#include "models/ddr2/ddr2_initiator_stats.h"
#include "models/ddr2/mig_controller.h"
#include "core/config.h"
#include "core/tracer.h"

namespace rvp {

class Ddr2 : public sc_core::sc_module {
public:
    tlm_utils::multi_passthrough_target_socket<Ddr2> socket;

    static config::ModelSpec config_spec();  // model "ddr2"
    // Of the default geometry (the board's 256 MiB module, the platform's DDR2 window); size() is
    // the configured one.
    static constexpr std::uint64_t capacity = ddr2::Geometry{}.capacity();

    // Throws InputError when keys contradict each other (e.g. tRC < tRAS + tRP).
    Ddr2(sc_core::sc_module_name name, const config::Section& cfg);
    ~Ddr2() override;

    // Bytes of the configured geometry (ddr2.banks x rows x columns x 8; 256 MiB by default).
    std::uint64_t size() const { return capacity_; }
    std::uint8_t* data() { return storage_.get(); }
    bool timed() const { return timed_; }
    int ports() const { return static_cast<int>(ports_.size()); }
    const ddr2::SelectedController& controller() const { return controller_; }
    // Logs the controller's commands (tests, trace tools); nullptr switches the log off.
    void set_command_log(std::vector<ddr2::Command>* log) { controller_.set_command_log(log); }
    nlohmann::ordered_json metrics() const;
    // Names the socket bindings in binding order, for the per-initiator metrics and the trace
    // (unnamed ones are "binding_N"). Before sc_start.
    void name_initiators(std::vector<std::string> names) { initiator_names_ = std::move(names); }
    // Timeline trace: bytes per initiator over ddr2.trace_bandwidth_window as counters (frame level),
    // transactions with their latency reason per initiator (transaction level), the controller's
    // commands per bank (command level); nullptr = off. `initiators`, when given, names the bindings
    // as name_initiators() does. Before sc_start.
    void set_tracer(trace::Tracer* tracer, std::vector<std::string> initiators = {});

private:
    struct ReadWaiter;
    struct Request {
        bool is_write = false;
        std::uint64_t address = 0;
        std::uint64_t length = 0;
        std::int64_t arrival = 0;               // controller cycle
        sc_core::sc_time queued_at;             // SystemC time it entered the queue
        sc_core::sc_time reached;               // SystemC time it reached the port (before a full queue's wait)
        int initiator = 0;                      // socket binding
        ReadWaiter* waiter = nullptr;           // reads: the blocked initiator
        WriteCompletion::Sink* sink = nullptr;  // writes: who wants to know when it completed
    };
    struct PortState {
        std::deque<Request> queue;
        sc_core::sc_event room;
        std::uint64_t requests = 0, reads = 0, writes = 0;
        double latency_sum_ns = 0, latency_max_ns = 0, queue_wait_sum_ns = 0, port_wait_sum_ns = 0;
    };

    void b_transport(int id, tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
    bool get_direct_mem_ptr(int id, tlm::tlm_generic_payload& trans, tlm::tlm_dmi& dmi);
    unsigned transport_dbg(int id, tlm::tlm_generic_payload& trans);
    void timed_transport(int id, tlm::tlm_generic_payload& trans);
    void scheduler();
    int pick_port();
    sc_core::sc_time cycle_time(std::int64_t cycle) const;
    // A served request's wait breakdown (`done`: its last data beat).
    void fill_info(Ddr2AccessInfo& info, const Request& request, const ddr2::AccessResult& r,
                   const sc_core::sc_time& done) const;

    struct Free {
        void operator()(std::uint8_t* p) const;
    };
    std::unique_ptr<std::uint8_t[], Free> storage_;
    bool timed_;
    sc_core::sc_time latency_;
    ddr2::SelectedController controller_;  // ddr2.controller: ideal or mig
    std::uint64_t capacity_;
    bool round_robin_;
    std::size_t queue_depth_;
    std::vector<PortState> ports_;
    int next_port_ = 0;  // round robin: the port that goes first at the next decision
    std::size_t waiting_ = 0;
    std::uint64_t contended_decisions_ = 0;  // arbiter decisions with requests on more than one port
    sc_core::sc_event arrival_;
    std::uint64_t reads_ = 0, writes_ = 0, bytes_ = 0, dmi_grants_ = 0, errors_ = 0;
    std::int64_t first_arrival_ = -1, last_completion_ = 0;

    std::vector<std::string> initiator_names_;
    ddr2::InitiatorStats initiator_stats_;
    // A served request into the per-initiator figures and the bandwidth counters.
    void count_initiator(const Request& request, const Ddr2AccessInfo& info, const sc_core::sc_time& done);

    trace::Lanes& trace_lanes(int initiator);
    void trace_access(const Request& request, const ddr2::AccessResult& r, const sc_core::sc_time& done);
    void trace_commands();
    trace::Tracer* tracer_ = nullptr;
    bool trace_transactions_ = false, trace_commands_ = false;
    sc_core::sc_time trace_bandwidth_window_;
    ddr2::BandwidthTrace trace_bandwidth_;
    std::vector<trace::Lanes> trace_lanes_;  // per binding, made on first use
    std::vector<ddr2::Command> trace_command_log_;
    std::vector<trace::Track> trace_bank_tracks_;  // one per bank, the last: all banks
};

}  // namespace rvp
