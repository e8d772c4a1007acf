// Traces of whole runs (the trace_runs fixture in CMakeLists.txt writes them): valid trace-event
// JSON in the documented format, the documented tracks, spans that nest on every track, and
// timelines that agree with the same run's report: every frame's Harris stages and DDR2 waits last
// exactly what corner_latency says, the CPU's WFI time is the report's, one DDR2 span per transaction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

using Json = nlohmann::json;

// Times in integer picoseconds: the trace writes exact microsecond decimals with 6 digits.
std::int64_t ps_of_us(const Json& v) { return std::llround(v.get<double>() * 1e6); }
std::int64_t ps_of_s(const Json& v) { return std::llround(v.get<double>() * 1e12); }

struct Span {
    std::string name;
    std::int64_t start = 0, dur = 0;
    Json args;
    std::int64_t end() const { return start + dur; }
};

struct TracedRun {
    Json trace, report;
    std::uint64_t file_bytes = 0;
    std::map<int, std::string> processes;                // pid -> name
    std::map<std::pair<int, int>, std::string> threads;  // (pid, tid) -> name
    // "process/thread" -> spans and instants, in file order.
    std::map<std::string, std::vector<Span>> spans, instants;
    // "process/name" -> counter samples (ph C; dur 0, the values in args), in file order.
    std::map<std::string, std::vector<Span>> counters;

    std::vector<Span> spans_of(const std::string& track) const {
        auto it = spans.find(track);
        return it == spans.end() ? std::vector<Span>{} : it->second;
    }
    // Spans of every track of `process` whose thread name starts with `thread` (lanes: "harris 2").
    std::vector<Span> spans_under(const std::string& process, const std::string& thread) const {
        std::vector<Span> out;
        for (const auto& [track, list] : spans)
            if (track.rfind(process + "/" + thread, 0) == 0) out.insert(out.end(), list.begin(), list.end());
        return out;
    }
};

Json load_json(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": missing (did the trace_runs fixture run?)");
    return Json::parse(in);
}

const TracedRun& traced_run(const std::string& name) {
    static std::map<std::string, TracedRun> cache;
    auto it = cache.find(name);
    if (it != cache.end()) return it->second;
    TracedRun r;
    const std::string dir = std::string(TRACE_OUT) + "/" + name;
    r.trace = load_json(dir + "/trace.json");
    r.report = load_json(dir + "/report.json");
    r.file_bytes = std::filesystem::file_size(dir + "/trace.json");
    for (const Json& e : r.trace.at("traceEvents")) {
        if (e.at("ph") != "M") continue;
        if (e.at("name") == "process_name") r.processes[e.at("pid")] = e.at("args").at("name");
        if (e.at("name") == "thread_name") r.threads[{e.at("pid"), e.at("tid")}] = e.at("args").at("name");
    }
    for (const Json& e : r.trace.at("traceEvents")) {
        if (e.at("ph") == "M") continue;
        Span s{e.at("name"), ps_of_us(e.at("ts")), e.contains("dur") ? ps_of_us(e.at("dur")) : 0,
               e.contains("args") ? e.at("args") : Json::object()};
        if (e.at("ph") == "C") {
            r.counters[r.processes.at(e.at("pid")) + "/" + s.name].push_back(s);
            continue;
        }
        const std::string track = r.processes.at(e.at("pid")) + "/" + r.threads.at({e.at("pid"), e.at("tid")});
        (e.at("ph") == "X" ? r.spans : r.instants)[track].push_back(s);
    }
    return cache.emplace(name, std::move(r)).first->second;
}

