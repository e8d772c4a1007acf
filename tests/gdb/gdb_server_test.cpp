// GdbServer over a real loopback socket. The test plays both sides: a thread stands in for the
// CPU's SystemC thread (calling halted()/interrupt_requested() the way the CPU does), and the test
// body is the gdb client, sending packets and checking the replies byte for byte.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <map>
#include <stdexcept>
#include <thread>

#include "core/input_error.h"
#include "models/gdb/gdb_server.h"
#include "models/gdb/rsp_codec.h"
#include "models/gdb/target_description.h"

namespace {

using rvp::BreakpointKind;
using rvp::GdbServer;
using rvp::HaltEvent;
using rvp::HaltReason;
using rvp::ResumeAction;

// Registers and a small RAM window, recording every breakpoint call, so tests can check what the
// server asked of the CPU. Not a CPU: nothing executes.
class RecordingTarget : public rvp::DebugTarget {
public:
    static constexpr std::uint32_t kRamBase = 0x1000;
    static constexpr std::uint32_t kRamSize = 0x100;

    RecordingTarget() {
        for (unsigned i = 0; i < 65; ++i) registers[i] = 0x01010101u * i;
        registers[rvp::gdb::csr_regno(0x342)] = 2;  // mcause: illegal instruction
        registers[rvp::gdb::csr_regno(0xf14)] = 0;  // mhartid readable, other optional CSRs not
        for (std::uint32_t i = 0; i < kRamSize; ++i) ram[i] = static_cast<std::uint8_t>(i);
    }
    bool read_register(unsigned regno, std::uint32_t& value) override {
        const auto it = registers.find(regno);
        if (it == registers.end()) return false;
        value = it->second;
        return true;
    }
    bool write_register(unsigned regno, std::uint32_t value) override {
        if (registers.find(regno) == registers.end()) return false;
        registers[regno] = value;
        return true;
    }
    bool read_memory(std::uint32_t address, std::uint8_t* data, std::size_t length) override {
        if (address < kRamBase || address - kRamBase + length > kRamSize) return false;
        std::copy_n(&ram[address - kRamBase], length, data);
        return true;
    }
    bool write_memory(std::uint32_t address, const std::uint8_t* data, std::size_t length) override {
        if (address < kRamBase || address - kRamBase + length > kRamSize) return false;
        std::copy_n(data, length, &ram[address - kRamBase]);
        return true;
    }
    bool insert_breakpoint(BreakpointKind kind, std::uint32_t address, std::uint32_t length) override {
        calls.push_back("insert " + std::to_string(static_cast<int>(kind)) + " " + std::to_string(address) + " " +
                        std::to_string(length));
        return address != 0xdead;
    }
    bool remove_breakpoint(BreakpointKind kind, std::uint32_t address, std::uint32_t length) override {
        calls.push_back("remove " + std::to_string(static_cast<int>(kind)) + " " + std::to_string(address) + " " +
                        std::to_string(length));
        return true;
    }

    std::map<unsigned, std::uint32_t> registers;
    std::array<std::uint8_t, kRamSize> ram{};
    std::vector<std::string> calls;
};

// A minimal gdb: frames packets, checks acks and checksums, and never waits longer than 5 s.
class Client {
public:
    explicit Client(std::uint16_t port) {
        fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in address{};
        address.sin_family = AF_INET;
        address.sin_port = htons(port);
        address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        if (::connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0)
            throw std::runtime_error("cannot connect to the stub");
        timeval timeout{5, 0};
        ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    }
    ~Client() { close(); }
    void close() {
        if (fd_ >= 0) ::close(fd_);
        fd_ = -1;
    }

