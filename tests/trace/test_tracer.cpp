// The trace writer: the JSON it streams, exact timestamps, tracks, lanes, levels; and the firmware
// phase spans simctl derives from MARK writes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tests/models/bus_probe.h"
#include "core/input_error.h"
#include "models/simctl/simctl.h"
#include "core/tracer.h"

using namespace rvp;
using sc_core::SC_NS;
using sc_core::SC_PS;
using sc_core::sc_time;
using sc_core::SC_US;

namespace {

std::string temp_path(const std::string& name) { return (std::filesystem::path(testing::TempDir()) / name).string(); }

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// The events of one phase ("X", "i", "M") named `name` (any name if empty).
std::vector<nlohmann::json> events(const nlohmann::json& trace, const std::string& phase,
                                   const std::string& name = "") {
    std::vector<nlohmann::json> out;
    for (const auto& e : trace["traceEvents"])
        if (e["ph"] == phase && (name.empty() || e["name"] == name)) out.push_back(e);
    return out;
}

}  // namespace

TEST(TraceLevel, ParsesTheThreeNamesAndNothingElse) {
    EXPECT_EQ(trace::parse_level("frame"), trace::Level::Frame);
    EXPECT_EQ(trace::parse_level("transaction"), trace::Level::Transaction);
    EXPECT_EQ(trace::parse_level("command"), trace::Level::Command);
    EXPECT_FALSE(trace::parse_level("Frame"));
    EXPECT_FALSE(trace::parse_level(""));
    EXPECT_FALSE(trace::parse_level("transactions"));
    for (auto level : {trace::Level::Frame, trace::Level::Transaction, trace::Level::Command})
        EXPECT_EQ(trace::parse_level(trace::level_name(level)), level);
}

TEST(Tracer, WritesTraceEventJsonWithExactMicrosecondTimestamps) {
    const std::string path = temp_path("exact.json");
    {
        trace::Tracer tracer(path, trace::Level::Transaction);
        EXPECT_TRUE(tracer.at(trace::Level::Frame));
        EXPECT_TRUE(tracer.at(trace::Level::Transaction));
        EXPECT_FALSE(tracer.at(trace::Level::Command));
        const trace::Track a = tracer.track("ddr2", "harris");
        const trace::Track b = tracer.track("ddr2", "cpu");
        const trace::Track c = tracer.track("cpu", "busy / wfi");
        EXPECT_EQ(a.pid, b.pid);
        EXPECT_NE(a.tid, b.tid);
        EXPECT_NE(a.pid, c.pid);
        EXPECT_EQ(tracer.track("ddr2", "harris").tid, a.tid);  // same name, same track
        // 1 ps after 1.5 ms, lasting 3.75 ns: ts 1500.000001 us, dur 0.00375 us.
        tracer.span(a, "read: row hit", sc_time(1500000001, SC_PS), sc_time(1500003751, SC_PS))
            .arg("bytes", 64u)
            .arg_hex("addr", 0x80001000u)
            .arg_us("wait_us", sc_time(7, SC_NS))
            .arg("ok", true)
            .arg("ratio", 0.25)
            .arg("why", "quote \" and \\ and\nnewline");
        tracer.instant(c, "machine external interrupt", sc_time(2, SC_US));
        tracer.span(c, "backwards", sc_time(5, SC_US), sc_time(4, SC_US));  // written as zero length
        tracer.counter(a, "bandwidth MB/s", sc_time(3, SC_US)).arg("read", 12.5).arg("write", 0u);
        EXPECT_EQ(tracer.events(), 4u);
        tracer.finish(sc_time(10, SC_US));
    }
    const std::string text = read_text(path);
    // Exact decimals, straight from the integer picoseconds.
    EXPECT_NE(text.find("\"ts\":1500.000001,"), std::string::npos) << text;
    EXPECT_NE(text.find("\"dur\":0.00375"), std::string::npos) << text;
    EXPECT_NE(text.find("\"wait_us\":0.007"), std::string::npos) << text;
    EXPECT_NE(text.find("\"ts\":2,"), std::string::npos) << text;

    const nlohmann::json trace = nlohmann::json::parse(text);  // throws on invalid JSON
    EXPECT_EQ(trace["displayTimeUnit"], "ns");
    EXPECT_EQ(trace["otherData"]["level"], "transaction");
    const auto spans = events(trace, "X");
    ASSERT_EQ(spans.size(), 2u);
    EXPECT_EQ(spans[0]["args"]["addr"], "0x80001000");
    EXPECT_EQ(spans[0]["args"]["bytes"], 64);
    EXPECT_EQ(spans[0]["args"]["ok"], true);
    EXPECT_EQ(spans[0]["args"]["why"], "quote \" and \\ and\nnewline");
    EXPECT_DOUBLE_EQ(spans[0]["args"]["ratio"].get<double>(), 0.25);
    EXPECT_EQ(spans[1]["dur"], 0);
    const auto instants = events(trace, "i");
    ASSERT_EQ(instants.size(), 1u);
    EXPECT_EQ(instants[0]["s"], "t");
    const auto counters = events(trace, "C");
    ASSERT_EQ(counters.size(), 1u);
    EXPECT_EQ(counters[0]["name"], "bandwidth MB/s");
    EXPECT_EQ(counters[0]["pid"], spans[0]["pid"]);  // in the process of the track it was given
    EXPECT_DOUBLE_EQ(counters[0]["args"]["read"].get<double>(), 12.5);
    EXPECT_EQ(counters[0]["args"]["write"], 0);
    // Every process and thread is named; names map back to the tracks used.
    std::map<std::pair<int, int>, std::string> threads;
    std::map<int, std::string> processes;
    for (const auto& m : events(trace, "M")) {
        if (m["name"] == "process_name") processes[m["pid"]] = m["args"]["name"];
        if (m["name"] == "thread_name") threads[{m["pid"], m["tid"]}] = m["args"]["name"];
    }
    EXPECT_EQ(processes.size(), 2u);
    EXPECT_EQ(processes[spans[0]["pid"]], "ddr2");
    EXPECT_EQ((threads[{spans[0]["pid"], spans[0]["tid"]}]), "harris");
    EXPECT_EQ((threads[{instants[0]["pid"], instants[0]["tid"]}]), "busy / wfi");
}

