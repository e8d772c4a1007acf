// The ELF loader: parse_elf's checks (header, program and section headers, symbols), then
// load_elf writing every segment through a debug transport, as Soc::load_firmware does. The target
// is a 1 MiB memory at 0x0: a segment beyond it must be refused with an InputError before its
// bytes are written or zero-filled.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/input_error.h"
#include "models/cpu/elf_loader.h"

namespace {

class DebugMemory : public tlm::tlm_fw_transport_if<> {
public:
    void b_transport(tlm::tlm_generic_payload& t, sc_core::sc_time&) override {
        t.set_response_status(tlm::TLM_OK_RESPONSE);
    }
    tlm::tlm_sync_enum nb_transport_fw(tlm::tlm_generic_payload&, tlm::tlm_phase&, sc_core::sc_time&) override {
        return tlm::TLM_COMPLETED;
    }
    bool get_direct_mem_ptr(tlm::tlm_generic_payload&, tlm::tlm_dmi&) override { return false; }
    // Bytes accepted: those inside the memory, as the bus's debug path answers.
    unsigned transport_dbg(tlm::tlm_generic_payload& t) override {
        const std::uint64_t address = t.get_address();
        if (address >= bytes_.size()) return 0;
        const auto length =
            static_cast<unsigned>(std::min<std::uint64_t>(t.get_data_length(), bytes_.size() - address));
        if (t.is_write())
            std::memcpy(bytes_.data() + address, t.get_data_ptr(), length);
        else
            std::memcpy(t.get_data_ptr(), bytes_.data() + address, length);
        return length;
    }

private:
    std::vector<std::uint8_t> bytes_ = std::vector<std::uint8_t>(1 << 20);
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static DebugMemory memory;
    try {
        const rvp::ElfImage image = rvp::parse_elf(std::vector<std::uint8_t>(data, data + size), "fuzz.elf");
        rvp::load_elf(image, memory);
    } catch (const rvp::InputError&) {
        // The documented answer to a bad firmware file (exit 2).
    }
    return 0;
}
