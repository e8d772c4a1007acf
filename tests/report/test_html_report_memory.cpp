// The per-initiator DDR2 figures and the per-core activity of real runs (the report.* fixtures run
// robot-vp): report.json's figures against the same report's totals and run records, report.html's
// table and bars against report.json, the terminal lines, and the page in a headless Chromium.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/number_format.h"

#include "tests/report/report_test_support.h"
#include "vp/report/html_report.h"
#include "vp/report/memory_figures.h"

namespace {

using nlohmann::ordered_json;
using namespace rvp::report_test;
namespace fs = std::filesystem;

const fs::path kRuns = RVP_REPORT_RUNS;

ordered_json run_report(const std::string& run) {
    const fs::path json = kRuns / run / "report.json";
    if (!fs::exists(json)) ADD_FAILURE() << json << " is missing: the report." << run << " fixture did not run";
    return read_json(json);
}

// The text of the <section id="ID"> of a page.
std::string section(const std::string& page, const std::string& id) {
    const std::size_t start = page.find("<section id=\"" + id + "\">");
    if (start == std::string::npos) return "";
    return page.substr(start, page.find("</section>", start) - start);
}

class MemoryFigures : public ::testing::TestWithParam<const char*> {};

TEST_P(MemoryFigures, InitiatorBytesSumToTheControllersTotals) {
    const ordered_json report = run_report(GetParam());
    const ordered_json& ddr2 = report["metrics"]["ddr2"];
    std::uint64_t bytes = 0, reads = 0, writes = 0, streams = 0;
    for (const auto& [name, f] : ddr2["initiators"].items()) {
        bytes += f["read_bytes"].get<std::uint64_t>() + f["written_bytes"].get<std::uint64_t>();
        reads += f["read"]["requests"].get<std::uint64_t>();
        writes += f["write"]["requests"].get<std::uint64_t>();
        for (const char* command : {"read", "write"}) {
            const auto& d = f[command];
            if (d["requests"] == 0) continue;
            ++streams;
            const auto& l = d["latency_ns"];
            // Ordered as a distribution is; the histogram's percentiles lie in [min, max].
            EXPECT_LE(l["min"].get<double>(), l["p50"].get<double>()) << name << " " << command;
            EXPECT_LE(l["p50"].get<double>(), l["p95"].get<double>()) << name << " " << command;
            EXPECT_LE(l["p95"].get<double>(), l["p99"].get<double>()) << name << " " << command;
            EXPECT_LE(l["p99"].get<double>(), l["max"].get<double>()) << name << " " << command;
            EXPECT_LE(l["min"].get<double>(), l["mean"].get<double>()) << name << " " << command;
            EXPECT_LE(l["mean"].get<double>(), l["max"].get<double>()) << name << " " << command;
            double parts = 0;
            for (const auto& [part, ns] : d["mean_wait_ns"].items()) parts += ns.get<double>();
            EXPECT_NEAR(parts, l["mean"].get<double>(), 1e-6) << name << " " << command;  // fp sums of ps
        }
    }
    EXPECT_EQ(bytes, ddr2["bytes"].get<std::uint64_t>());
    EXPECT_EQ(reads, ddr2["reads"].get<std::uint64_t>());
    EXPECT_EQ(writes, ddr2["writes"].get<std::uint64_t>());
    // Both cameras write; the Harris core reads its frames.
    EXPECT_GT(ddr2["initiators"]["cam_rx_left"]["written_bytes"].get<std::uint64_t>(), 0u);
    EXPECT_GT(ddr2["initiators"]["cam_rx_right"]["written_bytes"].get<std::uint64_t>(), 0u);
    EXPECT_GT(ddr2["initiators"]["harris"]["read_bytes"].get<std::uint64_t>(), 0u);
    EXPECT_GE(streams, 3u);
}

TEST_P(MemoryFigures, CoreActivityTilesTheRunAndMatchesTheRunRecords) {
    const ordered_json report = run_report(GetParam());
    const ordered_json& metrics = report["metrics"];
    const double run_s = metrics["run"]["simulated_time_s"].get<double>();
    // The shares are of a run whose length is the report's; sums of seconds agree to 1 ps.
    constexpr double kPs = 1e-12;
    for (const char* core : {"harris", "ekf"}) {
        const ordered_json& a = metrics[core]["activity"];
        EXPECT_NEAR(a["run_s"].get<double>(), run_s, kPs) << core;
        double stalled = 0;
        for (const auto& [reason, s] : a["stalled"].items()) stalled += s.get<double>();
        EXPECT_NEAR(stalled, a["stalled_s"].get<double>(), kPs) << core;
        EXPECT_NEAR(a["busy_s"].get<double>() + stalled + a["idle_s"].get<double>(), run_s, 10 * kPs) << core;
        EXPECT_NEAR(a["busy_share"].get<double>() + a["stalled_share"].get<double>() + a["idle_share"].get<double>(),
                    1.0, 1e-9)
            << core;
    }
    // Harris: busy and stalled together are its runs, START to done.
    double runs = 0;
    for (const auto& r : metrics["harris"]["run_records"])
        runs += r["done_s"].get<double>() - r["start_s"].get<double>();
    const ordered_json& h = metrics["harris"]["activity"];
    ASSERT_GT(runs, 0);
    EXPECT_NEAR(h["busy_s"].get<double>() + h["stalled_s"].get<double>(), runs, 1e-9);
    // EKF: busy and stalled together are its operations' time.
    double operations = 0;
    for (const auto& [op, f] : metrics["ekf"]["per_op"].items()) operations += f["time_s"].get<double>();
    const ordered_json& e = metrics["ekf"]["activity"];
    EXPECT_NEAR(e["busy_s"].get<double>() + e["stalled_s"].get<double>(), operations, 1e-9);
}

TEST_P(MemoryFigures, PageShowsTheTableAndBarsOfTheReport) {
    const ordered_json report = run_report(GetParam());
    const ordered_json& metrics = report["metrics"];
    const std::string page = rvp::render_html_report(report, "");
    const std::string memory = section(page, "memory");
    ASSERT_FALSE(memory.empty());
    // One table row per initiator and command with traffic, one bar per initiator.
    std::size_t streams = 0;
    std::vector<std::string> totals;
    for (const auto& [name, f] : metrics["ddr2"]["initiators"].items()) {
        for (const char* command : {"read", "write"})
            if (f[command]["requests"] != 0) {
                ++streams;
                EXPECT_NE(memory.find("<tr><td>" + name + "</td><td>" + command + "</td>"), std::string::npos)
                    << name << " " << command;
            }
        totals.push_back(rvp::format_si(
            (f["read"]["bandwidth_MBps"].get<double>() + f["write"]["bandwidth_MBps"].get<double>()) * 1e6, "B/s"));
    }
    EXPECT_EQ(count(memory, "<tr><td>"), streams);
    const std::string bars = figure(memory, "ddr2-initiator-bandwidth");
    EXPECT_EQ(texts(bars, "total"), totals);
    EXPECT_EQ(texts(bars, "rowlabel").size(), metrics["ddr2"]["initiators"].size());
    // Engineering notation throughout: no exponent in the new sections.
    const std::string cores = section(page, "cores");
    ASSERT_FALSE(cores.empty());
    EXPECT_EQ(memory.find("e+"), std::string::npos);
    EXPECT_EQ(memory.find("e-0"), std::string::npos);
    EXPECT_EQ(cores.find("e-0"), std::string::npos);
    EXPECT_NE(cores.find("<tr><td>harris</td>"), std::string::npos);
    EXPECT_NE(cores.find("<tr><td>ekf</td>"), std::string::npos);
    EXPECT_NE(figure(cores, "core-activity"), "");
    // The terminal: a line per stream with traffic, and the Harris core's activity.
    const std::string text = rvp::report::memory_figures_text(metrics);
    EXPECT_NE(text.find("  cam_rx_left   write"), std::string::npos) << text;
    EXPECT_NE(text.find("harris activity: busy "), std::string::npos) << text;
}

TEST_P(MemoryFigures, BrowserRendersTheNewSections) {
    const auto browser = chromium();
    if (!browser)
        GTEST_SKIP() << "chromium is not installed (Debian package chromium): the headless-browser check is skipped";
    const ordered_json report = run_report(GetParam());
    const fs::path dir = kRuns / (std::string(GetParam()) + "_memory_browser");
    fs::create_directories(dir);
    std::ofstream(dir / "report.html") << rvp::render_html_report(report, "");
    const BrowserLoad load = load_in_browser(*browser, dir / "report.html", dir);
    ASSERT_EQ(load.exit_status, 0) << "chromium failed; see " << (dir / "browser.log");
    for (const auto& line : load.console) ADD_FAILURE() << "console: " << line;
    EXPECT_NE(load.dom.find("<table class=\"records\" id=\"ddr2-initiators\">"), std::string::npos);
    EXPECT_NE(load.dom.find("id=\"ddr2-initiator-bandwidth\""), std::string::npos);
    EXPECT_NE(load.dom.find("<table class=\"records\" id=\"core-activity-table\">"), std::string::npos);
    EXPECT_EQ(section(load.dom, "memory").find("e+"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Runs, MemoryFigures, ::testing::Values("corner_budget_ideal", "door_approach_tlm"),
                         [](const ::testing::TestParamInfo<const char*>& info) { return std::string(info.param); });

}  // namespace
