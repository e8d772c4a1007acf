#include "register_bank.h"

#include <cstring>
#include <stdexcept>

#include "log.h"

namespace rvp {

const char* access_name(Access access) {
    switch (access) {
    case Access::RO: return "RO";
    case Access::WO: return "WO";
    case Access::RW: return "RW";
    }
    return "?";
}

void RegisterBank::add(const RegisterSpec& spec, ReadFn read, WriteFn write) {
    if (entries_.count(spec.offset))
        throw std::logic_error(device_ + ": two registers at offset " + std::to_string(spec.offset));
    specs_.push_back(spec);
    entries_.emplace(spec.offset, Entry{spec, std::move(read), std::move(write), spec.reset});
}

void RegisterBank::reset() {
    for (auto& [offset, entry] : entries_) entry.stored = entry.spec.reset;
}

std::uint32_t& RegisterBank::value(std::uint32_t offset) {
    Entry* entry = find(offset);
    if (!entry) throw std::logic_error(device_ + ": no register at offset " + std::to_string(offset));
    return entry->stored;
}

RegisterBank::Entry* RegisterBank::find(std::uint32_t offset) {
    auto it = entries_.find(offset);
    return it == entries_.end() ? nullptr : &it->second;
}

void RegisterBank::warn_once(const std::string& what) {
    if (warned_.insert(what).second) log::warning(device_, what);
}

void RegisterBank::transport(tlm::tlm_generic_payload& trans) {
    const auto offset = static_cast<std::uint32_t>(trans.get_address());
    Entry* entry = (trans.get_data_length() == 4 && offset % 4 == 0 && !trans.get_byte_enable_ptr())
                       ? find(offset)
                       : nullptr;
    if (!entry) {
        trans.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return;
    }
    std::uint32_t data = 0;
    if (trans.is_read()) {
        if (entry->spec.access == Access::WO)
            warn_once(std::string("read of write-only register ") + entry->spec.name + " returns 0");
        else
            data = entry->read ? entry->read() : entry->stored;
        std::memcpy(trans.get_data_ptr(), &data, 4);
    } else if (trans.is_write()) {
        std::memcpy(&data, trans.get_data_ptr(), 4);
        if (entry->spec.access == Access::RO)
            warn_once(std::string("write to read-only register ") + entry->spec.name + " ignored");
        else if (entry->write)
            entry->write(data);
        else
            entry->stored = data;
    }
    trans.set_response_status(tlm::TLM_OK_RESPONSE);
}

unsigned RegisterBank::debug_transport(tlm::tlm_generic_payload& trans) {
    const auto offset = static_cast<std::uint32_t>(trans.get_address());
    Entry* entry = (trans.get_data_length() == 4 && offset % 4 == 0) ? find(offset) : nullptr;
    if (!entry) return 0;
    if (trans.is_read()) {
        const std::uint32_t data = entry->read ? 0 : entry->stored;
        std::memcpy(trans.get_data_ptr(), &data, 4);
    } else if (!entry->write) {
        std::memcpy(&entry->stored, trans.get_data_ptr(), 4);
    }
    return 4;
}

}  // namespace rvp