    void send_raw(const std::string& bytes) {
        if (::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(bytes.size()))
            throw std::runtime_error("send failed");
    }
    char read_byte() {
        char c = 0;
        const ssize_t n = ::recv(fd_, &c, 1, 0);
        if (n == 0) throw std::runtime_error("stub closed the connection");
        if (n < 0) throw std::runtime_error("timed out waiting for the stub");
        return c;
    }
    // True when the stub closes the connection (within the receive timeout).
    bool sees_close() {
        char c = 0;
        return ::recv(fd_, &c, 1, 0) == 0;
    }
    // Reads one packet, checks its checksum, acknowledges it in ack mode; returns the body.
    std::string read_packet() {
        char c = read_byte();
        while (c != '$') {
            if (c != '+') throw std::runtime_error(std::string("unexpected byte before packet: ") + c);
            c = read_byte();
        }
        std::string body;
        for (c = read_byte(); c != '#'; c = read_byte()) body += c;
        const std::string sum = {read_byte(), read_byte()};
        if (rvp::rsp::frame(body).substr(body.size() + 2) != sum)
            throw std::runtime_error("bad checksum from stub on " + body);
        if (ack_mode) send_raw("+");
        return body;
    }
    void send_packet(const std::string& body) {
        send_raw(rvp::rsp::frame(body));
        if (ack_mode) expect_ack();
    }
    void expect_ack() {
        const char c = read_byte();
        if (c != '+') throw std::runtime_error(std::string("expected '+', got ") + c);
    }
    std::string ask(const std::string& body) {
        send_packet(body);
        return read_packet();
    }
    void start_no_ack() {
        if (ask("QStartNoAckMode") != "OK") throw std::runtime_error("no-ack mode refused");
        ack_mode = false;
    }

    bool ack_mode = true;

private:
    int fd_ = -1;
};

std::string expand_run_length(const std::string& text) {
    std::string out;
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] == '*' && i + 1 < text.size() && !out.empty()) {
            out.append(static_cast<std::size_t>(text[i + 1] - 29), out.back());
            ++i;
        } else {
            out += text[i];
        }
    }
    return out;
}