TEST(Tracer, ClosersEndOpenSpansAtTheEndOfTheRun) {
    const std::string path = temp_path("closers.json");
    trace::Tracer tracer(path, trace::Level::Frame);
    const trace::Track t = tracer.track("cpu", "busy / wfi");
    std::vector<int> order;
    tracer.at_finish([&](const sc_time& end) {
        order.push_back(1);
        tracer.span(t, "busy", sc_time(3, SC_US), end);
    });
    tracer.at_finish([&](const sc_time&) { order.push_back(2); });
    tracer.finish(sc_time(8, SC_US));
    tracer.finish(sc_time(9, SC_US));  // a second finish does nothing
    EXPECT_EQ(order, (std::vector<int>{1, 2}));
    const nlohmann::json trace = nlohmann::json::parse(read_text(path));
    const auto spans = events(trace, "X", "busy");
    ASSERT_EQ(spans.size(), 1u);
    EXPECT_EQ(spans[0]["ts"], 3);
    EXPECT_EQ(spans[0]["dur"], 5);
}

TEST(Tracer, StreamsLargeTracesInChunksAndStaysValid) {
    const std::string path = temp_path("large.json");
    std::uint64_t bytes = 0;
    {
        trace::Tracer tracer(path, trace::Level::Transaction);
        const trace::Track t = tracer.track("ddr2", "harris");
        for (int i = 0; i < 40000; ++i)
            tracer.span(t, "write: arbitration", sc_time(i * 10, SC_NS), sc_time(i * 10 + 7, SC_NS));
        // Written as it goes: most of it is in the file before the end.
        EXPECT_GT(std::filesystem::file_size(path), 1u << 20);
        tracer.finish(sc_time(1, sc_core::SC_MS));
        bytes = tracer.bytes();
    }
    EXPECT_EQ(std::filesystem::file_size(path), bytes);
    const nlohmann::json trace = nlohmann::json::parse(read_text(path));
    EXPECT_EQ(events(trace, "X").size(), 40000u);
}

