#include "models/gdb/gdb_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/input_error.h"
#include "core/log.h"
#include "models/gdb/target_description.h"

namespace rvp {

namespace {

constexpr const char* kComponent = "gdb";
// Advertised to gdb; the reader accepts a little more for the framing slack.
constexpr std::size_t kPacketSize = 0x4000;
// Largest memory block one 'm' reply carries (two hex digits a byte must fit in kPacketSize).
constexpr std::uint32_t kMaxMemoryReply = kPacketSize / 2 - 16;
// Text bytes per monitor output packet ('O' and two hex digits a byte within kPacketSize).
constexpr std::size_t kMonitorChunk = kPacketSize / 2 - 16;
// Ctrl-C needs a system call to notice; polling at most this often keeps the CPU loop cheap.
constexpr auto kInterruptPollPeriod = std::chrono::milliseconds(2);
constexpr unsigned kCallsPerClockCheck = 32;
constexpr int kMaxRetransmits = 5;

// GDB's own signal numbers (gdb/signals.def), which the protocol uses whatever the host.
constexpr int kSigInt = 2, kSigIll = 4, kSigTrap = 5, kSigKill = 9, kSigBus = 10, kSigSegv = 11, kSigSys = 12;

std::string hex_byte(int value) {
    char text[3];
    std::snprintf(text, sizeof text, "%02x", value & 0xff);
    return text;
}

std::string hex_u32(std::uint32_t value) {
    char text[9];
    std::snprintf(text, sizeof text, "%x", value);
    return text;
}

const std::string kErrorSyntax = "E01";  // the packet's arguments do not parse
const std::string kErrorAccess = "E0e";  // EFAULT: memory or register not accessible

bool starts_with(std::string_view text, std::string_view prefix) { return text.substr(0, prefix.size()) == prefix; }

using rsp::parse_hex_u32;

// "ADDR,LENGTH", both hex.
bool parse_address_length(std::string_view args, std::uint32_t& address, std::uint32_t& length) {
    const auto comma = args.find(',');
    if (comma == std::string_view::npos) return false;
    return parse_hex_u32(args.substr(0, comma), address) && parse_hex_u32(args.substr(comma + 1), length);
}

// Maps an unhandled trap's mcause to the signal gdb shows the user.
int signal_for_mcause(std::uint32_t mcause) {
    if (mcause & 0x80000000u) return kSigInt;
    switch (mcause) {
    case 0:
    case 4:
    case 6: return kSigBus;  // misaligned fetch, load, store
    case 1:
    case 5:
    case 7: return kSigSegv;  // access faults
    case 2: return kSigIll;   // illegal instruction
    case 8:
    case 9:
    case 11: return kSigSys;   // ecall with nobody to serve it
    default: return kSigTrap;  // ebreak and anything else
    }
}

}  // namespace

GdbServer::GdbServer(std::uint16_t port, DebugTarget& target)
    : port_(port), target_(target), reader_(kPacketSize + 64) {
    const std::string where = "127.0.0.1:" + std::to_string(port);
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (listen_fd_ < 0)
        throw InputError("--gdb " + std::to_string(port) + ": cannot create a socket: " + std::strerror(errno));
    // A previous run's connection in TIME_WAIT must not block the next run on the same port.
    const int yes = 1;
    ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(port);
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
        ::listen(listen_fd_, 1) != 0) {
        const std::string reason = std::strerror(errno);
        ::close(listen_fd_);
        listen_fd_ = -1;
        throw InputError("--gdb " + std::to_string(port) + ": cannot listen on " + where + ": " + reason +
                         " (choose another port, 1-65535)");
    }
    socklen_t size = sizeof address;
    if (::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&address), &size) == 0) port_ = ntohs(address.sin_port);
}

GdbServer::~GdbServer() {
    if (client_fd_ >= 0) ::close(client_fd_);
    if (listen_fd_ >= 0) ::close(listen_fd_);
}

void GdbServer::wait_for_client() {
    if (client_fd_ >= 0 || listen_fd_ < 0) return;
    std::fprintf(stderr, "robot-vp: waiting for gdb on 127.0.0.1:%u\n", static_cast<unsigned>(port_));
    std::fflush(stderr);
    int fd = -1;
    do {
        fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    } while (fd < 0 && errno == EINTR);
    if (fd < 0) {
        log::warning(kComponent, std::string("accepting the gdb connection failed: ") + std::strerror(errno) +
                                     "; running without debugger");
        return;
    }
    // One client per run: nobody else may attach later.
    ::close(listen_fd_);
    listen_fd_ = -1;
    const int yes = 1;
    // Replies are small and latency-bound: do not let Nagle hold them back.
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
    client_fd_ = fd;
    log::info(kComponent, "gdb connected");
}