// The server plus a thread that plays the CPU: attach, then follow `cpu_script`.
class GdbServerTest : public ::testing::Test {
protected:
    void start(std::function<void(GdbServer&)> cpu_script) {
        server_ = std::make_unique<GdbServer>(0, target_);
        cpu_ = std::thread([this, cpu_script] {
            server_->wait_for_client();
            cpu_script(*server_);
            cpu_done_ = true;
        });
        client_ = std::make_unique<Client>(server_->port());
    }
    // Joins the CPU thread; fails rather than hangs if the server never lets go.
    void finish_cpu() {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (!cpu_done_ && std::chrono::steady_clock::now() < deadline)
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        ASSERT_TRUE(cpu_done_) << "the CPU thread is stuck in the server";
        cpu_.join();
    }
    void TearDown() override {
        if (client_) client_->close();  // unblocks a server still waiting for packets
        if (cpu_.joinable()) cpu_.join();
    }
    // Runs like a CPU that keeps polling for Ctrl-C, up to 10 s.
    static bool poll_until_interrupt(GdbServer& server) {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (std::chrono::steady_clock::now() < deadline) {
            if (server.interrupt_requested()) return true;
            if (!server.connected()) return false;
            std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
        return false;
    }

    RecordingTarget target_;
    std::unique_ptr<GdbServer> server_;
    std::unique_ptr<Client> client_;
    std::thread cpu_;
    std::atomic<bool> cpu_done_{false};
    std::vector<ResumeAction> actions_;  // written by the CPU thread, read after finish_cpu()
};

TEST_F(GdbServerTest, HandshakeAdvertisesFeaturesAndEntersNoAckMode) {
    start([this](GdbServer& s) { actions_.push_back(s.halted({HaltReason::Attached, 0, {}})); });
    const std::string supported = client_->ask("qSupported:multiprocess+;swbreak+;hwbreak+;xmlRegisters=i386");
    EXPECT_NE(supported.find("PacketSize=4000"), std::string::npos);
    EXPECT_NE(supported.find("qXfer:features:read+"), std::string::npos);
    EXPECT_NE(supported.find("swbreak+"), std::string::npos);
    EXPECT_NE(supported.find("hwbreak+"), std::string::npos);
    EXPECT_NE(supported.find("QStartNoAckMode+"), std::string::npos);
    client_->start_no_ack();
    // No '+' comes back any more: the reply's '$' is the very next byte.
    client_->send_raw("$?#3f");
    EXPECT_EQ(client_->read_packet(), "T05thread:1;");
    EXPECT_EQ(client_->ask("qC"), "QC1");
    EXPECT_EQ(client_->ask("qAttached"), "1");
    EXPECT_EQ(client_->ask("qfThreadInfo"), "m1");
    EXPECT_EQ(client_->ask("qsThreadInfo"), "l");
    EXPECT_EQ(client_->ask("Hg0"), "OK");
    EXPECT_EQ(client_->ask("vCont?"), "vCont;c;C;s;S");
    EXPECT_EQ(client_->ask("qTStatus"), "");  // unknown: empty reply
    EXPECT_EQ(client_->ask("D"), "OK");
    finish_cpu();
    EXPECT_EQ(actions_, std::vector<ResumeAction>{ResumeAction::Detach});
}

TEST_F(GdbServerTest, RegistersReadAndWriteInTargetByteOrder) {
    start([this](GdbServer& s) { actions_.push_back(s.halted({HaltReason::Attached, 0, {}})); });
    client_->start_no_ack();
    const std::string all = expand_run_length(client_->ask("g"));
    ASSERT_EQ(all.size(), 65u * 8);
    EXPECT_EQ(all.substr(0, 8), "00000000");
    EXPECT_EQ(all.substr(8 * 32, 8), "20202020");                    // pc = 0x20202020
    EXPECT_EQ(all.substr(8 * 64, 8), "40404040");                    // f31
    EXPECT_EQ(expand_run_length(client_->ask("p383")), "02000000");  // mcause, regno 65 + 0x342
    EXPECT_EQ(client_->ask("p5a"), "xxxxxxxx");                      // regno 90: no such CSR in the target
    EXPECT_EQ(client_->ask("P20=78563412"), "OK");
    EXPECT_EQ(target_.registers[32], 0x12345678u);
    EXPECT_EQ(client_->ask("P20=7856"), "E01");
    EXPECT_EQ(client_->ask("pzz"), "E01");
    std::string g_write;
    for (unsigned i = 0; i < 65; ++i) g_write += rvp::rsp::le32_hex(1000 + i);
    EXPECT_EQ(client_->ask("G" + g_write), "OK");
    EXPECT_EQ(target_.registers[10], 1010u);
    EXPECT_EQ(target_.registers[64], 1064u);
    EXPECT_EQ(client_->ask("G123"), "E01");
    EXPECT_EQ(client_->ask("D"), "OK");
    finish_cpu();
}

TEST_F(GdbServerTest, MemoryReadWriteAndErrors) {
    start([this](GdbServer& s) { actions_.push_back(s.halted({HaltReason::Attached, 0, {}})); });
    client_->start_no_ack();
    EXPECT_EQ(client_->ask("m1010,4"), "10111213");
    // The last two bytes are readable, the rest is not: a short reply.
    EXPECT_EQ(client_->ask("m10fe,8"), "feff");
    EXPECT_EQ(client_->ask("m0,4"), "E0e");
    EXPECT_EQ(client_->ask("m10x0,4"), "E01");
    EXPECT_EQ(client_->ask("M1000,2:cafe"), "OK");
    EXPECT_EQ(target_.ram[0], 0xca);
    EXPECT_EQ(target_.ram[1], 0xfe);
    EXPECT_EQ(client_->ask("M1000,2:ca"), "E01");  // length does not match the data
    EXPECT_EQ(client_->ask("X1000,0:"), "OK");     // gdb's probe for binary writes
    // Binary write of '}', '#', '*' and 0x00, escaped as the protocol requires.
    EXPECT_EQ(client_->ask(std::string("X1004,4:}]}\x03}\x0a\x00", 15)), "OK");
    EXPECT_EQ(target_.ram[4], '}');
    EXPECT_EQ(target_.ram[5], '#');
    EXPECT_EQ(target_.ram[6], '*');
    EXPECT_EQ(target_.ram[7], 0);
    EXPECT_EQ(client_->ask("M0,1:00"), "E0e");
    EXPECT_EQ(client_->ask("D"), "OK");
    finish_cpu();
}

TEST_F(GdbServerTest, TargetDescriptionComesInChunks) {
    start([this](GdbServer& s) { actions_.push_back(s.halted({HaltReason::Attached, 0, {}})); });
    client_->start_no_ack();
    std::string xml;
    for (;;) {
        char request[64];
        std::snprintf(request, sizeof request, "qXfer:features:read:target.xml:%zx,100", xml.size());
        const std::string chunk = client_->ask(request);
        ASSERT_FALSE(chunk.empty());
        ASSERT_TRUE(chunk[0] == 'm' || chunk[0] == 'l') << chunk;
        std::string data;
        ASSERT_TRUE(rvp::rsp::unescape_binary(chunk.substr(1), data));
        ASSERT_LE(data.size(), 0x100u);
        xml += data;
        if (chunk[0] == 'l') break;
    }
    EXPECT_NE(xml.find("<architecture>riscv:rv32</architecture>"), std::string::npos);
    EXPECT_NE(xml.find("org.gnu.gdb.riscv.cpu"), std::string::npos);
    EXPECT_NE(xml.find("\"pc\" bitsize=\"32\" type=\"code_ptr\" regnum=\"32\""), std::string::npos);
    EXPECT_NE(xml.find("\"ft0\" bitsize=\"32\" type=\"ieee_single\" regnum=\"33\""), std::string::npos);
    EXPECT_NE(xml.find("\"fflags\" bitsize=\"32\" type=\"int\" regnum=\"66\""), std::string::npos);
    EXPECT_NE(xml.find("\"fcsr\" bitsize=\"32\" type=\"int\" regnum=\"68\""), std::string::npos);
    EXPECT_NE(xml.find("\"mstatus\" bitsize=\"32\" type=\"int\" regnum=\"833\""), std::string::npos);
    EXPECT_NE(xml.find("\"minstret\" bitsize=\"32\" type=\"int\" regnum=\"2883\""), std::string::npos);
    // Optional CSRs appear only when the CPU can read them.
    EXPECT_NE(xml.find("\"mhartid\""), std::string::npos);
    EXPECT_EQ(xml.find("\"mvendorid\""), std::string::npos);
    EXPECT_EQ(client_->ask("qXfer:features:read:other.xml:0,100"), "E00");
    EXPECT_EQ(client_->ask("D"), "OK");
    finish_cpu();
}

TEST_F(GdbServerTest, BreakpointAndWatchpointStopsAreReported) {
    start([this](GdbServer& s) {
        actions_.push_back(s.halted({HaltReason::Attached, 0, {}}));
        actions_.push_back(s.halted({HaltReason::Breakpoint, 0x1008, {}}));
        actions_.push_back(s.halted({HaltReason::Breakpoint, 0x100c, {}}));
        actions_.push_back(s.halted({HaltReason::Watchpoint, 0x1040, BreakpointKind::WriteWatch}));
        actions_.push_back(s.halted({HaltReason::Watchpoint, 0x1044, BreakpointKind::ReadWatch}));
        actions_.push_back(s.halted({HaltReason::Step, 0, {}}));
        actions_.push_back(s.halted({HaltReason::Trap, 0, {}}));
    });
    client_->ask("qSupported:swbreak+;hwbreak+");
    client_->start_no_ack();
    EXPECT_EQ(client_->ask("Z0,1008,4"), "OK");
    EXPECT_EQ(client_->ask("Z1,100c,2"), "OK");
    EXPECT_EQ(client_->ask("Z2,1040,4"), "OK");
    EXPECT_EQ(client_->ask("Z3,1044,1"), "OK");
    EXPECT_EQ(client_->ask("Z0,dead,4"), "E0e");  // the CPU refused
    EXPECT_EQ(client_->ask("Z9,1000,4"), "");     // unknown type: unsupported
    EXPECT_EQ(client_->ask("Z0,zz,4"), "E01");
    EXPECT_EQ(client_->ask("c"), "T05swbreak:;thread:1;");
    EXPECT_EQ(client_->ask("vCont;c"), "T05hwbreak:;thread:1;");
    EXPECT_EQ(client_->ask("c"), "T05watch:1040;thread:1;");
    EXPECT_EQ(client_->ask("C05"), "T05rwatch:1044;thread:1;");
    EXPECT_EQ(client_->ask("vCont;s:1;c"), "T05thread:1;");
    EXPECT_EQ(client_->ask("c"), "T04thread:1;");  // mcause 2, illegal instruction: SIGILL
    EXPECT_EQ(client_->ask("?"), "T04thread:1;");
    EXPECT_EQ(client_->ask("z0,1008,4"), "OK");
    EXPECT_EQ(client_->ask("D"), "OK");
    finish_cpu();
    EXPECT_EQ(actions_, (std::vector<ResumeAction>{ResumeAction::Continue, ResumeAction::Continue,
                                                   ResumeAction::Continue, ResumeAction::Continue, ResumeAction::Step,
                                                   ResumeAction::Continue, ResumeAction::Detach}));
    // Inserted 0,1,2,3, refused dead; z0 removed one; detach removes the three still planted.
    const std::vector<std::string> expected = {"insert 0 4104 4", "insert 1 4108 2",  "insert 2 4160 4",
                                               "insert 3 4164 1", "insert 0 57005 4", "remove 0 4104 4",
                                               "remove 3 4164 1", "remove 2 4160 4",  "remove 1 4108 2"};
    EXPECT_EQ(target_.calls, expected);
}

TEST_F(GdbServerTest, ContinueAndStepCanSetThePc) {
    start([this](GdbServer& s) {
        actions_.push_back(s.halted({HaltReason::Attached, 0, {}}));
        actions_.push_back(s.halted({HaltReason::Step, 0, {}}));
    });
    client_->start_no_ack();
    EXPECT_EQ(client_->ask("s1020"), "T05thread:1;");
    EXPECT_EQ(target_.registers[32], 0x1020u);
    client_->send_packet("k");
    finish_cpu();
    EXPECT_EQ(actions_, (std::vector<ResumeAction>{ResumeAction::Step, ResumeAction::Kill}));
    EXPECT_TRUE(client_->sees_close());
}

TEST_F(GdbServerTest, CtrlCInterruptsARunningCpu) {
    std::atomic<bool> polling{false};
    start([&](GdbServer& s) {
        actions_.push_back(s.halted({HaltReason::Attached, 0, {}}));
        polling = true;
        if (poll_until_interrupt(s)) actions_.push_back(s.halted({HaltReason::Interrupted, 0, {}}));
    });
    client_->start_no_ack();
    client_->send_packet("c");
    while (!polling) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    client_->send_raw("\x03");
    EXPECT_EQ(client_->read_packet(), "T02thread:1;");
    EXPECT_EQ(client_->ask("D"), "OK");
    finish_cpu();
    EXPECT_EQ(actions_, (std::vector<ResumeAction>{ResumeAction::Continue, ResumeAction::Detach}));
}

TEST_F(GdbServerTest, ClientVanishingMidRunLetsTheRunContinue) {
    std::atomic<bool> polling{false};
    bool interrupted = true;
    start([&](GdbServer& s) {
        actions_.push_back(s.halted({HaltReason::Attached, 0, {}}));
        polling = true;
        interrupted = poll_until_interrupt(s);
        // A breakpoint-like halt after the loss must not block.
        actions_.push_back(s.halted({HaltReason::Breakpoint, 0x1008, {}}));
        s.finished(0);
    });
    client_->start_no_ack();
    EXPECT_EQ(client_->ask("Z0,1008,4"), "OK");
    client_->send_packet("c");
    while (!polling) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    client_->close();
    finish_cpu();
    EXPECT_FALSE(interrupted);
    EXPECT_FALSE(server_->connected());
    EXPECT_EQ(actions_, (std::vector<ResumeAction>{ResumeAction::Continue, ResumeAction::Detach}));
    EXPECT_EQ(target_.calls, (std::vector<std::string>{"insert 0 4104 4", "remove 0 4104 4"}));
}

TEST_F(GdbServerTest, ClientVanishingWhileHaltedDetaches) {
    start([this](GdbServer& s) { actions_.push_back(s.halted({HaltReason::Attached, 0, {}})); });
    client_->ask("qSupported");
    client_->close();
    finish_cpu();
    EXPECT_EQ(actions_, std::vector<ResumeAction>{ResumeAction::Detach});
}

TEST_F(GdbServerTest, BadChecksumIsNakedAndTheRetryServed) {
    start([this](GdbServer& s) { actions_.push_back(s.halted({HaltReason::Attached, 0, {}})); });
    client_->send_raw("$qC#00");
    EXPECT_EQ(client_->read_byte(), '-');
    EXPECT_EQ(client_->ask("qC"), "QC1");
    // A reply the client NAKs is sent again.
    client_->send_raw("$?#3f");
    client_->expect_ack();
    client_->ack_mode = false;  // read without acknowledging, then NAK by hand
    const std::string reply = client_->read_packet();
    client_->send_raw("-");
    EXPECT_EQ(client_->read_packet(), reply);
    client_->send_raw("+");
    client_->ack_mode = true;
    EXPECT_EQ(client_->ask("D"), "OK");
    finish_cpu();
}

TEST_F(GdbServerTest, FinishedSendsTheExitCodeAndCloses) {
    start([this](GdbServer& s) {
        actions_.push_back(s.halted({HaltReason::Attached, 0, {}}));
        s.finished(3);
    });
    client_->start_no_ack();
    client_->send_packet("c");
    EXPECT_EQ(client_->read_packet(), "W03");
    EXPECT_TRUE(client_->sees_close());
    finish_cpu();
}

TEST_F(GdbServerTest, OtherEndsOfTheRunReportAKill) {
    start([this](GdbServer& s) {
        actions_.push_back(s.halted({HaltReason::Attached, 0, {}}));
        s.finished(-1);
    });
    client_->send_packet("c");
    EXPECT_EQ(client_->read_packet(), "X09");
    EXPECT_TRUE(client_->sees_close());
    finish_cpu();
}

// `monitor LINE` as gdb sends it (qRcmd, the line hex-encoded): the output packets' text, then "OK".
std::string monitor(Client& client, const std::string& line) {
    client.send_packet("qRcmd," + rvp::rsp::to_hex(reinterpret_cast<const std::uint8_t*>(line.data()), line.size()));
    std::string text;
    for (std::string packet = client.read_packet(); packet != "OK"; packet = client.read_packet()) {
        if (packet.empty() || packet[0] != 'O' || packet.size() > 0x4000)
            throw std::runtime_error("not an output packet within PacketSize: " + packet.substr(0, 40));
        std::vector<std::uint8_t> bytes;
        if (!rvp::rsp::from_hex(std::string_view(packet).substr(1), bytes))
            throw std::runtime_error("output packet is not hex: " + packet.substr(0, 40));
        text.append(bytes.begin(), bytes.end());
    }
    return text;
}

TEST_F(GdbServerTest, MonitorCommandsAnswerWithOutputPacketsThenOk) {
    start([this](GdbServer& s) {
        s.add_monitor_command({"pc", "pc", "the pc in hex",
                               [this](const std::string&) { return rvp::rsp::le32_hex(target_.registers[32]); }});
        s.add_monitor_command({"fill", "fill N", "N bytes of output",
                               [](const std::string& args) { return std::string(std::stoul(args), 'x'); }});
        s.add_monitor_command({"refuse", "refuse", "always a bad argument", [](const std::string&) -> std::string {
                                   throw rvp::InputError("that is not allowed");
                               }});
        actions_.push_back(s.halted({HaltReason::Attached, 0, {}}));
    });
    client_->start_no_ack();
    EXPECT_EQ(monitor(*client_, "pc"), "20202020\n");  // a newline is added to output that lacks one
    // Longer than one packet: split over several, nothing lost.
    EXPECT_EQ(monitor(*client_, "  fill   20000"), std::string(20000, 'x') + "\n");
    EXPECT_EQ(monitor(*client_, "refuse"), "monitor refuse: that is not allowed\n");
    const std::string help = monitor(*client_, "help");
    EXPECT_EQ(help,
              "robot-vp monitor commands:\n"
              "  pc      the pc in hex\n"
              "  fill N  N bytes of output\n"
              "  refuse  always a bad argument\n"
              "  help    this list\n");
    EXPECT_EQ(monitor(*client_, ""), help);
    EXPECT_EQ(monitor(*client_, "nope 1"), "unknown monitor command 'nope'\n" + help);
    EXPECT_EQ(client_->ask("qRcmd,zz"), "E01");
    EXPECT_EQ(client_->ask("D"), "OK");
    finish_cpu();
}

TEST(GdbServerPort, BusyPortIsAClearInputError) {
    RecordingTarget target;
    GdbServer first(0, target);
    try {
        GdbServer second(first.port(), target);
        FAIL() << "a second server bound the same port";
    } catch (const rvp::InputError& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("--gdb " + std::to_string(first.port())), std::string::npos) << message;
        EXPECT_NE(message.find("127.0.0.1"), std::string::npos) << message;
    }
}

}  // namespace
