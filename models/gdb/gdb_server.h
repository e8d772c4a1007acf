// GDB remote stub: serves one gdb (or gdb-multiarch) client over TCP on 127.0.0.1 and drives the
// CPU through DebugTarget. Every call comes from the CPU's SystemC thread, so the server needs no
// locking; while it serves a halted CPU, simulated time stands still.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "models/cpu/debug.h"
#include "models/gdb/rsp_codec.h"

namespace rvp {

// A `monitor` command (gdb's qRcmd): `monitor NAME ARGS` runs `run(ARGS)`, whose text gdb prints.
// `run` is called on the CPU's thread while it is halted; it throws InputError for bad arguments
// (the message is shown to the user).
struct MonitorCommand {
    std::string name;
    std::string usage;  // e.g. "regs DEVICE"
    std::string help;   // one line
    std::function<std::string(const std::string& args)> run;
};

class GdbServer : public Debugger {
public:
    // Listens on 127.0.0.1:port at once (port 0: the system picks a free one, see port()).
    // Throws InputError when the port cannot be used.
    GdbServer(std::uint16_t port, DebugTarget& target);
    ~GdbServer() override;
    GdbServer(const GdbServer&) = delete;
    GdbServer& operator=(const GdbServer&) = delete;

    std::uint16_t port() const { return port_; }
    // Prints "robot-vp: waiting for gdb on 127.0.0.1:PORT" to stderr and blocks until a client
    // connects. Call before the CPU's first instruction; the CPU then calls halted({Attached}).
    void wait_for_client();
    bool connected() const { return client_fd_ >= 0; }
    // Adds a monitor command; `monitor help` (built in) lists them in the order added.
    void add_monitor_command(MonitorCommand command);

    ResumeAction halted(const HaltEvent& event) override;
    bool interrupt_requested() override;
    void finished(int exit_code) override;

private:
    struct InsertedPoint {
        BreakpointKind kind;
        std::uint32_t address;
        std::uint32_t length;
    };
    // What a packet asks for: an optional reply, and whether the CPU may go on.
    struct Outcome {
        std::optional<std::string> reply;  // body before framing; nullopt: send nothing
        std::optional<ResumeAction> resume;
    };

    Outcome dispatch(const std::string& packet);
    Outcome handle_query(const std::string& packet);
    Outcome handle_v_packet(const std::string& packet);
    Outcome handle_breakpoint(const std::string& packet);
    Outcome handle_resume(const std::string& packet, ResumeAction action);
    std::string read_registers();
    std::string write_registers(std::string_view hex);
    std::string read_register(std::string_view args);
    std::string write_register(std::string_view args);
    std::string read_memory(std::string_view args);
    std::string write_memory(std::string_view args, bool binary);
    std::string features_read(std::string_view args);
    std::string monitor(std::string_view hex_command);
    std::string monitor_help() const;
    std::string stop_reply(const HaltEvent& event);
    const std::string& target_xml();

    // Socket plumbing. Each returns false once the client is gone (and the server has let go).
    bool receive(bool blocking);
    std::optional<rsp::Event> next_event();
    bool send_packet(const std::string& body);
    bool send_raw(std::string_view bytes);
    void drop_client(const std::string& why, bool warn);
    void remove_all_points();

    std::uint16_t port_ = 0;
    DebugTarget& target_;
    int listen_fd_ = -1;
    int client_fd_ = -1;
    bool no_ack_ = false;
    bool client_swbreak_ = false;
    bool client_hwbreak_ = false;
    rsp::PacketReader reader_;
    std::deque<rsp::Event> events_;
    std::string last_stop_reply_ = "S05";
    std::vector<InsertedPoint> inserted_;
    std::string target_xml_;
    std::vector<MonitorCommand> monitor_commands_;
    std::chrono::steady_clock::time_point next_poll_{};
    unsigned calls_since_clock_check_ = 0;
};

}  // namespace rvp
