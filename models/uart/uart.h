// Console UART with the Xilinx AXI UART Lite register layout (PG142): 16-byte RX and TX FIFOs,
// 8-N-1 framing at `uart.baud` (one byte = 10 bit times on the line), an interrupt pulse when the
// RX FIFO becomes non-empty or the TX FIFO becomes empty (if enabled). Transmitted bytes go to the
// report and, if `uart.console`, to standard output. The scenario can feed the RX line
// (`uart.rx_input` from `uart.rx_start` on, at line rate); bytes arriving at a full FIFO are lost and
// counted as overruns, as on the real core.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "common/register_device.h"
#include "vp/config/config.h"

namespace rvp {

class Uart : public RegisterDevice {
public:
    static constexpr std::size_t fifo_depth = 16;
    static config::ModelSpec config_spec();  // model "uart"
    static const std::vector<RegisterSpec>& register_table();
    // Register offsets, from the same table.
#define RVP_REGS_FILE "uart/uart_regs.def"
#include "common/register_offsets.inc"
#undef RVP_REGS_FILE

    SC_HAS_PROCESS(Uart);
    Uart(sc_core::sc_module_name name, const config::Section& cfg);

    std::function<void(bool)> irq;  // interrupt line to the interrupt controller

    // Puts a byte on the RX line now (it lands in the FIFO one byte time later).
    void receive(std::uint8_t byte);
    const std::string& tx_text() const { return tx_text_; }
    nlohmann::ordered_json metrics() const;

private:
    void transmitter();   // SC_THREAD: drains the TX FIFO at line rate
    void rx_feeder();     // SC_THREAD: plays uart.rx_input onto the RX line
    void rx_arrive(std::uint8_t byte);
    std::uint32_t status();
    void control(std::uint32_t value);
    void pulse_irq();

    sc_core::sc_time byte_time_;
    bool console_;
    std::string rx_input_;
    sc_core::sc_time rx_start_;
    std::deque<std::uint8_t> tx_fifo_, rx_fifo_;
    bool interrupts_enabled_ = false, overrun_ = false;
    sc_core::sc_event tx_kick_;
    std::string tx_text_;
    std::uint64_t tx_bytes_ = 0, rx_bytes_ = 0, rx_overruns_ = 0, tx_full_writes_ = 0;
};

}  // namespace rvp