void expect_valid_format(const TracedRun& r, const std::string& level) {
    EXPECT_EQ(r.trace.at("displayTimeUnit"), "ns");
    EXPECT_EQ(r.trace.at("otherData").at("generator"), "robot-vp");
    EXPECT_EQ(r.trace.at("otherData").at("level"), level);
    std::uint64_t events = 0;
    for (const Json& e : r.trace.at("traceEvents")) {
        ASSERT_TRUE(e.contains("ph") && e.contains("pid") && e.contains("name")) << e.dump();
        const std::string ph = e.at("ph");
        ASSERT_TRUE(ph == "X" || ph == "i" || ph == "C" || ph == "M") << e.dump();
        if (ph == "M") continue;
        ++events;
        ASSERT_TRUE(e.at("name").is_string() && e.at("tid").is_number_unsigned() && e.at("ts").is_number()) << e.dump();
        EXPECT_GE(e.at("ts").get<double>(), 0.0);
        if (ph == "X") {
            EXPECT_GE(e.at("dur").get<double>(), 0.0) << e.dump();
        } else if (ph == "C") {
            ASSERT_TRUE(e.contains("args") && !e.at("args").empty()) << e.dump();
            for (const auto& [key, value] : e.at("args").items()) EXPECT_TRUE(value.is_number()) << e.dump();
        } else {
            EXPECT_EQ(e.at("s"), "t");
        }
        EXPECT_TRUE(r.threads.count({e.at("pid"), e.at("tid")})) << "unnamed track: " << e.dump();
    }
    // The report says what was written.
    const Json& t = r.report.at("trace");
    EXPECT_EQ(t.at("level"), level);
    EXPECT_EQ(t.at("events").get<std::uint64_t>(), events);
    EXPECT_EQ(t.at("bytes").get<std::uint64_t>(), r.file_bytes);
}

// Perfetto draws the spans of one thread as a stack: they must nest or follow each other.
void expect_spans_nest(const TracedRun& r) {
    for (const auto& [track, list] : r.spans) {
        std::vector<Span> sorted = list;
        std::stable_sort(sorted.begin(), sorted.end(), [](const Span& a, const Span& b) {
            return a.start != b.start ? a.start < b.start : a.dur > b.dur;
        });
        std::vector<std::int64_t> open_ends;
        for (const Span& s : sorted) {
            while (!open_ends.empty() && open_ends.back() <= s.start) open_ends.pop_back();
            if (!open_ends.empty()) {
                ASSERT_LE(s.end(), open_ends.back())
                    << track << ": '" << s.name << "' at " << s.start << " ps overlaps a span it is not inside";
            }
            open_ends.push_back(s.end());
        }
    }
}

