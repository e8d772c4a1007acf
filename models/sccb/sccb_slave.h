// What the SCCB controller talks to: a device on one of its buses, addressed by its 8-bit write
// ID (the OV7720's 0x42; the read ID is that | 1). SCCB moves one register per transaction, so the
// interface is a plain register read and write, applied when the transaction's data phase ends.
#pragma once

#include <cstdint>

namespace rvp {

class SccbSlave {
public:
    virtual ~SccbSlave() = default;
    virtual std::uint8_t sccb_id() const = 0;  // 8-bit write address
    virtual void sccb_write(std::uint8_t reg, std::uint8_t value) = 0;
    virtual std::uint8_t sccb_read(std::uint8_t reg) = 0;
};

}  // namespace rvp
