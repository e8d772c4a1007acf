// The waveform build of the Harris core (rvp_harris_verilated_fst, for `--wave harris[:from..to]`):
// drive a small frame through it with FST tracing, dump a window of clocks, then read the file back
// with the FST reader and check the signals, the window and the value changes.
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "Vharris_core_fst.h"
#include "gtkwave/fstapi.h"
#include "verilated_fst_c.h"

namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kPeriodPs = 10000;  // 100 MHz, the core's default stage clock
constexpr int kWidth = 32, kHeight = 24;

// A checkerboard of 8-pixel squares: its inner crossings are corners.
std::uint64_t pixel(int x, int y) { return ((x / 8 + y / 8) % 2) ? 0x7fff : 0x0000; }

struct DrivenRun {
    std::uint64_t clocks = 0;                   // clocks driven in all
    std::uint64_t corners_in_window = 0;        // corner_valid pulses seen by the driver in the window
    bool done = false;
};

// Resets the core, runs one fused pass over the frame and dumps clocks first..last (inclusive) to
// `path`; stops at `done` or after `max_clocks`.
DrivenRun run_core(const fs::path& path, std::uint64_t first, std::uint64_t last, std::uint64_t max_clocks = 20000) {
    VerilatedContext context;
    context.traceEverOn(true);
    Vharris_core_fst core{&context, "harris_core"};
    VerilatedFstC fst;
    core.trace(&fst, 99);
    fst.set_time_unit("1ps");
    fst.set_time_resolution("1ps");
    fst.open(path.string().c_str());

    DrivenRun run;
    auto clock = [&] {
        const std::uint64_t t = run.clocks * kPeriodPs;
        const bool dumped = run.clocks >= first && run.clocks <= last;
        core.clk = 1;
        core.eval();
        if (dumped) fst.dump(t);
        core.clk = 0;
        core.eval();
        if (dumped) fst.dump(t + kPeriodPs / 2);
        ++run.clocks;
    };
    core.rst = 1;
    core.start = 0;
    core.in_valid = 0;
    clock();
    clock();
    core.rst = 0;
    core.cfg_width = kWidth;
    core.cfg_height = kHeight;
    core.cfg_threshold = 5000;
    core.cfg_nms_window = 5;
    core.cfg_pass = 0;  // fused: stage 1, stage 2 and NMS in one pass
    core.start = 1;
    int next = 0;
    while (run.clocks < max_clocks) {
        // in_ready depends on registers only: settled before this clock's inputs are set.
        core.in_valid = 0;
        if (core.in_ready && next < kWidth * kHeight) {
            core.in_valid = 1;
            core.in_data = pixel(next % kWidth, next / kWidth);
            ++next;
        }
        const bool in_window = run.clocks >= first && run.clocks <= last;
        clock();
        core.start = 0;
        if (core.corner_valid && in_window) ++run.corners_in_window;
        if (core.done) {
            run.done = true;
            break;
        }
    }
    fst.close();
    core.final();
    return run;
}

struct FstContents {
    std::set<std::string> signals;                  // full names, scopes joined by '.'
    std::set<std::string> scopes;
    std::uint64_t start = 0, end = 0;
    std::map<std::string, std::vector<std::pair<std::uint64_t, std::string>>> changes;  // of `watched`
};

struct ChangeCollector {
    std::map<fstHandle, std::string> watched;
    FstContents* out;
};

FstContents read_fst(const fs::path& path, const std::set<std::string>& watched) {
    FstContents contents;
    void* reader = fstReaderOpen(path.string().c_str());
    if (!reader) {
        ADD_FAILURE() << "the FST reader cannot open " << path;
        return contents;
    }
    contents.start = fstReaderGetStartTime(reader);
    contents.end = fstReaderGetEndTime(reader);
    ChangeCollector collector{{}, &contents};
    std::vector<std::string> scope;
    while (const fstHier* h = fstReaderIterateHier(reader)) {
        if (h->htyp == FST_HT_SCOPE) {
            scope.emplace_back(h->u.scope.name);
            std::string name;
            for (const auto& s : scope) name += (name.empty() ? "" : ".") + s;
            contents.scopes.insert(name);
        } else if (h->htyp == FST_HT_UPSCOPE) {
            if (!scope.empty()) scope.pop_back();
        } else if (h->htyp == FST_HT_VAR) {
            std::string name;
            for (const auto& s : scope) name += s + ".";
            name += h->u.var.name;
            // Drop a bit range such as "in_data [47:0]".
            name = name.substr(0, name.find(' '));
            contents.signals.insert(name);
            if (watched.count(name) && !collector.watched.count(h->u.var.handle)) collector.watched[h->u.var.handle] = name;
        }
    }
    fstReaderSetFacProcessMaskAll(reader);
    fstReaderIterBlocks(
        reader,
        [](void* user, std::uint64_t time, fstHandle handle, const unsigned char* value) {
            auto* c = static_cast<ChangeCollector*>(user);
            const auto it = c->watched.find(handle);
            if (it != c->watched.end()) c->out->changes[it->second].emplace_back(time, reinterpret_cast<const char*>(value));
        },
        &collector, nullptr);
    fstReaderClose(reader);
    return contents;
}

