// report.html of real runs (the report.* fixtures run robot-vp): the sections the report has, the
// charts against the report's numbers, and a headless Chromium loading each page without console errors.
#include <cstdio>
#include <filesystem>
#include <string>

#include <fmt/core.h>
#include <gtest/gtest.h>

#include "tests/report/report_test_support.h"
#include "core/number_format.h"
#include "vp/report/html_report.h"
#include "vp/report/replay_html_report.h"

namespace {

using nlohmann::ordered_json;
using namespace rvp::report_test;
namespace fs = std::filesystem;

const fs::path kRuns = RVP_REPORT_RUNS;

// Renders the run's report.json into report.html beside it, as robot-vp does, and returns the page.
std::string render_run(const std::string& run, ordered_json& report) {
    const fs::path json = kRuns / run / "report.json";
    if (!fs::exists(json)) ADD_FAILURE() << json << " is missing: the report." << run << " fixture did not run";
    report = read_json(json);
    rvp::write_html_report((kRuns / run / "report.html").string(), report);
    return read_text(kRuns / run / "report.html");
}

// Seconds as the chart labels them (core/number_format.h), to compare a bar with the report.
std::string chart_seconds(double s) { return rvp::format_seconds(s); }

// The replay's report.html as replay wrote it, re-rendered from its report.json beside it.
std::string render_replay(ordered_json& report) {
    const fs::path json = kRuns / "door_replay" / "report.json";
    if (!fs::exists(json)) ADD_FAILURE() << json << " is missing: the report.replay_door_replay fixture did not run";
    report = read_json(json);
    rvp::write_replay_html_report((kRuns / "door_replay" / "report.html").string(), report);
    return read_text(kRuns / "door_replay" / "report.html");
}

void expect_sections(const std::string& page, std::initializer_list<const char*> ids) {
    for (const char* id : ids)
        EXPECT_NE(page.find(std::string("<section id=\"") + id + "\">"), std::string::npos) << id;
}

TEST(HtmlReportRuns, CornerBudgetShowsItsBreakdownPerFrame) {
    ordered_json report;
    const std::string page = render_run("corner_budget_ideal", report);
    expect_sections(page, {"scenario", "expectations", "corner-latency", "ddr2", "cpu", "files", "config", "metrics"});
    const ordered_json& frames = report["metrics"]["corner_latency"]["frames"];
    ASSERT_GT(frames.size(), 0u);
    const std::string chart = figure(page, "corner-latency-chart");
    const auto labels = texts(chart, "rowlabel");
    const auto totals = texts(chart, "total");
    ASSERT_EQ(labels.size(), frames.size());
    ASSERT_EQ(totals.size(), frames.size());
    // Each bar's length is the sum of its stages, which equals the frame's total in the report.
    for (std::size_t i = 0; i < frames.size(); ++i)
        EXPECT_EQ(totals[i], chart_seconds(frames[i]["total_s"].get<double>())) << "frame row " << i;
    EXPECT_EQ(segment_widths(chart, "readout").size(), frames.size());
    EXPECT_EQ(segment_widths(chart, "stage1").size(), frames.size());
    std::size_t passes = 0;
    for (const auto& e : report["expectations"]) passes += e["verdict"] == "pass";
    EXPECT_EQ(count(page, "<tr class=\"pass\">"), passes);
    for (const auto& [model, keys] : report["config"].items())
        EXPECT_NE(page.find("<h3>" + model + "</h3>"), std::string::npos) << model;
    EXPECT_NE(page.find("id=\"cpu-share\""), std::string::npos);
    EXPECT_NE(page.find("<a href=\"report.json\">"), std::string::npos);
}

TEST(HtmlReportRuns, DoorApproachShowsTimelineTopViewAndDdr2Rows) {
    ordered_json report;
    const std::string page = render_run("door_approach_tlm", report);
    expect_sections(page, {"scenario", "expectations", "corner-latency", "slam", "ddr2", "cpu", "config"});
    const ordered_json& timeline = report["metrics"]["slam"]["timeline"];
    ASSERT_GT(timeline.size(), 0u);
    const std::string chart = figure(page, "slam-timeline");
    const auto totals = texts(chart, "total");
    ASSERT_EQ(totals.size(), timeline.size());
    for (std::size_t i = 0; i < timeline.size(); ++i)
        EXPECT_EQ(totals[i], chart_seconds(timeline[i]["total_s"].get<double>())) << "keyframe " << i;
    EXPECT_EQ(segment_widths(chart, "update").size(), timeline.size());
    // The top view is embedded (base64 of the PNG signature starts iVBORw0KGgo), and linked as a file.
    EXPECT_NE(page.find("src=\"data:image/png;base64,iVBORw0KGgo"), std::string::npos);
    EXPECT_NE(page.find("<a href=\"top_view.png\">"), std::string::npos);
    // The timed DDR2 model counts row outcomes.
    EXPECT_NE(page.find("id=\"ddr2-rows\""), std::string::npos);
    EXPECT_NE(page.find("row hits"), std::string::npos);
}

TEST(HtmlReportRuns, ReplayShowsEveryFrameItsOverlaysAndErrors) {
    ordered_json report;
    const std::string page = render_replay(report);
    expect_sections(page, {"summary", "expectations", "frames", "overlays"});
    const ordered_json& frames = report["frames"];
    ASSERT_GT(frames.size(), 0u);
    const std::size_t table = page.find("id=\"replay-frames\"");
    ASSERT_NE(table, std::string::npos);
    EXPECT_EQ(count(page.substr(table, page.find("</table>", table) - table), "<tr>"), frames.size() + 1);
    // Each row's counts are the report's, frame numbers from 0.
    for (const ordered_json& f : frames)
        EXPECT_NE(page.find("<tr><td class=\"num\">" + std::to_string(f["frame"].get<int>()) +
                            "</td><td class=\"num\">" + std::to_string(f["corners_left"].get<int>()) + "</td>"),
                  std::string::npos)
            << "frame " << f["frame"];
    // A rendered world has ground truth: the pose and designed corner errors are shown.
    EXPECT_NE(page.find("<th>pose error</th>"), std::string::npos);
    EXPECT_NE(page.find("final pose error"), std::string::npos);
    EXPECT_NE(page.find("src=\"data:image/png;base64,iVBORw0KGgo"), std::string::npos);
    EXPECT_NE(page.find("<a href=\"frames/frame_0000.png\">0</a>"), std::string::npos);
}

class HtmlReportInBrowser : public ::testing::TestWithParam<const char*> {};

TEST_P(HtmlReportInBrowser, LoadsWithoutConsoleErrors) {
    const auto browser = chromium();
    if (!browser)
        GTEST_SKIP() << "chromium is not installed (Debian package chromium): the headless-browser check is skipped";
    ordered_json report;
    const std::string run = GetParam();
    render_run(run, report);
    const BrowserLoad load = load_in_browser(*browser, kRuns / run / "report.html", kRuns / (run + "_browser"));
    ASSERT_EQ(load.exit_status, 0) << "chromium failed; see " << (kRuns / (run + "_browser") / "browser.log");
    for (const auto& line : load.console) ADD_FAILURE() << "console: " << line;
    // The DOM the browser built has the sections and the charts, and its text no exponents.
    for (const char* id : {"scenario", "expectations", "corner-latency", "ddr2", "cpu", "config"})
        EXPECT_NE(load.dom.find(std::string("<section id=\"") + id + "\">"), std::string::npos) << id;
    EXPECT_NE(load.dom.find("<svg class=\"bars\""), std::string::npos);
    EXPECT_EQ(exponent_numbers(rendered_text(load.dom)), std::vector<std::string>{});
    EXPECT_NE(load.dom.find("id=\"cpu-cpi\""), std::string::npos);
}

TEST(ReplayReportInBrowser, LoadsWithoutConsoleErrorsAndShowsNoExponents) {
    const auto browser = chromium();
    if (!browser)
        GTEST_SKIP() << "chromium is not installed (Debian package chromium): the headless-browser check is skipped";
    ordered_json report;
    render_replay(report);
    const BrowserLoad load =
        load_in_browser(*browser, kRuns / "door_replay" / "report.html", kRuns / "door_replay_browser");
    ASSERT_EQ(load.exit_status, 0) << "chromium failed; see " << (kRuns / "door_replay_browser" / "browser.log");
    for (const auto& line : load.console) ADD_FAILURE() << "console: " << line;
    for (const char* id : {"summary", "expectations", "frames", "overlays"})
        EXPECT_NE(load.dom.find(std::string("<section id=\"") + id + "\">"), std::string::npos) << id;
    EXPECT_NE(load.dom.find("id=\"replay-counts\""), std::string::npos);
    EXPECT_EQ(exponent_numbers(rendered_text(load.dom)), std::vector<std::string>{});
}

INSTANTIATE_TEST_SUITE_P(Runs, HtmlReportInBrowser, ::testing::Values("corner_budget_ideal", "door_approach_tlm"),
                         [](const ::testing::TestParamInfo<const char*>& info) { return std::string(info.param); });

// The check above can fail: a page that loads a file (blocked by the report's policy) and one that
// throws in a script are both caught.
TEST(HtmlReportBrowserCheck, CatchesBlockedLoadsAndScriptErrors) {
    const auto browser = chromium();
    if (!browser)
        GTEST_SKIP() << "chromium is not installed (Debian package chromium): the headless-browser check is skipped";
    const fs::path dir = kRuns / "browser_check";
    fs::create_directories(dir);
    std::string page = rvp::render_html_report(ordered_json{{"scenario", {{"name", "x"}}}}, "");
    page.replace(page.find("</main>"), 0, "<img src=\"missing.png\" alt=\"\">");
    std::ofstream(dir / "external.html") << page;
    std::ofstream(dir / "throws.html")
        << "<!DOCTYPE html><html><body><script>throw new Error('bad');</script></body></html>";
    EXPECT_FALSE(load_in_browser(*browser, dir / "external.html", dir / "external").console.empty());
    EXPECT_FALSE(load_in_browser(*browser, dir / "throws.html", dir / "throws").console.empty());
}

}  // namespace
