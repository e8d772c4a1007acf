// The interconnect: one TLM-2.0 router whose map comes from vp/address_map.def (the platform adds
// each region from that table). Initiators bind to `initiators`, targets to `targets`; a target
// sees addresses relative to its base. An access to an unmapped address answers
// TLM_ADDRESS_ERROR_RESPONSE (the initiator decides what that means: the CPU takes an access fault),
// never an abort. DMI pointers and invalidations are translated between local and global addresses.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <systemc>
#include <tlm>
#include <tlm_utils/multi_passthrough_initiator_socket.h>
#include <tlm_utils/multi_passthrough_target_socket.h>

namespace rvp {

class Router : public sc_core::sc_module {
public:
    tlm_utils::multi_passthrough_target_socket<Router> initiators;
    tlm_utils::multi_passthrough_initiator_socket<Router> targets;

    struct Region {
        std::string name;
        std::uint64_t base;
        std::uint64_t size;
        unsigned target;  // index of the bound target socket
    };

    explicit Router(sc_core::sc_module_name name);

    // Maps [base, base+size) to the target bound as number `target` (binding order); overlapping
    // regions are a platform construction error (std::logic_error).
    void map(const std::string& name, std::uint64_t base, std::uint64_t size, unsigned target);
    const std::vector<Region>& regions() const { return regions_; }
    const Region* decode(std::uint64_t address, std::uint64_t length) const;

    nlohmann::ordered_json metrics() const;

private:
    void end_of_elaboration() override;
    void b_transport(int id, tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
    bool get_direct_mem_ptr(int id, tlm::tlm_generic_payload& trans, tlm::tlm_dmi& dmi);
    unsigned transport_dbg(int id, tlm::tlm_generic_payload& trans);
    void invalidate_direct_mem_ptr(int id, sc_dt::uint64 start, sc_dt::uint64 end);

    std::vector<Region> regions_;
    // Resolved after elaboration: the multi-socket's indexed lookup is too slow for every access.
    std::vector<tlm::tlm_fw_transport_if<>*> target_interfaces_;
    mutable const Region* last_hit_ = nullptr;  // consecutive accesses mostly hit the same region
    std::uint64_t transactions_ = 0;
    std::uint64_t decode_errors_ = 0;
};

}  // namespace rvp
