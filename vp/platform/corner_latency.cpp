#include "vp/platform/corner_latency.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/core.h>

namespace rvp {

namespace {
double us(const sc_core::sc_time& t) { return t.to_seconds() * 1e6; }
double seconds(const sc_core::sc_time& t) { return t.to_seconds(); }

// The stage columns, in order, with how to read each from a FrameLatency.
struct Column {
    const char* name;        // in report.json, with _s
    const char* short_name;  // in the printed table
    sc_core::sc_time (*get)(const FrameLatency&);
};
const std::vector<Column>& columns() {
    static const std::vector<Column> list = {
        {"readout", "readout", [](const FrameLatency& f) { return f.readout; }},
        {"capture_writes", "capture", [](const FrameLatency& f) { return f.capture_writes; }},
        {"core_start_wait", "start", [](const FrameLatency& f) { return f.core_start_wait; }},
        {"stage1", "stage1", [](const FrameLatency& f) { return f.stage1; }},
        {"intermediate_store", "store", [](const FrameLatency& f) { return f.intermediate_store; }},
        {"stage2", "stage2", [](const FrameLatency& f) { return f.stage2; }},
        {"nms", "nms", [](const FrameLatency& f) { return f.nms; }},
        {"result_write", "result", [](const FrameLatency& f) { return f.result_write; }},
        {"ddr2_wait_arbitration", "d:arb", [](const FrameLatency& f) { return f.wait(Ddr2WaitReason::Arbitration); }},
        {"ddr2_wait_refresh", "d:ref", [](const FrameLatency& f) { return f.wait(Ddr2WaitReason::Refresh); }},
        {"ddr2_wait_row_miss", "d:row", [](const FrameLatency& f) { return f.wait(Ddr2WaitReason::RowMiss); }},
        {"ddr2_wait_front_end", "d:fe", [](const FrameLatency& f) { return f.wait(Ddr2WaitReason::FrontEnd); }},
        {"ddr2_wait_fifo_full", "d:fifo", [](const FrameLatency& f) { return f.wait(Ddr2WaitReason::FifoFull); }},
        {"ddr2_wait_turnaround", "d:turn", [](const FrameLatency& f) { return f.wait(Ddr2WaitReason::Turnaround); }},
        {"ddr2_wait_access", "d:acc", [](const FrameLatency& f) { return f.wait(Ddr2WaitReason::Access); }},
        {"interrupt_to_firmware", "irq", [](const FrameLatency& f) { return f.interrupt_to_firmware; }},
    };
    return list;
}
}  // namespace

CornerLatencyReport build_corner_latency(const std::vector<CapturedFrame>& captures,
                                         const std::vector<HarrisRun>& runs) {
    CornerLatencyReport report;
    std::vector<bool> used(runs.size(), false);
    for (std::size_t i = 0; i < captures.size(); ++i) {
        const CapturedFrame& c = captures[i];
        if (c.dropped) {
            ++report.frames_dropped;
            continue;
        }
        ++report.frames_captured;
        // The buffer's next overwrite bounds which run can have read this frame.
        sc_core::sc_time overwritten = sc_core::sc_max_time();
        for (std::size_t j = i + 1; j < captures.size(); ++j)
            if (captures[j].buffer == c.buffer && captures[j].camera == c.camera) {
                overwritten = captures[j].vsync;
                break;
            }
        const HarrisRun* run = nullptr;
        for (std::size_t r = 0; r < runs.size(); ++r) {
            if (used[r] || runs[r].frame_addr != c.buffer || !runs[r].acknowledged_yet) continue;
            if (runs[r].start < c.written || runs[r].start >= overwritten) continue;
            run = &runs[r];
            used[r] = true;
            break;
        }
        if (!run) {
            ++report.frames_without_run;
            continue;
        }
        FrameLatency f;
        f.camera = c.camera;
        f.index = c.index;
        f.capture = c.capture;
        f.vsync = c.vsync;
        f.readout = c.last_byte - c.vsync;
        f.capture_writes = c.written - c.last_byte;
        f.core_start_wait = run->start - c.written;
        f.stage1 = run->stage1;
        f.intermediate_store = run->intermediate_store;
        f.stage2 = run->stage2;
        f.nms = run->nms;
        f.result_write = run->result_write;
        f.ddr2_wait = run->ddr2_wait;
        f.interrupt_to_firmware = run->interrupt_to_firmware();
        f.total = run->acknowledged - c.vsync;
        f.corners = run->corners;
        f.cycles = run->cycles;
        f.stall_cycles = run->stall_cycles;
        f.pixels_per_clock = run->cycles ? static_cast<double>(run->pixels) / static_cast<double>(run->cycles) : 0.0;
        f.image_pixels = static_cast<std::uint64_t>(run->width) * static_cast<std::uint64_t>(run->height);
        f.image_pixels_per_clock =
            run->cycles ? static_cast<double>(f.image_pixels) / static_cast<double>(run->cycles) : 0.0;
        report.frames.push_back(f);
    }
    std::sort(report.frames.begin(), report.frames.end(),
              [](const FrameLatency& a, const FrameLatency& b) { return a.vsync < b.vsync; });
    return report;
}

sc_core::sc_time FrameLatency::core() const {
    return stage1 + intermediate_store + stage2 + nms + result_write +
           std::accumulate(ddr2_wait.begin(), ddr2_wait.end(), sc_core::SC_ZERO_TIME);
}

std::vector<StereoPair> CornerLatencyReport::stereo_pairs() const {
    std::vector<StereoPair> pairs;
    for (const FrameLatency& left : frames) {
        if (left.camera != "cam_left") continue;
        for (const FrameLatency& right : frames)
            if (right.camera == "cam_right" && right.index == left.index) {
                pairs.push_back({left.index, left.core() + right.core()});
                break;
            }
    }
    return pairs;
}

nlohmann::ordered_json CornerLatencyReport::to_json() const {
    nlohmann::ordered_json out;
    out["frames_captured"] = frames_captured;
    out["frames_dropped"] = frames_dropped;
    out["frames_without_run"] = frames_without_run;
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    double max_sum_error = 0;
    nlohmann::ordered_json mean;
    for (const Column& col : columns()) mean[std::string(col.name) + "_s"] = 0.0;
    double mean_total = 0, mean_core = 0, mean_pixels_per_clock = 0, mean_image_pixels_per_clock = 0;
    for (const FrameLatency& f : frames) {
        nlohmann::ordered_json row = {{"camera", f.camera}, {"frame", f.index}, {"capture", f.capture}};
        sc_core::sc_time sum;
        for (const Column& col : columns()) {
            row[std::string(col.name) + "_s"] = seconds(col.get(f));
            mean[std::string(col.name) + "_s"] = mean[std::string(col.name) + "_s"].get<double>() + seconds(col.get(f));
            sum += col.get(f);
        }
        const sc_core::sc_time core = f.core();
        row["core_s"] = seconds(core);
        row["total_s"] = seconds(f.total);
        row["corners"] = f.corners;
        row["cycles"] = f.cycles;
        row["stall_cycles"] = f.stall_cycles;
        row["pixels_per_clock"] = f.pixels_per_clock;
        row["image_pixels_per_clock"] = f.image_pixels_per_clock;
        max_sum_error = std::max(max_sum_error, std::abs(seconds(sum) - seconds(f.total)));
        mean_total += seconds(f.total);
        mean_core += seconds(core);
        mean_pixels_per_clock += f.pixels_per_clock;
        mean_image_pixels_per_clock += f.image_pixels_per_clock;
        rows.push_back(row);
    }
    const double n = frames.empty() ? 1.0 : static_cast<double>(frames.size());
    for (auto& [key, value] : mean.items()) value = value.get<double>() / n;
    mean["core_s"] = mean_core / n;
    mean["total_s"] = mean_total / n;
    mean["pixels_per_clock"] = mean_pixels_per_clock / n;
    mean["image_pixels_per_clock"] = mean_image_pixels_per_clock / n;
    out["frames_reported"] = frames.size();
    // How far the stages' sum is from the total, worst frame: 0 unless a stage went unaccounted.
    out["breakdown_error_s"] = max_sum_error;
    out["mean"] = mean;
    out["frames"] = rows;
    nlohmann::ordered_json pairs = nlohmann::ordered_json::array();
    double rate_sum = 0;
    for (const StereoPair& p : stereo_pairs()) {
        pairs.push_back({{"frame", p.index}, {"core_s", seconds(p.core)}, {"corner_rate_Hz", p.corner_rate_hz()}});
        rate_sum += p.corner_rate_hz();
    }
    out["stereo_pairs"] = pairs;
    out["mean_stereo_corner_rate_Hz"] = pairs.empty() ? 0.0 : rate_sum / static_cast<double>(pairs.size());
    return out;
}

std::string CornerLatencyReport::table() const {
    if (frames.empty()) return "";
    std::string out = "corner budget per frame (us):\n";
    out += fmt::format("  {:<10} {:>5} {:>8}", "camera", "frame", "capture#");
    for (const Column& col : columns()) out += fmt::format(" {:>8}", col.short_name);
    out += fmt::format(" {:>9} {:>8} {:>6} {:>6}\n", "total", "corners", "px/clk", "img/clk");
    for (const FrameLatency& f : frames) {
        out += fmt::format("  {:<10} {:>5} {:>8}", f.camera, f.index, f.capture);
        for (const Column& col : columns()) out += fmt::format(" {:>8.1f}", us(col.get(f)));
        out += fmt::format(" {:>9.1f} {:>8} {:>6.3f} {:>6.3f}\n", us(f.total), f.corners, f.pixels_per_clock,
                           f.image_pixels_per_clock);
    }
    for (const StereoPair& p : stereo_pairs())
        out += fmt::format("  stereo frame {}: core {:.1f} us for both images, {:.1f} stereo pairs/s\n", p.index,
                           us(p.core), p.corner_rate_hz());
    out += fmt::format("  captured {}, dropped {}, without a corner run {}\n", frames_captured, frames_dropped,
                       frames_without_run);
    return out;
}

}  // namespace rvp
