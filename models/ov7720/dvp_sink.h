// The receiving side of a camera's DVP port, at line granularity: the camera calls these at the
// simulated time each event happens (SystemC time = the time passed in), never per PCLK.
#pragma once

#include <cstddef>
#include <cstdint>

#include <systemc>

namespace rvp {

class DvpSink {
public:
    virtual ~DvpSink() = default;
    // VSYNC of frame `index` (the camera's count of frames output, from 0). Returns whether the sink
    // takes this frame's pixels: when it does not, the camera keeps the frame's timing but skips
    // producing the pixels (and the world's render behind them) and calls no line().
    virtual bool frame_start(std::uint64_t index, const sc_core::sc_time& at) = 0;
    // One active line (HREF high): `count` bytes, byte i valid at first_byte + i * byte_period.
    // `y` counts the frame's active lines from 0. The bytes stay valid only during the call.
    virtual void line(int y, const std::uint8_t* bytes, std::size_t count, const sc_core::sc_time& first_byte,
                      const sc_core::sc_time& byte_period) = 0;
    // After the last byte of the frame's last active line (or when a reset cut the frame short).
    virtual void frame_end(std::uint64_t index, const sc_core::sc_time& at) = 0;
};

}  // namespace rvp
