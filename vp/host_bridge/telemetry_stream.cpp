#include "vp/host_bridge/telemetry_stream.h"

#include <map>
#include <string>

#include "telemetry.h"

namespace rvp {

std::vector<TelemetryMessage> telemetry_messages(const std::vector<std::uint8_t>& bytes,
                                                 const std::vector<sc_core::sc_time>& times, int api_mode,
                                                 std::uint64_t& bad_frames) {
    std::vector<TelemetryMessage> out;
    std::vector<std::uint8_t> frame;  // unescaped bytes after the delimiter
    bool in_frame = false, escaped = false;
    auto finish = [&](std::size_t index) {
        if (frame.size() < 3) return false;
        const std::size_t length = (std::size_t{frame[0]} << 8) | frame[1];
        if (frame.size() < length + 3) return false;
        std::uint8_t sum = 0;
        for (std::size_t i = 2; i < length + 3; ++i) sum = static_cast<std::uint8_t>(sum + frame[i]);
        if (sum != 0xFF || length == 0) {
            ++bad_frames;
            return true;
        }
        const std::uint8_t api = frame[2];
        const std::size_t fixed = api == 0x90 ? 12 : api == 0x80 ? 11 : api == 0x81 ? 5 : 0;
        if (fixed && length >= fixed)
            out.push_back({times[index], std::vector<std::uint8_t>(frame.begin() + 2 + fixed, frame.begin() + 2 + length)});
        return true;
    };
    for (std::size_t i = 0; i < bytes.size(); ++i) {
        std::uint8_t b = bytes[i];
        if (b == 0x7E) {
            if (in_frame && !frame.empty()) ++bad_frames;  // cut short by a new delimiter
            frame.clear();
            in_frame = true;
            escaped = false;
            continue;
        }
        if (!in_frame) continue;
        if (api_mode == 2 && b == 0x7D) {
            escaped = true;
            continue;
        }
        if (escaped) {
            b ^= 0x20;
            escaped = false;
        }
        frame.push_back(b);
        if (finish(i)) in_frame = false;
    }
    return out;
}

nlohmann::ordered_json telemetry_stream_metrics(const std::vector<TelemetryMessage>& messages,
                                                std::uint64_t bad_frames) {
    static const std::map<std::uint8_t, const char*> names = {
        {TELEMETRY_HELLO, "hello"},         {TELEMETRY_PONG, "pong"},           {TELEMETRY_POSE, "pose"},
        {TELEMETRY_LANDMARKS, "landmarks"}, {TELEMETRY_TIMING, "timing"},       {TELEMETRY_LINK_STATS, "link_stats"},
        {TELEMETRY_IMAGE_INFO, "image_info"}, {TELEMETRY_IMAGE_CHUNK, "image_chunk"},
        {TELEMETRY_IMAGE_END, "image_end"}, {TELEMETRY_NACK, "nack"}};
    nlohmann::ordered_json by_type = nlohmann::ordered_json::object();
    std::uint64_t payload_bytes = 0, not_telemetry = 0;
    nlohmann::ordered_json images = nlohmann::ordered_json::array();
    sc_core::sc_time image_start;
    for (const TelemetryMessage& m : messages) {
        payload_bytes += m.payload.size();
        if (m.payload.size() < TELEMETRY_HEADER_BYTES || m.payload[0] != TELEMETRY_VERSION) {
            ++not_telemetry;
            continue;
        }
        const auto name = names.find(m.payload[1]);
        const std::string key = name != names.end() ? name->second : "type_" + std::to_string(m.payload[1]);
        by_type[key] = by_type.value(key, 0) + 1;
        if (m.payload[1] == TELEMETRY_IMAGE_INFO) image_start = m.at;
        if (m.payload[1] == TELEMETRY_IMAGE_END && m.payload.size() >= 8)
            images.push_back({{"camera", m.payload[5]},
                              {"chunks", m.payload[6] | (m.payload[7] << 8)},
                              {"info_to_end_s", (m.at - image_start).to_seconds()}});
    }
    const double span = messages.size() >= 2 ? (messages.back().at - messages.front().at).to_seconds() : 0.0;
    return {{"messages", messages.size()},
            {"payload_bytes", payload_bytes},
            {"first_s", messages.empty() ? 0.0 : messages.front().at.to_seconds()},
            {"last_s", messages.empty() ? 0.0 : messages.back().at.to_seconds()},
            {"payload_rate_bytes_per_s", span > 0 ? static_cast<double>(payload_bytes) / span : 0.0},
            {"by_type", by_type},
            {"not_telemetry", not_telemetry},
            {"bad_frames", bad_frames},
            {"images", images}};
}

}  // namespace rvp