// Every frame of the report's corner_latency against its Harris run in the trace.
void expect_stages_equal_report(const TracedRun& r) {
    const Json& metrics = r.report.at("metrics");
    const Json& frames = metrics.at("corner_latency").at("frames");
    ASSERT_FALSE(frames.empty());
    const std::vector<Span> runs_track = r.spans_of("harris/runs");
    const std::vector<Span> acks = r.spans_of("harris/interrupt to firmware");
    std::vector<Span> runs;
    for (const Span& s : runs_track)
        if (s.name == "run") runs.push_back(s);
    EXPECT_EQ(runs.size(), metrics.at("harris").at("runs").get<std::size_t>());
    const std::vector<std::string> stage_names = {"stage1",
                                                  "intermediate_store",
                                                  "stage2",
                                                  "nms",
                                                  "result_write",
                                                  "ddr2_wait_arbitration",
                                                  "ddr2_wait_refresh",
                                                  "ddr2_wait_row_miss",
                                                  "ddr2_wait_front_end",
                                                  "ddr2_wait_fifo_full",
                                                  "ddr2_wait_turnaround",
                                                  "ddr2_wait_access"};
    for (const Json& f : frames) {
        const std::string camera = f.at("camera");
        const std::uint64_t index = f.at("frame");
        SCOPED_TRACE(camera + " frame " + std::to_string(index));
        // The frame's VSYNC from its capture record; the run starts after readout, writes and the wait.
        std::int64_t vsync = -1;
        for (const Json& rec :
             metrics.at("cam_rx_" + std::string(camera == "cam_left" ? "left" : "right")).at("records"))
            if (rec.at("camera_frame") == index) vsync = ps_of_s(rec.at("frame_start_s"));
        ASSERT_GE(vsync, 0);
        const std::int64_t run_start =
            vsync + ps_of_s(f.at("readout_s")) + ps_of_s(f.at("capture_writes_s")) + ps_of_s(f.at("core_start_wait_s"));
        const Span* run_span = nullptr;
        for (const Span& s : runs)
            if (std::llabs(s.start - run_start) <= 2) run_span = &s;
        ASSERT_NE(run_span, nullptr) << "no Harris run starting at " << run_start << " ps";
        // The capture span: VSYNC to the last write, i.e. readout + capture writes.
        bool capture_found = false;
        for (const Span& s : r.spans_of(std::string("cam_rx_") + (camera == "cam_left" ? "left" : "right") + "/frames"))
            if (s.name == "capture" && s.args.at("frame") == index) {
                capture_found = true;
                EXPECT_EQ(s.start, vsync);
                EXPECT_NEAR(s.dur, ps_of_s(f.at("readout_s")) + ps_of_s(f.at("capture_writes_s")), 2);
            }
        EXPECT_TRUE(capture_found);

        // The stage spans inside the run: each name's total is the report's, and they tile the run.
        std::map<std::string, std::int64_t> total;
        std::vector<Span> children;
        for (const Span& s : runs_track)
            if (s.name != "run" && s.start >= run_span->start && s.end() <= run_span->end()) children.push_back(s);
        std::sort(children.begin(), children.end(), [](const Span& a, const Span& b) { return a.start < b.start; });
        std::int64_t at = run_span->start;
        for (const Span& s : children) {
            EXPECT_EQ(s.start, at) << "gap or overlap before '" << s.name << "'";
            at = s.end();
            total[s.name] += s.dur;
            EXPECT_TRUE(std::find(stage_names.begin(), stage_names.end(), s.name) != stage_names.end()) << s.name;
        }
        EXPECT_EQ(at, run_span->end());
        for (const std::string& stage : stage_names)
            EXPECT_NEAR(static_cast<double>(total[stage]), static_cast<double>(ps_of_s(f.at(stage + "_s"))), 1.0)
                << stage;
        // The firmware's acknowledgement follows the run's end.
        bool ack_found = false;
        for (const Span& s : acks)
            if (s.start == run_span->end()) {
                ack_found = true;
                EXPECT_NEAR(static_cast<double>(s.dur), static_cast<double>(ps_of_s(f.at("interrupt_to_firmware_s"))),
                            1.0);
            }
        EXPECT_TRUE(ack_found);
    }
}

bool has_track(const TracedRun& r, const std::string& process, const std::string& thread) {
    for (const auto& [key, name] : r.threads)
        if (name == thread && r.processes.at(key.first) == process) return true;
    return false;
}

}  // namespace

TEST(TraceTransaction, IsValidTraceEventJsonInTheDocumentedFormat) {
    const TracedRun& r = traced_run("transaction");
    expect_valid_format(r, "transaction");
}

TEST(TraceTransaction, HasOneTrackPerInitiatorAndDevice) {
    const TracedRun& r = traced_run("transaction");
    for (const auto& [process, thread] :
         std::vector<std::pair<std::string, std::string>>{{"cpu", "busy / wfi"},
                                                          {"firmware", "phases"},
                                                          {"firmware", "marks"},
                                                          {"cam_left", "frames"},
                                                          {"cam_right", "frames"},
                                                          {"cam_rx_left", "frames"},
                                                          {"cam_rx_right", "frames"},
                                                          {"harris", "runs"},
                                                          {"harris", "interrupt to firmware"},
                                                          {"harris", "ddr2 stalls"},
                                                          {"ekf", "operations"},
                                                          {"ddr2", "cam_rx_left"},
                                                          {"ddr2", "cam_rx_right"},
                                                          {"ddr2", "harris"}})
        EXPECT_TRUE(has_track(r, process, thread)) << process << " / " << thread;
    // Command-level tracks stay out of a transaction-level trace.
    EXPECT_FALSE(has_track(r, "ddr2", "bank 0"));
    EXPECT_FALSE(has_track(r, "cam_left", "lines"));
    EXPECT_FALSE(has_track(r, "cam_rx_left", "bursts"));
}