TEST(Tracer, AFileThatCannotBeCreatedIsAnInputErrorNamingIt) {
    const std::string path = temp_path("no_such_dir/trace.json");
    try {
        trace::Tracer tracer(path, trace::Level::Frame);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(path + ": cannot create the trace file"), std::string::npos) << e.what();
    }
}

TEST(TraceLanes, OverlappingSpansGoOnSeparateRowsThatNeverOverlap) {
    const std::string path = temp_path("lanes.json");
    trace::Tracer tracer(path, trace::Level::Transaction);
    trace::Lanes lanes(tracer, "ddr2", "harris");
    const trace::Track first = lanes.lane_for(sc_time(0, SC_NS), sc_time(10, SC_NS));
    const trace::Track second = lanes.lane_for(sc_time(5, SC_NS), sc_time(20, SC_NS));  // overlaps the first
    const trace::Track third = lanes.lane_for(sc_time(10, SC_NS), sc_time(12, SC_NS));  // first row is free again
    const trace::Track fourth = lanes.lane_for(sc_time(2, SC_NS), sc_time(3, SC_NS));   // earlier than both ends
    EXPECT_EQ(first.pid, second.pid);
    EXPECT_NE(first.tid, second.tid);
    EXPECT_EQ(third.tid, first.tid);
    EXPECT_NE(fourth.tid, first.tid);
    EXPECT_NE(fourth.tid, second.tid);
    tracer.finish(sc_time(1, SC_US));
    std::set<std::string> names;
    for (const auto& m : events(nlohmann::json::parse(read_text(path)), "M", "thread_name"))
        names.insert(m["args"]["name"]);
    EXPECT_EQ(names, (std::set<std::string>{"harris", "harris 2", "harris 3"}));
}

TEST(SimCtlTrace, MarksAreInstantsAndPhasesRunFromOneMarkToTheNext) {
    config::Registry reg;
    reg.add(SimCtl::config_spec());
    config::Settings settings(reg);
    RunControl run;
    SimCtl simctl("simctl", settings.section("simctl"), run);
    test::BusProbe probe;
    probe.socket.bind(simctl.socket);
    const std::string path = temp_path("phases.json");
    trace::Tracer tracer(path, trace::Level::Frame);
    simctl.set_tracer(&tracer);
    sc_core::sc_start(sc_time(1, SC_US));
    probe.write32(SimCtl::MARK, 3);  // phase 3 from 1 us
    sc_core::sc_start(sc_time(2, SC_US));
    probe.write32(SimCtl::MARK, 4);  // phase 3 ends at 3 us, phase 4 begins
    sc_core::sc_start(sc_time(1, SC_US));
    probe.write32(SimCtl::MARK, 0);  // phase 4 ends at 4 us, no phase
    sc_core::sc_start(sc_time(1, SC_US));
    probe.write32(SimCtl::MARK, 7);  // open at the end of the run: closed at 9 us
    tracer.finish(sc_time(9, SC_US));

    const nlohmann::json trace = nlohmann::json::parse(read_text(path));
    const auto marks = events(trace, "i", "MARK");
    ASSERT_EQ(marks.size(), 4u);
    EXPECT_EQ(marks[1]["ts"], 3);
    EXPECT_EQ(marks[1]["args"]["phase"], 4);
    const auto spans = events(trace, "X");
    ASSERT_EQ(spans.size(), 3u);
    EXPECT_EQ(spans[0]["name"], "phase 3");
    EXPECT_EQ(spans[0]["ts"], 1);
    EXPECT_EQ(spans[0]["dur"], 2);
    EXPECT_EQ(spans[1]["name"], "phase 4");
    EXPECT_EQ(spans[1]["dur"], 1);
    EXPECT_EQ(spans[2]["name"], "phase 7");
    EXPECT_EQ(spans[2]["ts"], 5);
    EXPECT_EQ(spans[2]["dur"], 4);
}

