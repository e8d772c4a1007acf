// The XBee API frame decoder, fed the bytes one at a time as the UART delivers them, in API mode 1
// (the first byte's low bit 0) or 2 (escaped). Beyond not crashing, every frame it accepts must be
// one the encoder turns back into the same frame data: decode(encode(frame)) == frame.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "models/xbee/xbee_frame.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const bool escaped = data[0] & 1;
    rvp::XBeeFrameDecoder decoder(0x100, escaped);
    for (std::size_t i = 1; i < size; ++i) {
        const rvp::XBeeFrameDecoder::Result r = decoder.feed(data[i]);
        if (r.event != rvp::XBeeFrameDecoder::Event::Frame) continue;
        if (r.data.empty() || r.data.size() > 0x100) std::abort();
        rvp::XBeeFrameDecoder again(0x100, escaped);
        rvp::XBeeFrameDecoder::Result back;
        for (std::uint8_t byte : rvp::xbee_encode_frame(r.data, escaped))
            if (const auto b = again.feed(byte); b.event != rvp::XBeeFrameDecoder::Event::None) back = b;
        if (back.event != rvp::XBeeFrameDecoder::Event::Frame || back.data != r.data) std::abort();
    }
    return 0;
}