TEST(TraceTransaction, SpansOnEveryTrackNest) { expect_spans_nest(traced_run("transaction")); }

TEST(TraceTransaction, HarrisStageDurationsEqualTheReportsBreakdownPerFrame) {
    const TracedRun& r = traced_run("transaction");
    EXPECT_EQ(r.report.at("metrics").at("corner_latency").at("frames").size(), 2u);  // the first stereo frame
    expect_stages_equal_report(r);
}

TEST(TraceTransaction, OneDdr2SpanPerTransactionNamedByItsLatencyReason) {
    const TracedRun& r = traced_run("transaction");
    const Json& ddr2 = r.report.at("metrics").at("ddr2");
    const std::vector<Span> spans = r.spans_under("ddr2", "");
    EXPECT_EQ(spans.size(), ddr2.at("reads").get<std::uint64_t>() + ddr2.at("writes").get<std::uint64_t>());
    std::set<std::string> allowed, seen;
    for (const char* op : {"read", "write"})
        for (const char* reason : {"row hit", "row miss", "row conflict", "refresh", "arbitration"})
            allowed.insert(std::string(op) + ": " + reason);
    for (const Span& s : spans) {
        ASSERT_TRUE(allowed.count(s.name)) << s.name;
        seen.insert(s.name);
    }
    // corner_budget's shared port sees every kind of wait.
    for (const char* name : {"read: row hit", "write: row miss", "read: refresh", "write: arbitration"})
        EXPECT_TRUE(seen.count(name)) << name;
    // The core's stalls: as many stall clocks as the runs report, in time.
    std::int64_t stalled = 0;
    for (const Span& s : r.spans_of("harris/ddr2 stalls")) stalled += s.dur;
    std::int64_t waits = 0;
    for (const Json& run_record : r.report.at("metrics").at("harris").at("run_records"))
        for (const auto& [reason, seconds] : run_record.at("ddr2_wait_s").items()) waits += ps_of_s(seconds);
    EXPECT_NEAR(static_cast<double>(stalled), static_cast<double>(waits), 1e3);  // 1 ns over six runs
}

TEST(TraceTransaction, CpuBusyAndWfiTileTheRunAndMatchTheReport) {
    const TracedRun& r = traced_run("transaction");
    const Json& cpu = r.report.at("metrics").at("cpu");
    std::vector<Span> spans = r.spans_of("cpu/busy / wfi");
    ASSERT_GE(spans.size(), 2u);
    std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) { return a.start < b.start; });
    std::int64_t at = 0, wfi = 0;
    for (std::size_t i = 0; i < spans.size(); ++i) {
        EXPECT_EQ(spans[i].start, at);
        EXPECT_EQ(spans[i].name, i % 2 == 0 ? "busy" : "wfi");
        if (spans[i].name == "wfi") wfi += spans[i].dur;
        at = spans[i].end();
    }
    EXPECT_EQ(at, ps_of_s(r.report.at("metrics").at("run").at("simulated_time_s")));
    // The report counts a WFI when the CPU wakes from it; the trace closes one still open at the end.
    if (spans.back().name == "wfi") wfi -= spans.back().dur;
    EXPECT_NEAR(static_cast<double>(wfi), static_cast<double>(ps_of_s(cpu.at("wfi_time_s"))), 2.0);
    const std::vector<Span> irqs =
        r.instants.count("cpu/busy / wfi") ? r.instants.at("cpu/busy / wfi") : std::vector<Span>{};
    EXPECT_EQ(irqs.size(), cpu.at("interrupts").get<std::size_t>());
    for (const Span& i : irqs) EXPECT_EQ(i.name, "machine external interrupt");
}

TEST(TraceTransaction, CameraFramesAndCapturesMatchTheReport) {
    const TracedRun& r = traced_run("transaction");
    const Json& m = r.report.at("metrics");
    for (const char* side : {"left", "right"}) {
        const std::vector<Span> frames = r.spans_of(std::string("cam_") + side + "/frames");
        EXPECT_EQ(frames.size(), m.at(std::string("cam_") + side).at("frames").get<std::size_t>());
        std::size_t captures = 0;
        for (const Span& s : r.spans_of(std::string("cam_rx_") + side + "/frames")) captures += s.name == "capture";
        EXPECT_EQ(captures, m.at(std::string("cam_rx_") + side).at("frames_done").get<std::size_t>());
    }
}