std::size_t rising_edges(const std::vector<std::pair<std::uint64_t, std::string>>& changes) {
    std::size_t n = 0;
    for (const auto& [time, value] : changes) n += value == "1";
    return n;
}

// The first names of a set, for a failure message that shows what the file does hold.
std::string some_of(const std::set<std::string>& names) {
    std::string out;
    std::size_t n = 0;
    for (const auto& name : names) {
        if (n++ == 12) return out + " ...";
        out += (out.empty() ? "" : ", ") + name;
    }
    return out;
}

fs::path wave_dir() {
    const fs::path dir = fs::path(RVP_BINARY_DIR) / "tests" / "report" / "waves";
    fs::create_directories(dir);
    return dir;
}

TEST(HarrisWave, WholePassHasTheCoresSignalsAndItsCorners) {
    const fs::path file = wave_dir() / "harris_whole.fst";
    const DrivenRun run = run_core(file, 0, UINT64_MAX);
    ASSERT_TRUE(run.done) << "the core did not finish a " << kWidth << "x" << kHeight << " frame";
    ASSERT_GT(run.corners_in_window, 0u) << "a checkerboard should give corners";
    const FstContents fst = read_fst(file, {"harris_core.clk", "harris_core.corner_valid", "harris_core.done"});
    for (const char* port : {"clk", "rst", "start", "busy", "done", "in_valid", "in_ready", "in_data", "store_valid",
                             "response_valid", "map_valid", "corner_valid", "corner_x", "corner_y", "corner_r"})
        EXPECT_TRUE(fst.signals.count(std::string("harris_core.") + port)) << port << " not among " << some_of(fst.signals);
    // The inside of the core is traced too (under the module scope, below the ports): its stages are scopes.
    for (const char* scope : {"harris_core.harris_core.stage1", "harris_core.harris_core.stage2", "harris_core.harris_core.nms"})
        EXPECT_TRUE(fst.scopes.count(scope)) << scope << " not among " << some_of(fst.scopes);
    EXPECT_EQ(fst.start, 0u);
    EXPECT_EQ(fst.end, (run.clocks - 1) * kPeriodPs + kPeriodPs / 2);
    EXPECT_EQ(rising_edges(fst.changes.at("harris_core.clk")), run.clocks);
    // corner_valid is a one-clock pulse per corner, so each rise in the file is one corner the driver saw
    // (two corners on consecutive clocks would merge: the checkerboard's are apart).
    EXPECT_EQ(rising_edges(fst.changes.at("harris_core.corner_valid")), run.corners_in_window);
    EXPECT_EQ(rising_edges(fst.changes.at("harris_core.done")), 1u);
}

TEST(HarrisWave, WindowHoldsOnlyItsClocks) {
    const fs::path file = wave_dir() / "harris_window.fst";
    const std::uint64_t first = 100, last = 299;
    const DrivenRun run = run_core(file, first, last);
    ASSERT_GT(run.clocks, last);
    const FstContents fst = read_fst(file, {"harris_core.clk"});
    EXPECT_EQ(fst.start, first * kPeriodPs);
    EXPECT_EQ(fst.end, last * kPeriodPs + kPeriodPs / 2);
    EXPECT_EQ(rising_edges(fst.changes.at("harris_core.clk")), last - first + 1);
    // A window's file is smaller than the whole pass's.
    const fs::path whole = wave_dir() / "harris_whole_for_size.fst";
    run_core(whole, 0, UINT64_MAX);
    EXPECT_LT(fs::file_size(file), fs::file_size(whole));
}

}  // namespace
