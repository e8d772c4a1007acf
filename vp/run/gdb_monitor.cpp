#include "vp/run/gdb_monitor.h"

#include <cstdio>
#include <map>
#include <string>

#include "core/input_error.h"
#include "models/common/register_device.h"
#include "vp/platform/address_map.h"

namespace rvp::run {

namespace {

std::string format_time(const sc_core::sc_time& t) {
    return config::format_time_ps(static_cast<std::int64_t>(t.value() / sc_core::sc_time(1, sc_core::SC_PS).value()));
}

// Every register device of the SoC by its model name (= its address-map region name).
std::map<std::string, RegisterDevice*> register_devices(Soc& soc) {
    std::map<std::string, RegisterDevice*> out;
    for (sc_core::sc_object* child : soc.get_child_objects())
        if (auto* device = dynamic_cast<RegisterDevice*>(child)) out[device->basename()] = device;
    return out;
}

const MapRegion* region_named(const std::string& name) {
    for (const MapRegion& r : address_map)
        if (name == r.name) return &r;
    return nullptr;
}

std::string time_command(Soc& soc) {
    const sc_core::sc_time local = soc.cpu.local_time();
    std::string text = "simulated time " + format_time(local) + " (the CPU's; SystemC kernel at " +
                       format_time(sc_core::sc_time_stamp()) + ")\n";
    text += "cycles " + std::to_string(soc.cpu.cycles()) + ", instructions " + std::to_string(soc.cpu.instructions()) +
            "\n";
    return text;
}

std::string regs_command(Soc& soc, const std::string& name) {
    const auto devices = register_devices(soc);
    std::string names;
    for (const auto& entry : devices) names += (names.empty() ? "" : ", ") + entry.first;
    if (name.empty()) throw InputError("usage: monitor regs DEVICE (one of " + names + ")");
    const auto it = devices.find(name);
    const MapRegion* region = region_named(name);
    if (it == devices.end() || !region) throw InputError("no register device '" + name + "' (devices: " + names + ")");
    std::size_t width = 0;
    for (const RegisterSpec& spec : it->second->register_specs())
        width = std::max(width, std::string(spec.name).size());
    std::string text = name + " at 0x" + [&] {
        char hex[12];
        std::snprintf(hex, sizeof hex, "%08llx", static_cast<unsigned long long>(region->base));
        return std::string(hex);
    }() + "\n";
    for (const RegisterSpec& spec : it->second->register_specs()) {
        // Through the CPU's debug read, as gdb's x: the value at the CPU's time, without side effects.
        std::uint32_t value = 0;
        const bool readable =
            spec.access != Access::WO && soc.cpu.read_memory(static_cast<std::uint32_t>(region->base + spec.offset),
                                                             reinterpret_cast<std::uint8_t*>(&value), 4);
        char line[96];
        if (readable)
            std::snprintf(line, sizeof line, "  %-*s +0x%04x  0x%08x  %s  ", static_cast<int>(width), spec.name,
                          spec.offset, value, access_name(spec.access));
        else
            std::snprintf(line, sizeof line, "  %-*s +0x%04x  ----------  %s  ", static_cast<int>(width), spec.name,
                          spec.offset, access_name(spec.access));
        text += line + std::string(spec.doc) + "\n";
    }
    return text;
}

// "key.sub = value" lines of a metrics object.
void flatten(const nlohmann::ordered_json& value, const std::string& path, std::string& text) {
    if (value.is_object()) {
        for (const auto& [key, child] : value.items()) flatten(child, path.empty() ? key : path + "." + key, text);
        return;
    }
    text += "  " + path + " = " + value.dump() + "\n";
}

std::string stats_command(Soc& soc) {
    std::string text = "at " + format_time(soc.cpu.local_time()) + "\n";
    flatten(soc.cpu.metrics(), "cpu", text);
    flatten(soc.ddr2.metrics(), "ddr2", text);
    return text;
}

}  // namespace

void add_monitor_commands(GdbServer& gdb, Soc& soc, trace::Tracer* tracer) {
    gdb.add_monitor_command({"time", "time", "simulated time (the CPU's and SystemC's), cycles, instructions",
                             [&soc](const std::string&) { return time_command(soc); }});
    gdb.add_monitor_command({"regs", "regs DEVICE", "a device's registers by name with their values (no side effects)",
                             [&soc](const std::string& args) { return regs_command(soc, args); }});
    gdb.add_monitor_command({"stats", "stats", "the CPU's and the DDR2 controller's statistics so far",
                             [&soc](const std::string&) { return stats_command(soc); }});
    gdb.add_monitor_command({"mark", "mark TEXT",
                             "a marker instant named TEXT in the --trace timeline (track gdb/monitor)",
                             [&soc, tracer](const std::string& args) -> std::string {
                                 if (args.empty()) throw InputError("usage: monitor mark TEXT");
                                 if (!tracer)
                                     return "no timeline trace in this run (robot-vp run --trace FILE): nothing marked";
                                 const sc_core::sc_time at = soc.cpu.local_time();
                                 tracer->instant(tracer->track("gdb", "monitor"), args, at);
                                 return "marked '" + args + "' at " + format_time(at);
                             }});
}

}  // namespace rvp::run