TEST(TraceFrame, FrameLevelHoldsFramesRunsAndStagesOnly) {
    const TracedRun& r = traced_run("frame");
    expect_valid_format(r, "frame");
    expect_spans_nest(r);
    expect_stages_equal_report(r);
    EXPECT_TRUE(r.spans_under("ddr2", "").empty());
    EXPECT_FALSE(has_track(r, "harris", "ddr2 stalls"));
    // Frame level is small: tens of spans and instants per frame (besides the DDR2 bandwidth counters).
    std::size_t events = 0;
    for (const auto& [track, list] : r.spans) events += list.size();
    for (const auto& [track, list] : r.instants) events += list.size();
    EXPECT_LT(events, 1000u);
}

TEST(TraceCommand, CommandLevelAddsDdr2CommandsAndCameraLinesAndEndsCleanlyAtTheTimeLimit) {
    const TracedRun& r = traced_run("command");
    expect_valid_format(r, "command");
    expect_spans_nest(r);
    EXPECT_EQ(r.report.at("metrics").at("run").at("stop"), "time_limit");
    const std::set<std::string> commands = {"ACT", "RD", "WR", "PRE", "PREA", "REF"};
    std::size_t refreshes = 0, bank_commands = 0;
    for (const Span& s : r.spans_of("ddr2/all banks")) {
        EXPECT_TRUE(s.name == "PREA" || s.name == "REF") << s.name;
        refreshes += s.name == "REF";
    }
    for (int b = 0; b < 4; ++b)
        for (const Span& s : r.spans_of("ddr2/bank " + std::to_string(b))) {
            EXPECT_TRUE(commands.count(s.name)) << s.name;
            ++bank_commands;
        }
    EXPECT_EQ(refreshes, r.report.at("metrics").at("ddr2").at("refreshes").get<std::size_t>());
    EXPECT_GT(bank_commands, 1000u);
    // Transactions carry their address and wait parts at this level.
    std::size_t with_address = 0;
    const std::vector<Span> transactions = r.spans_under("ddr2", "cam_rx_left");
    for (const Span& s : transactions) with_address += s.args.contains("addr");
    EXPECT_EQ(with_address, transactions.size());
    EXPECT_FALSE(transactions.empty());
    // Lines of the frame being captured, in order from y = 0, each 1280 bytes at 24 MHz PCLK = 53.33 us.
    const std::vector<Span> lines = r.spans_of("cam_left/lines");
    ASSERT_GT(lines.size(), 10u);
    for (std::size_t i = 0; i < 10; ++i) {
        EXPECT_EQ(lines[i].args.at("y"), static_cast<int>(i));
        EXPECT_NEAR(static_cast<double>(lines[i].dur), 1280.0 / 24e6 * 1e12, 1e3);
    }
    EXPECT_FALSE(r.spans_of("cam_rx_left/bursts").empty());
}

TEST(TraceSlam, EkfOperationsAreSpansThatMatchTheReport) {
    const TracedRun& r = traced_run("slam");
    expect_valid_format(r, "frame");
    expect_spans_nest(r);
    const Json& ekf = r.report.at("metrics").at("ekf");
    const std::vector<Span> ops = r.spans_of("ekf/operations");
    EXPECT_EQ(ops.size(), ekf.at("operations").get<std::size_t>());
    ASSERT_FALSE(ops.empty());
    std::int64_t busy = 0;
    for (const auto& [name, stats] : ekf.at("per_op").items()) {
        std::size_t count = 0;
        std::uint64_t cycles = 0;
        std::int64_t time = 0;
        for (const Span& s : ops)
            if (s.name == name) {
                ++count;
                cycles += s.args.at("cycles").get<std::uint64_t>();
                time += s.dur;
            }
        EXPECT_EQ(count, stats.at("operations").get<std::size_t>()) << name;
        EXPECT_EQ(cycles, stats.at("cycles").get<std::uint64_t>()) << name;
        EXPECT_NEAR(static_cast<double>(time), static_cast<double>(ps_of_s(stats.at("time_s"))), 1.0) << name;
        busy += time;
    }
    EXPECT_NEAR(static_cast<double>(busy), static_cast<double>(ps_of_s(ekf.at("busy_s"))), 2.0);
}