// ---- socket plumbing ----

bool GdbServer::receive(bool blocking) {
    char buffer[4096];
    for (;;) {
        const ssize_t n = ::recv(client_fd_, buffer, sizeof buffer, blocking ? 0 : MSG_DONTWAIT);
        if (n > 0) {
            for (ssize_t i = 0; i < n; ++i)
                if (auto event = reader_.feed(buffer[i])) events_.push_back(std::move(*event));
            return true;
        }
        if (n == 0) {
            drop_client("gdb closed the connection", true);
            return false;
        }
        if (errno == EINTR) continue;
        if (!blocking && (errno == EAGAIN || errno == EWOULDBLOCK)) return true;
        drop_client(std::string("reading from gdb failed: ") + std::strerror(errno), true);
        return false;
    }
}

std::optional<rsp::Event> GdbServer::next_event() {
    while (events_.empty()) {
        if (client_fd_ < 0 || !receive(true)) return std::nullopt;
    }
    rsp::Event event = std::move(events_.front());
    events_.pop_front();
    return event;
}

bool GdbServer::send_raw(std::string_view bytes) {
    while (!bytes.empty()) {
        if (client_fd_ < 0) return false;
        // MSG_NOSIGNAL: a vanished client must give an error here, not kill the run with SIGPIPE.
        const ssize_t n = ::send(client_fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
        if (n < 0) {
            if (errno == EINTR) continue;
            drop_client(std::string("writing to gdb failed: ") + std::strerror(errno), true);
            return false;
        }
        bytes.remove_prefix(static_cast<std::size_t>(n));
    }
    return true;
}

bool GdbServer::send_packet(const std::string& body) {
    const std::string framed = rsp::frame(body);
    for (int attempt = 0; attempt <= kMaxRetransmits; ++attempt) {
        if (!send_raw(framed)) return false;
        if (no_ack_) return true;
        // Wait for the client's verdict; a packet arriving instead counts as an acknowledgement.
        for (;;) {
            if (events_.empty() && !receive(true)) return false;
            const rsp::Event& event = events_.front();
            if (event.kind == rsp::Event::Kind::Ack) {
                events_.pop_front();
                return true;
            }
            if (event.kind == rsp::Event::Kind::Nak) {
                events_.pop_front();
                break;  // retransmit
            }
            if (event.kind == rsp::Event::Kind::Interrupt) {
                events_.pop_front();
                continue;
            }
            return true;
        }
    }
    drop_client("gdb rejected a reply " + std::to_string(kMaxRetransmits + 1) + " times", true);
    return false;
}

void GdbServer::remove_all_points() {
    // Newest first, so overlapping points come off in the reverse order they went on.
    for (auto it = inserted_.rbegin(); it != inserted_.rend(); ++it)
        target_.remove_breakpoint(it->kind, it->address, it->length);
    inserted_.clear();
}

void GdbServer::drop_client(const std::string& why, bool warn) {
    if (client_fd_ < 0) return;
    ::close(client_fd_);
    client_fd_ = -1;
    events_.clear();
    remove_all_points();
    if (warn)
        log::warning(kComponent, why + "; the run continues without debugger");
    else
        log::info(kComponent, why);
}

// ---- Debugger ----

ResumeAction GdbServer::halted(const HaltEvent& event) {
    if (client_fd_ < 0) return ResumeAction::Detach;
    last_stop_reply_ = stop_reply(event);
    // Attached: gdb asks with '?' once it has set up; every other halt answers a pending c/s.
    if (event.reason != HaltReason::Attached && !send_packet(last_stop_reply_)) return ResumeAction::Detach;
    for (;;) {
        std::optional<rsp::Event> incoming = next_event();
        if (!incoming) return ResumeAction::Detach;
        switch (incoming->kind) {
        case rsp::Event::Kind::Ack:
        case rsp::Event::Kind::Nak:
        case rsp::Event::Kind::Interrupt: continue;  // stray acks, or Ctrl-C while already stopped: nothing to do
        case rsp::Event::Kind::Corrupt:
            log::warning(kComponent, "bad packet from gdb: " + incoming->problem);
            if (!no_ack_)
                send_raw("-");
            else if (!send_packet(kErrorSyntax))
                return ResumeAction::Detach;
            continue;
        case rsp::Event::Kind::Packet: break;
        }
        if (!no_ack_ && !send_raw("+")) return ResumeAction::Detach;
        const Outcome outcome = dispatch(incoming->payload);
        if (outcome.reply && !send_packet(*outcome.reply)) return ResumeAction::Detach;
        if (outcome.resume) {
            switch (*outcome.resume) {
            case ResumeAction::Detach: drop_client("gdb detached; the run continues", false); break;
            case ResumeAction::Kill: drop_client("gdb killed the run", false); break;
            case ResumeAction::Continue:
            case ResumeAction::Step:
                // Poll at the first chance: a Ctrl-C may already be on its way.
                next_poll_ = std::chrono::steady_clock::now();
                calls_since_clock_check_ = kCallsPerClockCheck - 1;
                break;
            }
            return *outcome.resume;
        }
        if (client_fd_ < 0) return ResumeAction::Detach;
    }
}

bool GdbServer::interrupt_requested() {
    if (client_fd_ < 0) return false;
    // Reading the host clock costs about 200 ns on these virtual machines: look at it only every
    // few calls, so a CPU with a tiny quantum does not pay for it on each synchronisation.
    if (++calls_since_clock_check_ < kCallsPerClockCheck) return false;
    calls_since_clock_check_ = 0;
    const auto now = std::chrono::steady_clock::now();
    if (now < next_poll_) return false;
    next_poll_ = now + kInterruptPollPeriod;
    if (!receive(false)) return false;
    // gdb sends nothing else while the target runs; anything else waits for the next halt.
    for (auto it = events_.begin(); it != events_.end(); ++it) {
        if (it->kind == rsp::Event::Kind::Interrupt) {
            events_.erase(it);
            return true;
        }
    }
    return false;
}

void GdbServer::finished(int exit_code) {
    if (client_fd_ < 0) return;
    // W: exited with a code; X: ended some other way (trap, time limit): shown as killed.
    const std::string body = exit_code >= 0 ? "W" + hex_byte(exit_code) : "X" + hex_byte(kSigKill);
    const std::string framed = rsp::frame(body);
    if (send_raw(framed) && !no_ack_) {
        // Give gdb a moment to acknowledge so it does not see the connection vanish first.
        pollfd waiting{client_fd_, POLLIN, 0};
        if (::poll(&waiting, 1, 500) > 0) receive(false);
    }
    drop_client("run ended (exit code " + std::to_string(exit_code) + "); gdb told", false);
}

// ---- packets ----

GdbServer::Outcome GdbServer::dispatch(const std::string& packet) {
    if (packet.empty()) return {std::string(), std::nullopt};
    const std::string_view args = std::string_view(packet).substr(1);
    switch (packet[0]) {
    case '?': return {last_stop_reply_, std::nullopt};
    case 'g': return {read_registers(), std::nullopt};
    case 'G': return {write_registers(args), std::nullopt};
    case 'p': return {read_register(args), std::nullopt};
    case 'P': return {write_register(args), std::nullopt};
    case 'm': return {read_memory(args), std::nullopt};
    case 'M': return {write_memory(args, false), std::nullopt};
    case 'X': return {write_memory(args, true), std::nullopt};
    case 'Z':
    case 'z': return handle_breakpoint(packet);
    case 'c':
    case 'C': return handle_resume(packet, ResumeAction::Continue);
    case 's':
    case 'S': return handle_resume(packet, ResumeAction::Step);
    case 'D': return {std::string("OK"), ResumeAction::Detach};
    case 'k': return {std::nullopt, ResumeAction::Kill};  // gdb waits for no reply to 'k'
    case 'H': return {std::string("OK"), std::nullopt};   // one thread: any selection is it
    case 'T': return {args == "1" || args == "-1" ? std::string("OK") : std::string("E01"), std::nullopt};
    case 'q':
    case 'Q': return handle_query(packet);
    case 'v': return handle_v_packet(packet);
    default: return {std::string(), std::nullopt};  // empty reply: not supported
    }
}

GdbServer::Outcome GdbServer::handle_query(const std::string& packet) {
    const std::string_view text = packet;
    if (starts_with(text, "qSupported")) {
        // The client's features follow the ':' as name+, name- or name=value, ';'-separated.
        const std::string_view features = text.size() > 11 ? text.substr(11) : std::string_view();
        client_swbreak_ = features.find("swbreak+") != std::string_view::npos;
        client_hwbreak_ = features.find("hwbreak+") != std::string_view::npos;
        char reply[160];
        std::snprintf(reply, sizeof reply, "PacketSize=%zx;QStartNoAckMode+;qXfer:features:read+;swbreak+;hwbreak+",
                      kPacketSize);
        return {std::string(reply), std::nullopt};
    }
    if (text == "QStartNoAckMode") {
        // The OK itself still travels in ack mode; only later packets go without.
        if (!send_packet("OK")) return {std::nullopt, std::nullopt};
        no_ack_ = true;
        return {std::nullopt, std::nullopt};
    }
    if (starts_with(text, "qRcmd,")) return {monitor(text.substr(6)), std::nullopt};
    if (starts_with(text, "qXfer:features:read:")) return {features_read(text.substr(20)), std::nullopt};
    if (text == "qC") return {std::string("QC1"), std::nullopt};
    // 1: gdb attached to a running system, so quitting gdb detaches and the run goes on.
    if (starts_with(text, "qAttached")) return {std::string("1"), std::nullopt};
    if (text == "qfThreadInfo") return {std::string("m1"), std::nullopt};
    if (text == "qsThreadInfo") return {std::string("l"), std::nullopt};
    return {std::string(), std::nullopt};
}

GdbServer::Outcome GdbServer::handle_v_packet(const std::string& packet) {
    const std::string_view text = packet;
    if (text == "vCont?") return {std::string("vCont;c;C;s;S"), std::nullopt};
    if (starts_with(text, "vCont;")) {
        // One thread: the first action is the one that applies to it.
        std::string_view action = text.substr(6);
        action = action.substr(0, action.find_first_of(";:"));
        if (action.empty()) return {kErrorSyntax, std::nullopt};
        switch (action[0]) {
        case 'c':
        case 'C': return {std::nullopt, ResumeAction::Continue};
        case 's':
        case 'S': return {std::nullopt, ResumeAction::Step};
        default: return {kErrorSyntax, std::nullopt};
        }
    }
    if (starts_with(text, "vKill")) return {std::string("OK"), ResumeAction::Kill};
    return {std::string(), std::nullopt};
}

GdbServer::Outcome GdbServer::handle_resume(const std::string& packet, ResumeAction action) {
    // c/s [ADDR]; C/S SIG[;ADDR]. Signals mean nothing to bare-metal firmware and are dropped.
    std::string_view args = std::string_view(packet).substr(1);
    if (packet[0] == 'C' || packet[0] == 'S') {
        const auto semicolon = args.find(';');
        args = semicolon == std::string_view::npos ? std::string_view() : args.substr(semicolon + 1);
    }
    if (!args.empty()) {
        std::uint32_t address = 0;
        if (!parse_hex_u32(args, address)) return {kErrorSyntax, std::nullopt};
        if (!target_.write_register(gdb::kPcRegno, address)) return {kErrorAccess, std::nullopt};
    }
    return {std::nullopt, action};
}

GdbServer::Outcome GdbServer::handle_breakpoint(const std::string& packet) {
    // Ztype,addr,kind[;conditions] (we never advertise conditions, so gdb sends none).
    const bool insert = packet[0] == 'Z';
    std::string_view args = std::string_view(packet).substr(1);
    args = args.substr(0, args.find(';'));
    if (args.size() < 2 || args[1] != ',') return {kErrorSyntax, std::nullopt};
    BreakpointKind kind{};
    switch (args[0]) {
    case '0': kind = BreakpointKind::Software; break;
    case '1': kind = BreakpointKind::Hardware; break;
    case '2': kind = BreakpointKind::WriteWatch; break;
    case '3': kind = BreakpointKind::ReadWatch; break;
    case '4': kind = BreakpointKind::AccessWatch; break;
    default: return {std::string(), std::nullopt};
    }
    std::uint32_t address = 0, length = 0;
    if (!parse_address_length(args.substr(2), address, length)) return {kErrorSyntax, std::nullopt};
    if (insert) {
        if (!target_.insert_breakpoint(kind, address, length)) return {kErrorAccess, std::nullopt};
        inserted_.push_back({kind, address, length});
        return {std::string("OK"), std::nullopt};
    }
    if (!target_.remove_breakpoint(kind, address, length)) return {kErrorAccess, std::nullopt};
    const auto it = std::find_if(inserted_.begin(), inserted_.end(), [&](const InsertedPoint& p) {
        return p.kind == kind && p.address == address && p.length == length;
    });
    if (it != inserted_.end()) inserted_.erase(it);
    return {std::string("OK"), std::nullopt};
}

std::string GdbServer::read_registers() {
    std::string hex;
    hex.reserve(gdb::kGPacketRegisters * 8);
    for (unsigned regno = 0; regno < gdb::kGPacketRegisters; ++regno) {
        std::uint32_t value = 0;
        // 'x' digits tell gdb the register exists but has no value to show.
        hex += target_.read_register(regno, value) ? rsp::le32_hex(value) : std::string(8, 'x');
    }
    return rsp::run_length_encode(hex);
}

std::string GdbServer::write_registers(std::string_view hex) {
    if (hex.size() % 8 != 0 || hex.size() / 8 > gdb::kGPacketRegisters) return kErrorSyntax;
    std::vector<std::uint32_t> values;
    for (std::size_t i = 0; i < hex.size(); i += 8) {
        std::uint32_t value = 0;
        if (!rsp::parse_le32_hex(hex.substr(i, 8), value)) return kErrorSyntax;
        values.push_back(value);
    }
    bool all_written = true;
    for (unsigned regno = 0; regno < values.size(); ++regno)
        all_written = target_.write_register(regno, values[regno]) && all_written;
    return all_written ? "OK" : kErrorAccess;
}

std::string GdbServer::read_register(std::string_view args) {
    std::uint32_t regno = 0, value = 0;
    if (!parse_hex_u32(args, regno)) return kErrorSyntax;
    if (!target_.read_register(regno, value)) return "xxxxxxxx";
    return rsp::run_length_encode(rsp::le32_hex(value));
}

std::string GdbServer::write_register(std::string_view args) {
    const auto equals = args.find('=');
    std::uint32_t regno = 0, value = 0;
    if (equals == std::string_view::npos || !parse_hex_u32(args.substr(0, equals), regno) ||
        !rsp::parse_le32_hex(args.substr(equals + 1), value))
        return kErrorSyntax;
    return target_.write_register(regno, value) ? "OK" : kErrorAccess;
}

std::string GdbServer::read_memory(std::string_view args) {
    std::uint32_t address = 0, length = 0;
    if (!parse_address_length(args, address, length)) return kErrorSyntax;
    // A shorter reply is allowed; gdb asks again for the rest.
    length = std::min(length, kMaxMemoryReply);
    std::vector<std::uint8_t> bytes(length);
    if (length > 0 && !target_.read_memory(address, bytes.data(), length)) {
        // Part of the range is unmapped: return the readable head, byte by byte.
        std::uint32_t readable = 0;
        while (readable < length && target_.read_memory(address + readable, &bytes[readable], 1)) ++readable;
        if (readable == 0) return kErrorAccess;
        bytes.resize(readable);
    }
    return rsp::run_length_encode(rsp::to_hex(bytes.data(), bytes.size()));
}

std::string GdbServer::write_memory(std::string_view args, bool binary) {
    const auto colon = args.find(':');
    std::uint32_t address = 0, length = 0;
    if (colon == std::string_view::npos || !parse_address_length(args.substr(0, colon), address, length))
        return kErrorSyntax;
    const std::string_view data = args.substr(colon + 1);
    std::vector<std::uint8_t> bytes;
    if (binary) {
        std::string raw;
        if (!rsp::unescape_binary(data, raw)) return kErrorSyntax;
        bytes.assign(raw.begin(), raw.end());
    } else if (!rsp::from_hex(data, bytes)) {
        return kErrorSyntax;
    }
    if (bytes.size() != length) return kErrorSyntax;
    if (length == 0) return "OK";  // gdb probes X support with an empty write
    return target_.write_memory(address, bytes.data(), length) ? "OK" : kErrorAccess;
}

const std::string& GdbServer::target_xml() {
    if (target_xml_.empty()) {
        std::vector<gdb::CsrName> csrs = gdb::required_csrs();
        for (const gdb::CsrName& csr : gdb::optional_csrs()) {
            std::uint32_t value = 0;
            if (target_.read_register(gdb::csr_regno(csr.number), value)) csrs.push_back(csr);
        }
        target_xml_ = gdb::riscv32_target_xml(csrs);
    }
    return target_xml_;
}

std::string GdbServer::features_read(std::string_view args) {
    // ANNEX:OFFSET,LENGTH; only target.xml exists (one document holds every feature).
    const auto colon = args.find(':');
    if (colon == std::string_view::npos) return kErrorSyntax;
    if (args.substr(0, colon) != "target.xml") return "E00";
    std::uint32_t offset = 0, length = 0;
    if (!parse_address_length(args.substr(colon + 1), offset, length)) return kErrorSyntax;
    const std::string& xml = target_xml();
    if (offset >= xml.size()) return "l";
    const std::size_t count = std::min<std::size_t>(length, xml.size() - offset);
    const bool last = offset + count >= xml.size();
    return (last ? "l" : "m") + rsp::escape_binary(std::string_view(xml).substr(offset, count));
}

void GdbServer::add_monitor_command(MonitorCommand command) { monitor_commands_.push_back(std::move(command)); }

std::string GdbServer::monitor_help() const {
    std::size_t width = 4;
    for (const MonitorCommand& c : monitor_commands_) width = std::max(width, c.usage.size());
    std::string text = "robot-vp monitor commands:\n";
    auto line = [&](const std::string& usage, const std::string& help) {
        text += "  " + usage + std::string(width + 2 - usage.size(), ' ') + help + "\n";
    };
    for (const MonitorCommand& c : monitor_commands_) line(c.usage, c.help);
    line("help", "this list");
    return text;
}

std::string GdbServer::monitor(std::string_view hex_command) {
    // qRcmd,HEX: the command line as typed after `monitor`; the output goes as O packets, which
    // gdb prints, and OK ends the command.
    std::vector<std::uint8_t> bytes;
    if (!rsp::from_hex(hex_command, bytes)) return kErrorSyntax;
    const std::string line(bytes.begin(), bytes.end());
    const auto name_start = line.find_first_not_of(' ');
    const auto name_end = line.find(' ', name_start);
    const std::string name = name_start == std::string::npos ? "" : line.substr(name_start, name_end - name_start);
    const auto args_start = name_end == std::string::npos ? std::string::npos : line.find_first_not_of(' ', name_end);
    const std::string args = args_start == std::string::npos ? "" : line.substr(args_start);
    std::string output;
    if (name.empty() || name == "help") {
        output = monitor_help();
    } else {
        const auto it = std::find_if(monitor_commands_.begin(), monitor_commands_.end(),
                                     [&](const MonitorCommand& c) { return c.name == name; });
        if (it == monitor_commands_.end()) {
            output = "unknown monitor command '" + name + "'\n" + monitor_help();
        } else {
            try {
                output = it->run(args);
            } catch (const InputError& e) {
                output = std::string("monitor ") + name + ": " + e.what() + "\n";
            }
        }
    }
    if (!output.empty() && output.back() != '\n') output += '\n';
    // Console output packets (O + hex), each within the packet size, then the end of the command.
    for (std::size_t at = 0; at < output.size(); at += kMonitorChunk) {
        const std::size_t count = std::min(kMonitorChunk, output.size() - at);
        if (!send_packet("O" + rsp::to_hex(reinterpret_cast<const std::uint8_t*>(output.data() + at), count)))
            return "OK";  // the client is gone; nobody reads the reply
    }
    return "OK";
}

std::string GdbServer::stop_reply(const HaltEvent& event) {
    int signal = kSigTrap;
    std::string detail;
    switch (event.reason) {
    case HaltReason::Attached:
    case HaltReason::Step: break;
    case HaltReason::Interrupted: signal = kSigInt; break;
    case HaltReason::Breakpoint:
        // Name the kind only for points gdb itself planted, and only if it asked for the names.
        for (const InsertedPoint& point : inserted_) {
            if (point.address != event.address) continue;
            if (point.kind == BreakpointKind::Software && client_swbreak_) {
                detail = "swbreak:;";
                break;
            }
            if (point.kind == BreakpointKind::Hardware && client_hwbreak_) detail = "hwbreak:;";
        }
        break;
    case HaltReason::Watchpoint: {
        const char* name = event.watch_kind == BreakpointKind::ReadWatch     ? "rwatch"
                           : event.watch_kind == BreakpointKind::AccessWatch ? "awatch"
                                                                             : "watch";
        detail = std::string(name) + ":" + hex_u32(event.address) + ";";
        break;
    }
    case HaltReason::Trap: {
        std::uint32_t mcause = 0;
        if (target_.read_register(gdb::csr_regno(0x342), mcause)) signal = signal_for_mcause(mcause);
        break;
    }
    }
    return "T" + hex_byte(signal) + detail + "thread:1;";
}

}  // namespace rvp
