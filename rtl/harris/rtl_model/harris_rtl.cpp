#include "rtl/harris/rtl_model/harris_rtl.h"

#include <algorithm>
#include <stdexcept>
#include <type_traits>
#include <string>

#include "Vharris_core.h"
#include "Vharris_core_fst.h"
#include "Vharris_core_stage1.h"
#include "Vharris_core_stage2.h"
#include "verilated_fst_c.h"
#include "core/input_error.h"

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

// Every Verilated build of the core has the same ports, so every port-level operation is written
// once, for any of them (with_core picks the one this pass runs on). Without a waveform a split pass
// runs on the variant that holds only its part (harris_core.v's HARRIS_WITHOUT_STAGE1 and _STAGE2), so a clock
// evaluates that part alone; each pass starts from `start` and clears what it uses, so which variant ran the previous
// pass does not matter. The waveform build is the whole core, as the hardware is.
struct HarrisRtl::Model {
    VerilatedContext context;
    std::unique_ptr<Vharris_core> plain;
    std::unique_ptr<Vharris_core_stage1> stage1_only;
    std::unique_ptr<Vharris_core_stage2> stage2_only;
    std::unique_ptr<Vharris_core_fst> traced;
    HarrisPass pass = HarrisPass::Fused;
    std::unique_ptr<VerilatedFstC> fst;
    // The waveform's clock: rising edge of the next clock, the period, and the dumped window
    // (from > to: nothing dumped).
    std::uint64_t next_edge_ps = 0, period_ps = 0, from_ps = 1, to_ps = 0;
    bool configured = false;
    bool start_pending = false;
    bool running = false;
    int width = 0;
    int height = 0;
    HarrisParams params;
    std::uint64_t pass_cycles = 0;

    template <class F>
    decltype(auto) with_core(F&& f) {
        if (traced) return f(*traced);
        switch (pass) {
        case HarrisPass::Stage1: return f(*stage1_only);
        case HarrisPass::Stage2: return f(*stage2_only);
        case HarrisPass::Fused: break;
        }
        return f(*plain);
    }
    // Every variant this driver made, for what applies to all of them (reset, final).
    template <class F>
    void each_core(F&& f) {
        if (traced) {
            f(*traced);
            return;
        }
        f(*plain);
        f(*stage1_only);
        f(*stage2_only);
    }

    template <class Core>
    void clock(Core& core) {
        core.clk = 0;
        core.eval();
        if constexpr (std::is_same_v<Core, Vharris_core_fst>) {
            const std::uint64_t edge = next_edge_ps;
            next_edge_ps += period_ps;
            const bool dumped = edge >= from_ps && edge <= to_ps;
            if (dumped) fst->dump(edge - std::min(edge, period_ps / 2));  // the low half before the edge
            core.clk = 1;
            core.eval();
            if (dumped) fst->dump(edge);
        } else {
            core.clk = 1;
            core.eval();
        }
    }
};

HarrisRtl::HarrisRtl(const std::string& fst_path) : model_(std::make_unique<Model>()) {
    Model& m = *model_;
    if (fst_path.empty()) {
        m.plain = std::make_unique<Vharris_core>(&m.context, "harris_core");
        m.stage1_only = std::make_unique<Vharris_core_stage1>(&m.context, "harris_core");
        m.stage2_only = std::make_unique<Vharris_core_stage2>(&m.context, "harris_core");
    } else {
        m.context.traceEverOn(true);
        m.traced = std::make_unique<Vharris_core_fst>(&m.context, "harris_core");
        m.fst = std::make_unique<VerilatedFstC>();
        m.traced->trace(m.fst.get(), 99);
        m.fst->set_time_unit("1ps");
        m.fst->set_time_resolution("1ps");
        m.fst->open(fst_path.c_str());
        if (!m.fst->isOpen()) throw InputError("harris rtl: cannot write the waveform file " + fst_path);
    }
    reset();
}

HarrisRtl::~HarrisRtl() {
    model_->each_core([](auto& core) { core.final(); });
    if (model_->fst) model_->fst->close();
}

void HarrisRtl::reset() {
    Model& m = *model_;
    m.each_core([&m](auto& core) {
        core.start = 0;
        core.in_valid = 0;
        core.rst = 1;
        for (int i = 0; i < 2; ++i) m.clock(core);
        core.rst = 0;
    });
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
    m.params = params;
    m.width = width;
    m.height = height;
    m.configured = true;
}

void HarrisRtl::start(HarrisPass pass) {
    Model& m = *model_;
    if (!m.configured) throw std::logic_error("harris rtl: start() before configure()");
    if (m.running) throw std::logic_error("harris rtl: start() while a pass is running");
    m.pass = pass;
    m.with_core([&m, pass](auto& core) {
        core.cfg_width = static_cast<std::uint16_t>(m.width);
        core.cfg_height = static_cast<std::uint16_t>(m.height);
        core.cfg_threshold = static_cast<std::uint32_t>(m.params.threshold);
        core.cfg_nms_window = static_cast<std::uint8_t>(m.params.nms_window);
        core.cfg_pass = static_cast<std::uint8_t>(pass);
        core.start = 1;
    });
    m.start_pending = true;
    m.running = true;
    m.pass_cycles = 0;
}

HarrisRtlBatch HarrisRtl::run(std::uint64_t max_cycles, HarrisRtlSource& source, HarrisRtlSink& sink) {
    Model& m = *model_;
    HarrisRtlBatch batch;
    if (!m.running) return batch;
    m.with_core([&](auto& core) {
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
            m.clock(core);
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
    });
    m.pass_cycles += batch.cycles;
    return batch;
}

void HarrisRtl::wave_window(std::uint64_t next_edge_ps, std::uint64_t period_ps, std::uint64_t from_ps,
                            std::uint64_t to_ps) {
    Model& m = *model_;
    m.next_edge_ps = next_edge_ps;
    m.period_ps = period_ps;
    m.from_ps = from_ps;
    m.to_ps = to_ps;
}

bool HarrisRtl::tracing() const { return model_->traced != nullptr; }

bool HarrisRtl::running() const { return model_->running; }
int HarrisRtl::width() const { return model_->width; }
int HarrisRtl::height() const { return model_->height; }
std::uint64_t HarrisRtl::pass_cycles() const { return model_->pass_cycles; }

}  // namespace rvp::harris
