#include "models/uart/uart.h"

#include <cctype>
#include <cstdio>

#include "core/log.h"

namespace rvp {

config::ModelSpec Uart::config_spec() {
    return config_spec("uart", "Console UART (Xilinx AXI UART Lite register layout, 8-N-1)", "115200", true, true);
}

config::ModelSpec Uart::config_spec(const std::string& model, const std::string& doc, const std::string& default_baud,
                                    bool default_console, bool default_tx_text) {
    using config::Kind;
    return {model,
            doc,
            {{"baud", Kind::Baud, default_baud, "300", "4000000", {}, "Line rate in bits per second"},
             {"console",
              Kind::Boolean,
              default_console ? "true" : "false",
              "",
              "",
              {},
              "Copy transmitted bytes to the VP's standard output"},
             {"tx_text",
              Kind::Boolean,
              default_tx_text ? "true" : "false",
              "",
              "",
              {},
              "Record transmitted bytes in the report as text (metric tx_text)"},
             {"flow_control", Kind::Choice, kFlowControls.name(FlowControl::None), "", "", kFlowControls.names(),
              "rtscts: hold transmission while CTS is deasserted, drop RTS when the RX FIFO is nearly full"},
             {"rx_input",
              Kind::String,
              "",
              "",
              "",
              {},
              "Bytes played onto the RX line (C escapes \\n \\r \\t \\\\ \\xHH allowed)"},
             {"rx_start", Kind::Time, "0s", "0s", "", {}, "When the RX line starts playing rx_input"}}};
}

const std::vector<RegisterSpec>& Uart::register_table() {
#define RVP_REGS_FILE "models/uart/uart_regs.def"
    static const std::vector<RegisterSpec> table = {
#include "models/common/register_specs.inc"
    };
#undef RVP_REGS_FILE
    return table;
}

namespace {
#define RVP_REGS_FILE "models/uart/uart_regs.def"
#include "models/common/register_fields.inc"
#undef RVP_REGS_FILE

std::string unescape(const std::string& s) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] != '\\' || i + 1 == s.size()) {
            out += s[i];
            continue;
        }
        const char c = s[++i];
        switch (c) {
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case '\\': out += '\\'; break;
        case 'x':
            if (i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
                std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
                out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
                i += 2;
                break;
            }
            [[fallthrough]];
        default: out += '\\'; out += c;
        }
    }
    return out;
}
}  // namespace

Uart::Uart(sc_core::sc_module_name name, const config::Section& cfg)
    : RegisterDevice(name, register_table()),
      byte_time_(sc_core::sc_time(10.0 / static_cast<double>(cfg.baud("baud")), sc_core::SC_SEC)),
      console_(cfg.boolean("console")),
      record_tx_text_(cfg.boolean("tx_text")),
      flow_control_(cfg.choice(kFlowControls, "flow_control") == FlowControl::RtsCts),
      rx_input_(unescape(cfg.string("rx_input"))),
      rx_start_(sc_core::sc_time::from_value(static_cast<sc_dt::uint64>(cfg.time_ps("rx_start")))) {
    registers.on_read(
        RX_FIFO,
        [this]() -> std::uint32_t {
            if (rx_fifo_.empty()) return 0;
            const std::uint8_t b = rx_fifo_.front();
            rx_fifo_.pop_front();
            update_rts();
            return b;
        },
        [this]() -> std::uint32_t { return rx_fifo_.empty() ? 0 : rx_fifo_.front(); });
    registers.on_write(TX_FIFO, [this](std::uint32_t v) {
        if (tx_fifo_.size() >= fifo_depth) {
            ++tx_full_writes_;  // the core drops writes to a full FIFO
            return;
        }
        tx_fifo_.push_back(static_cast<std::uint8_t>(v));
        tx_kick_.notify(sc_core::SC_ZERO_TIME);
    });
    registers.on_read(
        STAT,
        [this] {
            const std::uint32_t s = status();
            overrun_ = false;  // error bits clear on read
            return s;
        },
        [this] { return status(); });
    registers.on_write(CTRL, [this](std::uint32_t v) { control(v); });
    SC_THREAD(transmitter);
    if (!rx_input_.empty()) SC_THREAD(rx_feeder);
}