TEST(SimCtlTrace, PhaseWritesNameTheirSpansFromFirmwareMemory) {
    config::Registry reg;
    reg.add(SimCtl::config_spec());
    config::Settings settings(reg);
    RunControl run;
    SimCtl simctl("simctl_named", settings.section("simctl"), run);
    // Firmware memory: two names at 0x100 and 0x110, a name without a NUL at 0x200 (64 'x').
    std::vector<char> memory(0x300, 'x');
    const auto put = [&memory](std::size_t at, const std::string& text) {
        std::copy(text.begin(), text.end(), memory.begin() + static_cast<std::ptrdiff_t>(at));
        memory[at + text.size()] = '\0';
    };
    put(0x100, "harris left");
    put(0x110, "match");
    simctl.read_memory = [&memory](std::uint64_t address, void* out, std::size_t bytes) {
        if (address + bytes > memory.size()) return false;
        std::memcpy(out, memory.data() + address, bytes);
        return true;
    };
    test::BusProbe probe("probe_named");
    probe.socket.bind(simctl.socket);
    const std::string path = temp_path("named_phases.json");
    trace::Tracer tracer(path, trace::Level::Frame);
    simctl.set_tracer(&tracer);
    sc_core::sc_start(sc_time(1, SC_US));
    probe.write32(SimCtl::PHASE, 0x100);  // "harris left" from 1 us
    sc_core::sc_start(sc_time(2, SC_US));
    probe.write32(SimCtl::PHASE, 0x110);  // ends it at 3 us, "match" begins
    sc_core::sc_start(sc_time(1, SC_US));
    probe.write32(SimCtl::PHASE, 0);      // "match" ends at 4 us
    probe.write32(SimCtl::PHASE, 0x200);  // no NUL: named by its address
    sc_core::sc_start(sc_time(1, SC_US));
    probe.write32(SimCtl::PHASE, 0x1000);  // not memory: named by its address
    sc_core::sc_start(sc_time(1, SC_US));
    probe.write32(SimCtl::MARK, 2);  // numbered marks still work beside names
    sc_core::sc_start(sc_time(1, SC_US));

    const std::vector<SimCtl::Phase> phases = simctl.phases();  // the last one still open: ends now
    ASSERT_EQ(phases.size(), 5u);
    EXPECT_EQ(phases[0].name, "harris left");
    EXPECT_EQ(phases[0].start, sc_time(1, SC_US));
    EXPECT_EQ(phases[0].end, sc_time(3, SC_US));
    EXPECT_EQ(phases[1].name, "match");
    EXPECT_EQ(phases[1].end, sc_time(4, SC_US));
    EXPECT_EQ(phases[2].name, "phase @0x00000200");
    EXPECT_EQ(phases[3].name, "phase @0x00001000");
    EXPECT_EQ(phases[4].name, "phase 2");
    EXPECT_EQ(phases[4].end, sc_time(7, SC_US));
    const nlohmann::ordered_json m = simctl.metrics();
    ASSERT_EQ(m["phases"].size(), 5u);
    EXPECT_EQ(m["phases"][0]["name"], "harris left");
    EXPECT_EQ(m["phases"][0]["count"], 1);
    EXPECT_DOUBLE_EQ(m["phases"][0]["total_s"].get<double>(), 2e-6);

    tracer.finish(sc_time(7, SC_US));
    const nlohmann::json trace = nlohmann::json::parse(read_text(path));
    const auto spans = events(trace, "X");
    ASSERT_EQ(spans.size(), 5u);
    EXPECT_EQ(spans[0]["name"], "harris left");
    EXPECT_EQ(spans[0]["ts"], 1);
    EXPECT_EQ(spans[0]["dur"], 2);
    EXPECT_EQ(spans[1]["name"], "match");
    EXPECT_EQ(spans[4]["name"], "phase 2");
    EXPECT_EQ(spans[4]["dur"], 1);
    const auto named = events(trace, "i", "PHASE");
    ASSERT_EQ(named.size(), 5u);
    EXPECT_EQ(named[2]["args"]["name"], "");  // PHASE 0 only ends the phase
}
