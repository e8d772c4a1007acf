#include "plic/plic.h"

#include <string>

namespace rvp {

config::ModelSpec Plic::config_spec() {
    return {"plic", "Interrupt controller (PLIC subset: 15 sources, priorities 0-7, one context)", {}};
}

const std::vector<RegisterSpec>& Plic::register_table() {
#define RVP_REGS_FILE "plic/plic_regs.def"
    static const std::vector<RegisterSpec> table = {
#include "common/register_specs.inc"
    };
#undef RVP_REGS_FILE
    return table;
}

Plic::Plic(sc_core::sc_module_name name) : RegisterDevice(name) {
    for (const RegisterSpec& spec : register_table()) {
        const std::string reg = spec.name;
        const std::uint32_t offset = spec.offset;
        if (reg.rfind("PRIORITY", 0) == 0)
            registers.add(spec, {}, [this, offset](std::uint32_t v) {
                registers.value(offset) = v & 7;
                update();
            });
        else if (reg == "PENDING")
            registers.add(spec, [this] { return pending_; });
        else if (reg == "ENABLE")
            registers.add(spec, {}, [this, offset](std::uint32_t v) {
                registers.value(offset) = v & (((1u << sources) - 1) << 1);
                update();
            });
        else if (reg == "THRESHOLD")
            registers.add(spec, {}, [this, offset](std::uint32_t v) {
                registers.value(offset) = v & 7;
                update();
            });
        else if (reg == "CLAIM")
            registers.add(spec, [this] { return claim(); }, [this](std::uint32_t v) { complete(v); });
        else
            registers.add(spec);
    }
}

void Plic::set_source(unsigned id, bool level) {
    if (id == 0 || id > sources) return;
    const bool rising = level && !level_[id];
    level_[id] = level;
    if (rising) {
        ++requests_[id];
        // An edge during service is remembered and becomes pending at completion, so a pulse
        // never gets lost while its handler still runs.
        if (in_service_ & (1u << id))
            edge_during_service_ |= 1u << id;
        else
            pending_ |= 1u << id;
    }
    update();
}

std::uint32_t Plic::claim() {
    const std::uint32_t enabled = registers.value(ENABLE);
    std::uint32_t best = 0, best_priority = 0;
    for (unsigned id = 1; id <= sources; ++id) {
        const std::uint32_t priority = registers.value(PRIORITY1 + 4 * (id - 1));
        if ((pending_ & enabled & (1u << id)) && priority > best_priority) {
            best = id;
            best_priority = priority;
        }
    }
    if (best) {
        pending_ &= ~(1u << best);
        in_service_ |= 1u << best;
    }
    update();
    return best;
}

void Plic::complete(std::uint32_t id) {
    if (id == 0 || id > sources || !(in_service_ & (1u << id))) return;
    in_service_ &= ~(1u << id);
    if (level_[id] || (edge_during_service_ & (1u << id))) pending_ |= 1u << id;
    edge_during_service_ &= ~(1u << id);
    update();
}

void Plic::update() {
    const std::uint32_t enabled = registers.value(ENABLE);
    const std::uint32_t threshold = registers.value(THRESHOLD);
    bool meip = false;
    for (unsigned id = 1; id <= sources; ++id)
        if ((pending_ & enabled & (1u << id)) && registers.value(PRIORITY1 + 4 * (id - 1)) > threshold) meip = true;
    if (meip != meip_) {
        meip_ = meip;
        if (external_irq) external_irq(meip);
    }
}

nlohmann::ordered_json Plic::metrics() const {
    nlohmann::ordered_json per_source = nlohmann::ordered_json::object();
    for (unsigned id = 1; id <= sources; ++id)
        if (requests_[id]) per_source[std::to_string(id)] = requests_[id];
    return {{"requests", per_source}};
}

}  // namespace rvp