std::uint32_t Uart::status() const {
    std::uint32_t s = 0;
    if (!rx_fifo_.empty()) s |= STAT_RX_VALID;
    if (rx_fifo_.size() >= fifo_depth) s |= STAT_RX_FULL;
    if (tx_fifo_.empty()) s |= STAT_TX_EMPTY;
    if (tx_fifo_.size() >= fifo_depth) s |= STAT_TX_FULL;
    if (interrupts_enabled_) s |= STAT_INTR_EN;
    if (overrun_) s |= STAT_OVERRUN;
    return s;
}

void Uart::control(std::uint32_t value) {
    if (value & CTRL_RST_TX) tx_fifo_.clear();
    if (value & CTRL_RST_RX) rx_fifo_.clear();
    update_rts();
    interrupts_enabled_ = value & CTRL_ENABLE_INTR;
}

void Uart::reset_state() {
    tx_fifo_.clear();
    rx_fifo_.clear();
    interrupts_enabled_ = overrun_ = false;
    ++tx_epoch_;  // a byte on the TX line is cut off, not delivered
    tx_reset_.notify(sc_core::SC_ZERO_TIME);
    update_rts();
}

void Uart::pulse_irq() {
    if (!interrupts_enabled_ || !irq) return;
    irq(true);
    irq(false);
}

void Uart::set_cts(bool asserted) {
    cts_ = asserted;
    if (asserted) cts_kick_.notify(sc_core::SC_ZERO_TIME);
}

void Uart::update_rts() {
    // Two bytes of headroom: one may already be on the line when the peer sees RTS drop.
    const bool ready = rx_fifo_.size() + 2 < fifo_depth;
    if (ready == rts_) return;
    rts_ = ready;
    if (flow_control_ && rts_changed) rts_changed(ready);
}

void Uart::transmitter() {
    for (;;) {
        while (tx_fifo_.empty()) wait(tx_kick_);
        if (flow_control_ && !cts_) {
            ++cts_stalls_;
            while (!cts_) wait(cts_kick_);
            continue;
        }
        const std::uint64_t epoch = tx_epoch_;
        wait(byte_time_, tx_reset_);       // start bit, 8 data bits, stop bit
        if (epoch != tx_epoch_) continue;  // device reset while the byte was on the line
        if (tx_fifo_.empty()) continue;    // FIFO reset while the byte was on the line
        const char c = static_cast<char>(tx_fifo_.front());
        tx_fifo_.pop_front();
        ++tx_bytes_;
        if (record_tx_text_) tx_text_ += c;
        if (tx_line) tx_line(static_cast<std::uint8_t>(c));
        if (console_ && log::console()) {
            // A line goes out at its newline (stdout is line-buffered on a terminal): the progress
            // line steps aside for it.
            if (c == '\n') log::before_terminal_output();
            std::fputc(c, stdout);
            if (c == '\n') {
                std::fflush(stdout);
                log::after_terminal_output();
            }
        }
        if (tx_fifo_.empty()) pulse_irq();
    }
}

void Uart::receive(std::uint8_t byte) { rx_arrive(byte); }

void Uart::rx_arrive(std::uint8_t byte) {
    ++rx_bytes_;
    if (rx_fifo_.size() >= fifo_depth) {
        overrun_ = true;
        ++rx_overruns_;
        return;
    }
    const bool was_empty = rx_fifo_.empty();
    rx_fifo_.push_back(byte);
    update_rts();
    if (was_empty) pulse_irq();
}

void Uart::rx_feeder() {
    wait(rx_start_);
    for (const char c : rx_input_) {
        wait(byte_time_);
        rx_arrive(static_cast<std::uint8_t>(c));
    }
}

nlohmann::ordered_json Uart::metrics() const {
    return {{"tx_text", tx_text_},         {"tx_bytes", tx_bytes_},         {"rx_bytes", rx_bytes_},
            {"rx_overruns", rx_overruns_}, {"tx_dropped", tx_full_writes_}, {"cts_stalls", cts_stalls_}};
}

}  // namespace rvp