// The busy share per cpu.trace_busy_window (1 ms), integrated over the run, is the CPU's busy time.
TEST(TraceTransaction, CpuBusyShareCounterIntegratesToTheBusyTime) {
    const TracedRun& r = traced_run("transaction");
    std::vector<Span> spans = r.spans_of("cpu/busy / wfi");
    std::int64_t busy = 0;
    for (const Span& s : spans) busy += s.name == "busy" ? s.dur : 0;
    const std::vector<Span>& samples = r.counters.at("cpu/busy");
    ASSERT_GE(samples.size(), 2u);
    const std::int64_t end = ps_of_s(r.report.at("metrics").at("run").at("simulated_time_s"));
    const std::int64_t window = 1'000'000'000;  // 1 ms, the key's default
    EXPECT_EQ(samples.front().start, 0);
    double integral = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const double share = samples[i].args.at("share").get<double>();
        EXPECT_GE(share, 0.0);
        EXPECT_LE(share, 1.0);
        EXPECT_EQ(samples[i].start % window, 0) << "a sample starts a window";
        if (i > 0) {
            EXPECT_NE(share, samples[i - 1].args.at("share").get<double>()) << "written on change only";
        }
        const std::int64_t until = i + 1 < samples.size() ? samples[i + 1].start : end;
        integral += share * static_cast<double>(until - samples[i].start);
    }
    // The shares are doubles of whole windows: a few ps of rounding over the run at most.
    EXPECT_NEAR(integral, static_cast<double>(busy), 100.0);
}

// The camera receivers' FIFO fill and the Harris read-ahead: within their configured limits, and the
// FIFO's highest sample is the report's max_fifo_bytes.
TEST(TraceTransaction, FifoAndReadAheadCountersStayWithinTheirLimits) {
    const TracedRun& r = traced_run("transaction");
    const Json& m = r.report.at("metrics");
    for (const char* rx : {"cam_rx_left", "cam_rx_right"}) {
        // Written on change only: the FIFO holds one burst at each write's completion while DDR2
        // keeps up, so a few samples per frame.
        const std::vector<Span>& fifo = r.counters.at(std::string(rx) + "/fifo");
        ASSERT_GE(fifo.size(), 2u) << rx;
        for (std::size_t i = 1; i < fifo.size(); ++i) EXPECT_NE(fifo[i].args.at("bytes"), fifo[i - 1].args.at("bytes"));
        std::uint64_t highest = 0;
        for (const Span& s : fifo) highest = std::max(highest, s.args.at("bytes").get<std::uint64_t>());
        EXPECT_EQ(highest, m.at(rx).at("max_fifo_bytes").get<std::uint64_t>()) << rx;
        EXPECT_LE(highest, m.at(rx).at("fifo_depth").get<std::uint64_t>()) << rx;
        // Empty when a frame's last write is done (the run ends during the second frame's capture).
        EXPECT_TRUE(std::any_of(fifo.begin() + 1, fifo.end(), [](const Span& s) { return s.args.at("bytes") == 0; }))
            << rx;
    }
    const Json& dma = m.at("harris").at("dma");
    // The read-ahead changes with every burst: command level only.
    EXPECT_FALSE(r.counters.count("harris/read-ahead"));
    const std::vector<Span>& ahead = traced_run("command").counters.at("harris/read-ahead");
    ASSERT_GT(ahead.size(), 100u);
    for (const Span& s : ahead)
        EXPECT_LE(s.args.at("bytes").get<std::uint64_t>(), dma.at("queue_bytes").get<std::uint64_t>());
    // corner_budget's Harris DMA preset has a write queue of 1: its track exists and stays within it.
    const std::vector<Span>& writes = r.counters.at("harris/write queue");
    ASSERT_FALSE(writes.empty());
    for (const Span& s : writes)
        EXPECT_LE(s.args.at("writes").get<std::uint64_t>(), dma.at("max_writes_in_flight").get<std::uint64_t>());
}

