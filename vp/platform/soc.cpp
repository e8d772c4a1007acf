#include "vp/platform/soc.h"

#include <cstring>
#include <filesystem>

#include "core/input_error.h"
#include "models/cpu/elf_loader.h"
#include "vp/platform/address_map.h"
#include "vp/world/scene.h"

namespace rvp {

void Soc::declare(config::Registry& registry) {
    registry.add(Cpu::config_spec());
    for (const MapRegion& r : address_map)
        if (const DeviceFactory& f = bus_device_factory(r.name); f.declare) f.declare(registry);
    registry.add(XBeeModule::config_spec());
    registry.add(HostBridge::config_spec());
    registry.add(Ov7720::config_spec("cam_left"));
    registry.add(Ov7720::config_spec("cam_right"));
    registry.add(Ch7301c::config_spec());
}

bool Soc::LeftDvp::frame_start(std::uint64_t index, const sc_core::sc_time& at) {
    encoders_.frame_start(at);
    return rx_.frame_start(index, at);
}
void Soc::LeftDvp::line(int y, const std::uint8_t* bytes, std::size_t count, const sc_core::sc_time& first_byte,
                        const sc_core::sc_time& byte_period) {
    rx_.line(y, bytes, count, first_byte, byte_period);
}
void Soc::LeftDvp::frame_end(std::uint64_t index, const sc_core::sc_time& at) { rx_.frame_end(index, at); }

std::shared_ptr<FrameSource> Soc::camera_source(const config::Section& cfg, bool left,
                                                const std::shared_ptr<const world::Scene>& scene, std::uint64_t seed) {
    const CameraSource kind = cfg.choice(kCameraSources, "source");
    if (kind == CameraSource::Files) {
        // Relative image paths resolve from the scenario file that set them.
        const config::Origin& origin = cfg.origin("images");
        std::string base;
        if (origin.file != "--set" && origin.file != "default")
            base = std::filesystem::path(origin.file).parent_path().string();
        try {
            return std::make_shared<FileSource>(cfg.string("images"), base,
                                                static_cast<int>(cfg.integer("first_image")));
        } catch (const InputError& e) {
            throw InputError(origin.where() + ": " + cfg.model() + ".images: " + e.what());
        }
    }
    if (kind == CameraSource::World) {
        if (!scene)
            throw InputError(cfg.origin("source").where() + ": " + cfg.model() +
                             ".source is 'world' but the scenario has no world:, trajectory: and stereo: sections");
        for (const auto* camera : {&scene->rig.left, &scene->rig.right})
            if (camera->width != kSensorWidth || camera->height != kSensorHeight)
                throw InputError(cfg.origin("source").where() + ": " + cfg.model() +
                                 ".source is 'world' but the stereo rig's images are " + std::to_string(camera->width) +
                                 "x" + std::to_string(camera->height) + "; the OV7720 delivers 640x480");
        if (!world_renderer_) world_renderer_ = std::make_shared<WorldRenderer>(scene, seed);
        return std::make_shared<WorldSource>(world_renderer_, left);
    }
    return nullptr;  // colour_bars: the camera's own pattern
}

Soc::Soc(sc_core::sc_module_name name, const config::Settings& settings, RunControl& run,
         std::shared_ptr<const world::Scene> scene, std::uint64_t seed, bool tlm_check)
    : sc_module(name),
      run_(run),
      tlm_check_(tlm_check),
      bus("bus"),
      devices_(settings, run,
               scene ? std::make_shared<TrajectoryMotion>(
                           std::shared_ptr<const world::Trajectory>(scene, &scene->trajectory))
                     : nullptr,
               seed),
      bram(devices_.get<Memory>("bram")),
      ddr2(devices_.get<Ddr2>("ddr2")),
      clint(devices_.get<Clint>("clint")),
      plic(devices_.get<Plic>("plic")),
      simctl(devices_.get<SimCtl>("simctl")),
      uart(devices_.get<Uart>("uart")),
      xbee_uart(devices_.get<Uart>("xbee_uart")),
      sccb(devices_.get<Sccb>("sccb")),
      cam_rx_left(devices_.get<CamRx>("cam_rx_left")),
      cam_rx_right(devices_.get<CamRx>("cam_rx_right")),
      harris(devices_.get<HarrisCore>("harris")),
      encoders(devices_.get<Encoders>("encoders")),
      ekf(devices_.get<EkfEngine>("ekf")),
      dvi_i2c(devices_.get<I2c>("dvi_i2c")),
      dvi_out(devices_.get<DviOut>("dvi_out")),
      cpu("cpu", settings.section("cpu"), run),
      xbee_link("xbee_link", settings.section("xbee"), seed),
      xbee_robot("xbee_robot", settings.section("xbee"), XBeeModule::Role::Robot, xbee_link),
      xbee_pc("xbee_pc", settings.section("xbee"), XBeeModule::Role::Pc, xbee_link),
      xbee_host("xbee_host", settings.section("xbee_host")),
      cam_left("cam_left", settings.section("cam_left"),
               camera_source(settings.section("cam_left"), true, scene, seed)),
      cam_right("cam_right", settings.section("cam_right"),
                camera_source(settings.section("cam_right"), false, scene, seed)),
      ch7301c("ch7301c", settings.section("ch7301c"), run.output_dir()) {
    connect(cpu.bus, bus.initiators, "cpu", "bus", TlmChecker::Next::Interconnect);
    // The DMA masters bind straight to DDR2 controller ports, in priority order (binding i uses port
    // min(i, ddr2.ports - 1); with fixed_priority port 0 wins): the cameras first, since a late
    // capture write loses a frame, the CPU (through the router, bound below) last. They send
    // offsets into DDR2, as the router does.
    const auto bind_to_ddr2 = [&](const char* initiator, auto& socket) {
        connect(socket, ddr2.socket, initiator, "ddr2");
        ddr2_initiators_.emplace_back(initiator);
    };
    bind_to_ddr2("cam_rx_left", cam_rx_left.memory);
    bind_to_ddr2("cam_rx_right", cam_rx_right.memory);
    bind_to_ddr2("harris", harris.dma);
    bind_to_ddr2("ekf", ekf.dma);
    bind_to_ddr2("dvi_out", dvi_out.dma);
    dvi_out.encoder = &ch7301c;
    simctl.read_memory = [this](std::uint64_t address, void* out, std::size_t bytes) {
        return read_memory(address, out, bytes);
    };
    dvi_i2c.attach(ch7301c);
    cam_left.sink = &left_dvp_;
    cam_right.sink = &cam_rx_right;
    sccb.attach(0, cam_left);
    sccb.attach(1, cam_right);
    bind_bus_devices();
    ddr2.name_initiators(ddr2_initiators_);

    clint.timer_irq = [this](bool level) { cpu.set_irq(7, level); };
    clint.software_irq = [this](bool level) { cpu.set_irq(3, level); };
    plic.external_irq = [this](bool level) { cpu.set_irq(11, level); };
    // The XBee port: TX line -> module DIN, module DOUT -> RX line; RTS/CTS when configured.
    xbee_uart.tx_line = [this](std::uint8_t b) { xbee_robot.serial_in(b); };
    xbee_robot.serial_out = [this](std::uint8_t b) { xbee_uart.receive(b); };
    xbee_robot.cts_changed = [this](bool asserted) { xbee_uart.set_cts(asserted); };
    if (settings.section("xbee_uart").choice(kFlowControls, "flow_control") == FlowControl::RtsCts) {
        xbee_robot.enable_rts_flow_control(true);
        xbee_uart.rts_changed = [this](bool asserted) { xbee_robot.set_rts(asserted); };
    }
    // The PC module's serial side: host bytes into its DIN at its byte time, its DOUT to the host.
    if (xbee_host.enabled()) {
        xbee_host.to_module = [this](std::uint8_t b) { xbee_pc.serial_in(b); };
        xbee_host.module_byte_time = [this] { return xbee_pc.byte_time(); };
        xbee_pc.serial_out = [this](std::uint8_t b) { xbee_host.from_module(b); };
    }
}

// Every initiator-to-target bind goes through here: with tlm_check, a protocol checker sits between the two.
template <class Initiator, class Target>
void Soc::connect(Initiator& initiator, Target& target, const std::string& from, const std::string& to,
                  TlmChecker::Next next) {
    if (!tlm_check_) {
        initiator.bind(target);
        return;
    }
    tlm_checkers_.push_back(
        std::make_unique<TlmChecker>(("tlm_check_" + from + "_" + to).c_str(), from, to, &run_, next));
    initiator.bind(tlm_checkers_.back()->target);
    tlm_checkers_.back()->initiator.bind(target);
}

// Region i of the address map is router target i; a row's interrupt source goes to the PLIC.
void Soc::bind_bus_devices() {
    unsigned index = 0;
    for (const BusDevice& d : devices_.all()) {
        connect(bus.targets, *d.target, "bus", d.name);
        if (d.name == "ddr2") ddr2_initiators_.emplace_back("cpu");
        bus.map(d.name, region(d.name.c_str()).base, d.size, index++);
        const unsigned source = region(d.name.c_str()).irq;
        if (source != 0) {
            if (!d.irq) throw std::logic_error("address map: " + d.name + " has an interrupt but its model no output");
            *d.irq = [this, source](bool level) { plic.set_source(source, level); };
        }
    }
}

namespace {
// The loader's view of the platform: the address map decodes, and only memories take ELF bytes
// (a segment aimed at a device window or at no region at all is refused). Works before elaboration
// ends, when the router's sockets cannot be used yet.
struct LoadPort : tlm::tlm_fw_transport_if<> {
    Soc& soc;
    explicit LoadPort(Soc& s) : soc(s) {}
    void b_transport(tlm::tlm_generic_payload& t, sc_core::sc_time&) override {
        t.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
    }
    tlm::tlm_sync_enum nb_transport_fw(tlm::tlm_generic_payload&, tlm::tlm_phase&, sc_core::sc_time&) override {
        return tlm::TLM_COMPLETED;
    }
    bool get_direct_mem_ptr(tlm::tlm_generic_payload&, tlm::tlm_dmi&) override { return false; }
    unsigned transport_dbg(tlm::tlm_generic_payload& t) override {
        if (!t.is_write() || !soc.write_memory(t.get_address(), t.get_data_ptr(), t.get_data_length())) return 0;
        return t.get_data_length();
    }
};
}  // namespace

std::uint8_t* Soc::memory_window(std::uint64_t address, std::size_t bytes) const {
    const Router::Region* r = bus.decode(address, bytes);
    if (!r) return nullptr;
    std::uint8_t* base = devices_.at(r->name).memory;
    return base ? base + (address - r->base) : nullptr;
}

bool Soc::read_memory(std::uint64_t address, void* out, std::size_t bytes) const {
    const std::uint8_t* p = memory_window(address, bytes);
    if (p) std::memcpy(out, p, bytes);
    return p != nullptr;
}

bool Soc::write_memory(std::uint64_t address, const void* data, std::size_t bytes) {
    std::uint8_t* p = memory_window(address, bytes);
    if (p) std::memcpy(p, data, bytes);
    return p != nullptr;
}

void Soc::load_firmware(const std::string& path) {
    const ElfImage image = read_elf(path);
    LoadPort port(*this);
    load_elf(image, port);
    firmware_symbols_ = image.symbols;
    cpu.reset(image.entry);
}

void Soc::reset_devices() {
    for (sc_core::sc_object* child : get_child_objects())
        if (auto* device = dynamic_cast<RegisterDevice*>(child)) device->reset();
}

nlohmann::ordered_json Soc::tlm_check() const {
    if (tlm_checkers_.empty()) return nullptr;
    std::uint64_t checks = 0, violations = 0;
    for (const auto& c : tlm_checkers_) {
        checks += c->checks();
        violations += c->violations();
    }
    return {{"checks", checks}, {"violations", violations}};
}

CornerLatencyReport Soc::corner_latency() const {
    std::vector<CapturedFrame> captures;
    for (const CamRx* rx : {&cam_rx_left, &cam_rx_right}) {
        std::uint64_t completed = 0;  // FRAME_COUNT before this capture: the firmware's number for it
        for (const CaptureRecord& r : rx->records()) {
            CapturedFrame f;
            f.camera = rx == &cam_rx_left ? "cam_left" : "cam_right";
            f.index = r.camera_frame;
            f.capture = completed;
            completed += r.outcome == CaptureRecord::Outcome::Done;
            f.buffer = static_cast<std::uint32_t>(r.address);
            f.vsync = r.frame_start;
            f.last_byte = r.last_dvp_byte;
            f.written = r.last_write_done;
            f.dropped = r.outcome != CaptureRecord::Outcome::Done;
            captures.push_back(f);
        }
    }
    return build_corner_latency(captures, harris.runs());
}

namespace {
// Block RAM of the XC5VLX50 (docs/datasheets.md 6) and what the cores use besides the EKF store, from
// their Yosys runs: scripts/synth-harris (58 RAMB18, rtl/harris/README.md), scripts/synth-ekf (6
// RAMB18 for the engine's pht and K, rtl/ekf/README.md). Two RAMB18 make a RAMB36.
constexpr int kDeviceRamb36 = 48;
constexpr int kHarrisRamb36 = 29;
constexpr int kEkfEngineRamb36 = 3;
// scripts/synth-assoc: the association unit's table (4 RAMB36, rtl/ekf/README.md), in the design when
// the firmware used it (slam.accelerate = association).
constexpr int kAssociationUnitRamb36 = 4;

// With the EKF store on chip (ekf.sigma = bram): does the design still fit the FPGA's block RAM?
nlohmann::ordered_json block_ram_budget(const nlohmann::ordered_json& ekf) {
    if (!ekf.contains("ramb36_needed")) return nullptr;
    const int store = ekf["ramb36_needed"].get<int>();
    const bool association_unit = ekf["per_op"].contains("associate");
    const int total = store + kHarrisRamb36 + kEkfEngineRamb36 + (association_unit ? kAssociationUnitRamb36 : 0);
    nlohmann::ordered_json budget = {
        {"device_ramb36", kDeviceRamb36}, {"harris_ramb36", kHarrisRamb36}, {"ekf_engine_ramb36", kEkfEngineRamb36}};
    if (association_unit) budget["association_unit_ramb36"] = kAssociationUnitRamb36;
    budget["ekf_store_ramb36"] = store;
    budget["total_ramb36"] = total;
    budget["fits"] = total <= kDeviceRamb36;
    if (total > kDeviceRamb36)
        budget["warning"] = "ekf.sigma = bram needs " + std::to_string(total) +
                            " RAMB36 with the Harris core; the "
                            "XC5VLX50 has " +
                            std::to_string(kDeviceRamb36) + ": fewer landmarks (ekf.max_landmarks) or ekf.sigma = ddr2";
    return budget;
}
}  // namespace

nlohmann::ordered_json Soc::metrics() const {
    nlohmann::ordered_json m = {{"cpu", cpu.metrics()}, {"bus", bus.metrics()}};
    for (const BusDevice& d : devices_.all())
        if (d.metrics) m[d.name] = d.metrics();
    m["xbee"] = {{"robot", xbee_robot.metrics()}, {"pc", xbee_pc.metrics()}, {"link", xbee_link.metrics()}};
    m["xbee_host"] = xbee_host.metrics();
    m["cam_left"] = cam_left.metrics();
    m["cam_right"] = cam_right.metrics();
    m["ch7301c"] = ch7301c.metrics();
    m["fpga_block_ram"] = block_ram_budget(m["ekf"]);
    return m;
}

}  // namespace rvp
