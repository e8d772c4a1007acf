#include "harris/rtl_model/harris_rtl.h"

#include <stdexcept>
#include <string>

#include "Vharris_core.h"
#include "common/input_error.h"

namespace rvp::harris {

std::uint64_t pack_store_word(const GradientProductSums& s) {
    const auto field = [](std::int32_t v) { return static_cast<std::uint64_t>(static_cast<std::uint16_t>(v)); };
    return field(s.gxx) | (field(s.gyy) << 16) | (field(s.gxy) << 32);
}

GradientProductSums unpack_store_word(std::uint64_t word) {
    const auto field = [word](int shift) {
        return static_cast<std::int32_t>(static_cast<std::int16_t>((word >> shift) & 0xffff));
    };
    return {field(0), field(16), field(32)};
}

struct HarrisRtl::Model {
    VerilatedContext context;
    Vharris_core core{&context, "harris_core"};
    bool configured = false;
    bool start_pending = false;
    bool running = false;
    int width = 0;
    int height = 0;
    std::uint64_t pass_cycles = 0;

    void clock() {
        core.clk = 0;
        core.eval();
        core.clk = 1;
        core.eval();
    }
};

HarrisRtl::HarrisRtl() : model_(std::make_unique<Model>()) { reset(); }

HarrisRtl::~HarrisRtl() { model_->core.final(); }

void HarrisRtl::reset() {
    Model& m = *model_;
    m.core.start = 0;
    m.core.in_valid = 0;
    m.core.rst = 1;
    for (int i = 0; i < 2; ++i) m.clock();
    m.core.rst = 0;
    m.start_pending = false;
    m.running = false;
    m.pass_cycles = 0;
}

void HarrisRtl::configure(int width, int height, const HarrisParams& params) {
    if (width < 1 || width > kRtlMaxWidth)
        throw InputError("harris rtl: frame width " + std::to_string(width) + " is outside 1.." +
                         std::to_string(kRtlMaxWidth) + " (the line buffers' depth)");
    if (height < 1 || height > kRtlMaxHeight)
        throw InputError("harris rtl: frame height " + std::to_string(height) + " is outside 1.." +
                         std::to_string(kRtlMaxHeight));
    validate(params);
    Model& m = *model_;
    if (m.running) throw std::logic_error("harris rtl: configure() while a pass is running");
    m.core.cfg_width = static_cast<std::uint16_t>(width);
    m.core.cfg_height = static_cast<std::uint16_t>(height);
    m.core.cfg_threshold = static_cast<std::uint32_t>(params.threshold);
    m.core.cfg_nms_window = static_cast<std::uint8_t>(params.nms_window);
    m.width = width;
    m.height = height;
    m.configured = true;
}

void HarrisRtl::start(HarrisPass pass) {
    Model& m = *model_;
    if (!m.configured) throw std::logic_error("harris rtl: start() before configure()");
    if (m.running) throw std::logic_error("harris rtl: start() while a pass is running");
    m.core.cfg_pass = static_cast<std::uint8_t>(pass);
    m.core.start = 1;
    m.start_pending = true;
    m.running = true;
    m.pass_cycles = 0;
}

HarrisRtlBatch HarrisRtl::run(std::uint64_t max_cycles, HarrisRtlSource& source, HarrisRtlSink& sink) {
    Model& m = *model_;
    Vharris_core& core = m.core;
    HarrisRtlBatch batch;
    if (!m.running) return batch;
    while (batch.cycles < max_cycles) {
        // in_ready depends on registers only, so it is settled before this clock's inputs are set.
        core.in_valid = 0;
        if (core.in_ready) {
            std::uint64_t word = 0;
            if (source.next(word)) {
                core.in_valid = 1;
                core.in_data = word;
            } else {
                ++batch.stall_cycles;
            }
        }
        m.clock();
        core.start = 0;
        ++batch.cycles;
        if (core.store_valid) sink.store_word(core.store_word);
        if (core.response_valid) sink.response(static_cast<std::int32_t>(core.response));
        if (core.map_valid) sink.map_word(static_cast<std::int32_t>(core.map_word));
        if (core.corner_valid)
            sink.corner({static_cast<int>(core.corner_x), static_cast<int>(core.corner_y),
                         static_cast<std::int32_t>(core.corner_r)});
        if (core.done) {
            batch.done = true;
            m.running = false;
            break;
        }
    }
    m.pass_cycles += batch.cycles;
    return batch;
}

bool HarrisRtl::running() const { return model_->running; }
int HarrisRtl::width() const { return model_->width; }
int HarrisRtl::height() const { return model_->height; }
std::uint64_t HarrisRtl::pass_cycles() const { return model_->pass_cycles; }

}  // namespace rvp::harris