// The SLAM firmware names its phases (simctl PHASE): each keyframe is a run of named phases from
// "capture" to "ekf update" with no gap or overlap, and the phases last what the firmware's own
// timeline (read through TIME_LO right after each PHASE write) says.
TEST(TraceSlam, NamedPhasesTileEachKeyframeAndMatchTheTimeline) {
    const TracedRun& r = traced_run("slam");
    std::vector<Span> phases = r.spans_of("firmware/phases");
    std::sort(phases.begin(), phases.end(), [](const Span& a, const Span& b) { return a.start < b.start; });
    std::vector<std::vector<Span>> keyframes;
    for (std::size_t i = 0; i < phases.size(); ++i) {
        if (i == 0 || phases[i].start != phases[i - 1].end()) keyframes.emplace_back();
        EXPECT_TRUE(i == 0 || phases[i].start >= phases[i - 1].end()) << "phases overlap at " << phases[i].start;
        keyframes.back().push_back(phases[i]);
    }
    const Json& timeline = r.report.at("metrics").at("slam").at("timeline");
    ASSERT_GE(timeline.size(), 2u);
    // The run ends at its time limit: a last keyframe may be cut short, all before it are whole.
    ASSERT_GE(keyframes.size(), timeline.size());
    const std::vector<std::string> order = {"capture",     "harris left", "harris right", "match",
                                            "triangulate", "ekf predict", "ekf update"};
    for (std::size_t k = 0; k < timeline.size(); ++k) {
        const Json& row = timeline[k];
        std::vector<std::string> names;
        for (const Span& s : keyframes[k]) names.push_back(s.name);
        ASSERT_EQ(names, order) << "keyframe " << k;
        std::map<std::string, std::int64_t> d;
        for (const Span& s : keyframes[k]) d[s.name] = s.dur;
        // The firmware reads the time one MMIO read after each PHASE write: its stage times and the
        // phase boundaries differ by that read's latency (a few bus clocks), not by more than 1 us.
        const double tolerance = 1e6;
        const auto near = [&](const char* stage, std::int64_t ps) {
            EXPECT_NEAR(static_cast<double>(ps), static_cast<double>(ps_of_s(row.at(stage))), tolerance)
                << "keyframe " << k << " " << stage;
        };
        near("harris_s", d["harris left"] + d["harris right"]);
        near("match_s", d["match"]);
        near("triangulate_s", d["triangulate"]);
        near("predict_s", d["ekf predict"]);
        near("update_s", d["ekf update"]);
        // "capture" starts in the latch handler at the captured left frame's VSYNC interrupt and
        // ends where the report's capture stage ends.
        const std::int64_t vsync = ps_of_s(row.at("vsync_s"));
        EXPECT_GE(keyframes[k].front().start, vsync);
        EXPECT_NEAR(static_cast<double>(keyframes[k].front().end()),
                    static_cast<double>(vsync + ps_of_s(row.at("capture_s"))), tolerance);
        // The report's timeline row carries the same phases by name.
        for (const Span& s : keyframes[k])
            EXPECT_NEAR(static_cast<double>(ps_of_s(row.at("phases").at(s.name))), static_cast<double>(s.dur), 1.0)
                << "keyframe " << k << " " << s.name;
    }
    // simctl's per-name totals in report.json are the spans' sums.
    for (const Json& p : r.report.at("metrics").at("simctl").at("phases")) {
        std::int64_t total = 0;
        for (const Span& s : phases) total += s.name == p.at("name") ? s.dur : 0;
        EXPECT_NEAR(static_cast<double>(total), static_cast<double>(ps_of_s(p.at("total_s"))), 2.0) << p.dump();
    }
}
