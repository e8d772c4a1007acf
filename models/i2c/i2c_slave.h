// What the I2C controller talks to: a device on its bus, seen at byte level as the wire shows it.
// The controller calls these when each byte's ninth (acknowledge) clock ends.
#pragma once

#include <cstdint>

namespace rvp {

class I2cSlave {
public:
    virtual ~I2cSlave() = default;
    // 7-bit address the device answers to.
    virtual std::uint8_t i2c_address() const = 0;
    // START (or repeated START) and the address byte matched: true = the device acknowledges.
    virtual bool i2c_start(bool read) = 0;
    // A data byte from the master; true = acknowledged.
    virtual bool i2c_write(std::uint8_t byte) = 0;
    // The device drives a data byte; `master_acks` is what the master answers (false = NACK, last).
    virtual std::uint8_t i2c_read(bool master_acks) = 0;
    // STOP condition: the transaction is over.
    virtual void i2c_stop() = 0;
};

}  // namespace rvp
