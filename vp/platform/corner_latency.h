// The corner budget per camera frame: from the frame's VSYNC to the firmware holding its corners,
// split into stages that sum exactly to the total (readout on the DVP, capture writes, the wait for
// the core to start, the core's stages and DDR2 waits, the interrupt to the firmware). Built after a
// run from the capture records (cam_rx) and the Harris core's run records.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <systemc>

#include "models/harris/harris_core.h"

namespace rvp {

// One frame the capture DMA finished writing (or dropped).
struct CapturedFrame {
    std::string camera;          // "cam_left", "cam_right"
    std::uint64_t index = 0;     // frame number of that camera (its VSYNCs from 0)
    std::uint64_t capture = 0;   // frames the receiver completed before this one (FRAME_COUNT): the firmware's number
    std::uint32_t buffer = 0;    // CPU-view address of the frame buffer
    sc_core::sc_time vsync;      // frame start on the DVP
    sc_core::sc_time last_byte;  // last pixel byte on the DVP
    sc_core::sc_time written;    // last capture write accepted by DDR2
    bool dropped = false;        // not captured: dropped for a late DDR2 or failed on an error
};

struct FrameLatency {
    std::string camera;
    std::uint64_t index = 0;    // the camera's frame number (from 0)
    std::uint64_t capture = 0;  // the receiver's capture number (from 0), as the firmware counts
    sc_core::sc_time vsync;
    // Stages in order; their sum is `total`.
    sc_core::sc_time readout, capture_writes, core_start_wait, stage1, intermediate_store, stage2, nms, result_write,
        interrupt_to_firmware;
    std::array<sc_core::sc_time, kDdr2WaitReasons> ddr2_wait{};
    sc_core::sc_time total;
    std::uint64_t corners = 0, cycles = 0, stall_cycles = 0;
    double pixels_per_clock = 0;        // pass pixels (width x height per pass, summed) per core clock
    std::uint64_t image_pixels = 0;     // width x height
    double image_pixels_per_clock = 0;  // image pixels per core clock, start to done: the core's real rate
    sc_core::sc_time core() const;      // the core's stages and DDR2 waits: its start to done
    sc_core::sc_time wait(Ddr2WaitReason reason) const { return ddr2_wait[static_cast<std::size_t>(reason)]; }
};

// A stereo pair: the left and right image of one camera frame index, both through the core.
struct StereoPair {
    std::uint64_t index = 0;
    sc_core::sc_time core;  // the core's time on both images (start to done, left + right)
    double corner_rate_hz() const { return core > sc_core::SC_ZERO_TIME ? 1.0 / core.to_seconds() : 0.0; }
};

struct CornerLatencyReport {
    std::vector<FrameLatency> frames;  // frames whose corners reached the firmware, in time order
    // Pairs with both images reported, by frame index: the stereo corner rate the core sustains
    // (one core serves both cameras in turn; the cameras' own rate aside).
    std::vector<StereoPair> stereo_pairs() const;
    std::uint64_t frames_captured = 0, frames_dropped = 0, frames_without_run = 0;
    nlohmann::ordered_json to_json() const;
    std::string table() const;  // the readable per-frame table printed at the end of a run
};

// A frame is matched with the first acknowledged Harris run on its buffer that started after the
// frame was written (and before the buffer was written again). `captures` may come camera by camera.
CornerLatencyReport build_corner_latency(const std::vector<CapturedFrame>& captures,
                                         const std::vector<HarrisRun>& runs);

}  // namespace rvp
