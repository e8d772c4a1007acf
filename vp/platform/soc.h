// The robot's SoC: the CPU, the interconnect and every memory and device of the address map,
// built from the effective configuration. Member names are the SystemC object names and the
// scenario keys (soc.cpu <-> `cpu:`).
#pragma once

#include <string>

#include <nlohmann/json.hpp>
#include <systemc>

#include "bus/router.h"
#include "clint/clint.h"
#include "common/run_control.h"
#include "cpu/cpu.h"
#include "memory/memory.h"
#include "plic/plic.h"
#include "simctl/simctl.h"
#include "uart/uart.h"
#include "vp/config/config.h"

namespace rvp {

class Soc : public sc_core::sc_module {
public:
    // Every model's key declarations, in the order `robot-vp list` shows them.
    static void declare(config::Registry& registry);

    Soc(sc_core::sc_module_name name, const config::Settings& settings, RunControl& run);

    // Loads an ELF into memory through the bus and points the CPU at its entry.
    // Throws InputError for a bad file or a segment outside mapped memory.
    void load_firmware(const std::string& path);

    nlohmann::ordered_json metrics() const;

    Router bus;
    Memory bram;
    Memory ddr2;
    Clint clint;
    Plic plic;
    Uart uart;
    SimCtl simctl;
    Cpu cpu;
};

}  // namespace rvp
