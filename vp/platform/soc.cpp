#include "vp/platform/soc.h"

#include <cstring>

#include "cpu/elf_loader.h"
#include "vp/platform/address_map.h"

namespace rvp {

namespace {
sc_core::sc_time ps(std::int64_t v) { return sc_core::sc_time::from_value(static_cast<sc_dt::uint64>(v)); }
}  // namespace

void Soc::declare(config::Registry& registry) {
    registry.add(Cpu::config_spec());
    registry.add(Memory::bram_spec());
    registry.add(Memory::ddr2_spec());
    registry.add(Clint::config_spec());
    registry.add(Plic::config_spec());
    registry.add(Uart::config_spec());
    registry.add(SimCtl::config_spec());
}

Soc::Soc(sc_core::sc_module_name name, const config::Settings& settings, RunControl& run)
    : sc_module(name),
      bus("bus"),
      bram("bram", settings.section("bram").size_bytes("size"), sc_core::SC_ZERO_TIME, sc_core::SC_ZERO_TIME),
      ddr2("ddr2", region("ddr2").size, ps(settings.section("ddr2").time_ps("latency")),
           ps(settings.section("ddr2").time_ps("latency"))),
      clint("clint", settings.section("clint")),
      plic("plic"),
      uart("uart", settings.section("uart")),
      simctl("simctl", settings.section("simctl"), run),
      cpu("cpu", settings.section("cpu"), run) {
    cpu.bus.bind(bus.initiators);

    // Targets bind in address-map order; region i of the table is target socket i.
    unsigned index = 0;
    for (const MapRegion& r : address_map) {
        const std::string n = r.name;
        std::uint64_t size = r.size;
        if (n == "bram") {
            bus.targets.bind(bram.socket);
            size = bram.size();
        } else if (n == "ddr2") bus.targets.bind(ddr2.socket);
        else if (n == "clint") bus.targets.bind(clint.socket);
        else if (n == "plic") bus.targets.bind(plic.socket);
        else if (n == "uart") bus.targets.bind(uart.socket);
        else if (n == "simctl") bus.targets.bind(simctl.socket);
        else throw std::logic_error("address map region '" + n + "' has no model in the SoC");
        bus.map(n, r.base, size, index++);
    }

    clint.timer_irq = [this](bool level) { cpu.set_irq(7, level); };
    clint.software_irq = [this](bool level) { cpu.set_irq(3, level); };
    plic.external_irq = [this](bool level) { cpu.set_irq(11, level); };
    uart.irq = [this](bool level) { plic.set_source(region("uart").irq, level); };
}

namespace {
// The loader's view of the platform: the address map decodes, and only memories take ELF bytes
// (a segment aimed at a device window or at no region at all is refused). Works before elaboration
// ends, when the router's sockets cannot be used yet.
struct LoadPort : tlm::tlm_fw_transport_if<> {
    const Router& bus;
    Memory& bram;
    Memory& ddr2;
    LoadPort(const Router& r, Memory& b, Memory& d) : bus(r), bram(b), ddr2(d) {}
    void b_transport(tlm::tlm_generic_payload& t, sc_core::sc_time&) override {
        t.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
    }
    tlm::tlm_sync_enum nb_transport_fw(tlm::tlm_generic_payload&, tlm::tlm_phase&, sc_core::sc_time&) override {
        return tlm::TLM_COMPLETED;
    }
    bool get_direct_mem_ptr(tlm::tlm_generic_payload&, tlm::tlm_dmi&) override { return false; }
    unsigned transport_dbg(tlm::tlm_generic_payload& t) override {
        const Router::Region* r = bus.decode(t.get_address(), t.get_data_length());
        Memory* memory = !r ? nullptr : r->name == "bram" ? &bram : r->name == "ddr2" ? &ddr2 : nullptr;
        if (!memory || !t.is_write()) return 0;
        std::memcpy(memory->data() + (t.get_address() - r->base), t.get_data_ptr(), t.get_data_length());
        return t.get_data_length();
    }
};
}  // namespace

void Soc::load_firmware(const std::string& path) {
    const ElfImage image = read_elf(path);
    LoadPort port(bus, bram, ddr2);
    load_elf(image, port);
    cpu.reset(image.entry);
}

nlohmann::ordered_json Soc::metrics() const {
    return {{"cpu", cpu.metrics()},     {"bus", bus.metrics()},     {"bram", bram.metrics()},
            {"ddr2", ddr2.metrics()},   {"clint", clint.metrics()}, {"plic", plic.metrics()},
            {"uart", uart.metrics()},   {"simctl", simctl.metrics()}};
}

}  // namespace rvp
