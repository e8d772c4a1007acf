// The PC side's view of the telemetry: the bytes the PC module sent to the host, parsed as API
// frames (AP=1 or AP=2), their RX packets' payloads read as telemetry v1 messages
// (firmware/common/telemetry.h). Gives counts, the delivered payload rate and image transfers as
// the PC saw them.
#pragma once

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>
#include <systemc>

namespace rvp {

struct TelemetryMessage {
    sc_core::sc_time at;                // when the frame's last byte left the PC module
    std::vector<std::uint8_t> payload;  // the RF data: telemetry header + body
};

// Splits `bytes` (with their times) into API frames and returns the RF data of every RX packet
// frame (0x90, 0x80, 0x81) with a good checksum. `bad_frames` counts checksum/length failures.
std::vector<TelemetryMessage> telemetry_messages(const std::vector<std::uint8_t>& bytes,
                                                 const std::vector<sc_core::sc_time>& times, int api_mode,
                                                 std::uint64_t& bad_frames);

// Counts per message type, payload bytes and rate, and the image transfers (info to end).
nlohmann::ordered_json telemetry_stream_metrics(const std::vector<TelemetryMessage>& messages,
                                                std::uint64_t bad_frames);

}  // namespace rvp
