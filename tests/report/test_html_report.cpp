// report.html from made-up reports: escaping, chart geometry, missing parts, write errors.
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "core/output_file.h"
#include "tests/report/report_test_support.h"
#include "vp/report/html_report.h"
#include "vp/report/replay_html_report.h"

namespace {

using nlohmann::ordered_json;
using namespace rvp::report_test;
namespace fs = std::filesystem;

ordered_json two_frame_report() {
    ordered_json r;
    r["scenario"] = {{"name", "two_frames"}, {"file", "made_up.yaml"}, {"description", "two frames"}, {"seed", 7}};
    r["config"] = {{"harris", {{"model", "tlm"}, {"threshold", "5000"}}}, {"plic", ordered_json::object()}};
    ordered_json frames = ordered_json::array();
    frames.push_back({{"camera", "cam_left"},
                      {"frame", 1},
                      {"readout_s", 0.030},
                      {"stage1_s", 0.001},
                      {"stage2_s", 0.0},
                      {"core_s", 0.001},
                      {"total_s", 0.031},
                      {"corners", 10}});
    frames.push_back({{"camera", "cam_right"},
                      {"frame", 1},
                      {"readout_s", 0.030},
                      {"stage1_s", 0.002},
                      {"stage2_s", 0.0},
                      {"core_s", 0.002},
                      {"total_s", 0.032},
                      {"corners", 12}});
    r["metrics"]["cpu"] = {{"instructions", 100}, {"wfi_time_s", 0.75}};
    r["metrics"]["corner_latency"] = {{"frames_captured", 2}, {"frames_reported", 2}, {"frames", frames}};
    r["metrics"]["run"] = {{"stop", "firmware_exit"}, {"exit_code", 0}, {"simulated_time_s", 1.0}};
    r["expectations"] = ordered_json::array(
        {{{"expectation", "cpu.instructions equals 100"},
          {"where", "made_up.yaml:3:5"},
          {"value", 100},
          {"verdict", "pass"}},
         {{"expectation", "cpu.traps equals 1"}, {"where", "made_up.yaml:4:5"}, {"value", 0}, {"verdict", "fail"}}});
    r["verdict"] = "fail";
    return r;
}

TEST(HtmlReport, EscapesTheFiveSpecialCharacters) {
    EXPECT_EQ(rvp::html_escape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
    EXPECT_EQ(rvp::html_escape("plain text 123"), "plain text 123");
}

TEST(HtmlReport, Base64MatchesRfc4648Vectors) {
    EXPECT_EQ(rvp::base64_encode(""), "");
    EXPECT_EQ(rvp::base64_encode("f"), "Zg==");
    EXPECT_EQ(rvp::base64_encode("fo"), "Zm8=");
    EXPECT_EQ(rvp::base64_encode("foo"), "Zm9v");
    EXPECT_EQ(rvp::base64_encode("foob"), "Zm9vYg==");
    EXPECT_EQ(rvp::base64_encode("fooba"), "Zm9vYmE=");
    EXPECT_EQ(rvp::base64_encode("foobar"), "Zm9vYmFy");
    EXPECT_EQ(rvp::base64_encode(std::string("\xff\x00\x80", 3)), "/wCA");
}

TEST(HtmlReport, EveryStringFromTheReportIsEscaped) {
    ordered_json r = two_frame_report();
    r["scenario"]["name"] = "<script>alert(1)</script>";
    r["scenario"]["description"] = "Tom & Jerry's \"door\"";
    r["config"]["harris"]["model"] = "\"><img src=x onerror=alert(2)>";
    r["expectations"][0]["expectation"] = "<b>bold</b>";
    r["metrics"]["corner_latency"]["frames"][0]["camera"] = "<i>cam</i>";
    r["metrics"]["uart"] = {{"tx_text", "</table><script>x</script>"}};
    const std::string page = rvp::render_html_report(r, "");
    EXPECT_EQ(page.find("<script"), std::string::npos);
    EXPECT_EQ(page.find("<img src=x"), std::string::npos);
    EXPECT_EQ(page.find("<b>bold"), std::string::npos);
    EXPECT_EQ(page.find("<i>cam"), std::string::npos);
    EXPECT_NE(page.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
    EXPECT_NE(page.find("Tom &amp; Jerry&#39;s &quot;door&quot;"), std::string::npos);
    EXPECT_NE(page.find("&lt;/table&gt;&lt;script&gt;x&lt;/script&gt;"), std::string::npos);
}

TEST(HtmlReport, StackedBarsAreProportionalToTheStages) {
    const std::string page = rvp::render_html_report(two_frame_report(), "");
    const std::string chart = figure(page, "corner-latency-chart");
    ASSERT_FALSE(chart.empty());
    const auto readout = segment_widths(chart, "readout");
    const auto stage1 = segment_widths(chart, "stage1");
    ASSERT_EQ(readout.size(), 2u);
    ASSERT_EQ(stage1.size(), 2u);
    EXPECT_NEAR(readout[0] / stage1[0], 30.0, 0.01);
    EXPECT_NEAR(stage1[1] / stage1[0], 2.0, 0.001);
    // A stage zero in every frame is not drawn but named.
    EXPECT_TRUE(segment_widths(chart, "stage2").empty());
    EXPECT_NE(chart.find("Zero in every row (not drawn): stage2."), std::string::npos);
    EXPECT_EQ(texts(chart, "rowlabel"), (std::vector<std::string>{"left frame 1", "right frame 1"}));
    EXPECT_EQ(texts(chart, "total"), (std::vector<std::string>{"31.0 ms", "32.0 ms"}));
    // The second chart leaves the sensor readout out.
    const std::string later = figure(page, "corner-latency-after-readout");
    EXPECT_TRUE(segment_widths(later, "readout").empty());
    EXPECT_EQ(segment_widths(later, "stage1").size(), 2u);
}

TEST(HtmlReport, ShowsVerdictsAndCpuShare) {
    const std::string page = rvp::render_html_report(two_frame_report(), "");
    EXPECT_NE(page.find("<span class=\"verdict fail\" id=\"verdict\">fail</span>"), std::string::npos);
    EXPECT_NE(page.find("<p>1 of 2 hold.</p>"), std::string::npos);
    EXPECT_EQ(count(page, "<tr class=\"pass\">"), 1u);
    EXPECT_EQ(count(page, "<tr class=\"fail\">"), 1u);
    EXPECT_NE(page.find("busy 25.0 %"), std::string::npos);
    EXPECT_NE(page.find("WFI 75.0 %"), std::string::npos);
    // A model without keys still appears in the configuration.
    EXPECT_NE(page.find("<h3>plic</h3>\n<p class=\"note\">(no keys)</p>"), std::string::npos);
}

TEST(HtmlReport, SlamTimelineStacksItsSixStages) {
    ordered_json r = two_frame_report();
    ordered_json timeline = ordered_json::array();
    for (int k = 0; k < 3; ++k)
        timeline.push_back({{"keyframe", k},
                            {"camera_frame", 2 + 3 * k},
                            {"vsync_s", 0.1 * k},
                            {"capture_s", 0.03},
                            {"harris_s", 0.01},
                            {"match_s", 0.004},
                            {"triangulate_s", 0.002},
                            {"predict_s", 0.0001},
                            {"update_s", 0.02 + 0.01 * k},
                            {"total_s", 0.0661 + 0.01 * k}});
    r["metrics"]["slam"] = {{"status", "finished"}, {"timeline", timeline}, {"plot", "/nonexistent/top_view.png"}};
    const std::string page = rvp::render_html_report(r, "");
    const std::string chart = figure(page, "slam-timeline");
    ASSERT_FALSE(chart.empty());
    for (const char* stage : {"capture", "harris", "match", "triangulate", "predict", "update"})
        EXPECT_EQ(segment_widths(chart, stage).size(), 3u) << stage;
    // vsync_s is a moment, not a stage.
    EXPECT_TRUE(segment_widths(chart, "vsync").empty());
    EXPECT_EQ(texts(chart, "total"), (std::vector<std::string>{"66.1 ms", "76.1 ms", "86.1 ms"}));
    EXPECT_NE(page.find("Top view /nonexistent/top_view.png is not readable as a PNG."), std::string::npos);
}

TEST(HtmlReport, SlamKeyframesListTheFirmwaresNamedPhases) {
    ordered_json r = two_frame_report();
    ordered_json timeline = ordered_json::array();
    for (int k = 0; k < 2; ++k)
        timeline.push_back({{"keyframe", k},
                            {"capture_s", 0.03},
                            {"total_s", 0.05},
                            {"phases", {{"capture", 0.03}, {"harris left", 0.0066}, {"ekf update", 0.02 + 0.01 * k}}}});
    r["metrics"]["slam"] = {{"status", "finished"}, {"timeline", timeline}};
    const std::string page = rvp::render_html_report(r, "");
    const std::size_t table = page.find("<table class=\"records\" id=\"slam-phases\">");
    ASSERT_NE(table, std::string::npos);
    const std::string rows = page.substr(table, page.find("</table>", table) - table);
    EXPECT_NE(rows.find("<th>keyframe</th><th>capture</th><th>harris left</th><th>ekf update</th>"), std::string::npos);
    EXPECT_NE(rows.find("<td class=\"num\">1</td><td class=\"num\">30.0 ms</td><td class=\"num\">6.60 ms</td>"
                        "<td class=\"num\">30.0 ms</td>"),
              std::string::npos)
        << rows;
    // Without named phases (a firmware that only marks numbers) there is no such table.
    for (auto& k : timeline) k = {{"keyframe", k["keyframe"]}, {"capture_s", 0.03}, {"total_s", 0.05}};
    r["metrics"]["slam"]["timeline"] = timeline;
    EXPECT_EQ(rvp::render_html_report(r, "").find("id=\"slam-phases\""), std::string::npos);
}

TEST(HtmlReport, MissingOrOddlyTypedPartsLeaveSectionsOut) {
    const std::string empty = rvp::render_html_report(ordered_json::object(), "");
    EXPECT_EQ(empty.rfind("<!DOCTYPE html>", 0), 0u);
    EXPECT_EQ(empty.find("id=\"corner-latency\""), std::string::npos);
    EXPECT_NE(empty.find("The scenario states no expectations."), std::string::npos);
    ordered_json odd;
    odd["scenario"] = "not an object";
    odd["metrics"] = {{"cpu", "busy"}, {"ddr2", 3}, {"corner_latency", {{"frames", "none"}}}, {"slam", {1, 2}}};
    odd["expectations"] = {{{"verdict", 1}}};
    odd["config"] = {{"cpu", 5}};
    EXPECT_NO_THROW(rvp::render_html_report(odd, ""));
    EXPECT_NO_THROW(rvp::render_html_report(ordered_json::array({1, 2}), ""));
}

TEST(HtmlReport, PageIsSelfContainedAndDeterministic) {
    const std::string page = rvp::render_html_report(two_frame_report(), "");
    EXPECT_EQ(page, rvp::render_html_report(two_frame_report(), ""));
    EXPECT_NE(page.find("Content-Security-Policy"), std::string::npos);
    EXPECT_EQ(page.find("<link"), std::string::npos);
    EXPECT_EQ(page.find("http://"), std::string::npos);
    EXPECT_EQ(page.find("https://"), std::string::npos);
    EXPECT_EQ(page.find("url("), std::string::npos);
}

TEST(HtmlReport, UnwritablePathIsAnOutputErrorNamingIt) {
    const std::string path = "/nonexistent-folder-for-rvp-test/report.html";
    try {
        rvp::write_html_report(path, two_frame_report());
        FAIL() << "writing into a missing folder succeeded";
    } catch (const rvp::OutputError& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
}

TEST(HtmlReport, WritesTheFileAndLinksItsNeighbours) {
    const fs::path dir = fs::path(RVP_BINARY_DIR) / "tests" / "report" / "links";
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const char* name : {"trace.json", "harris 0..2.fst", "left_0.png", "notes.bin"})
        std::ofstream(dir / name) << "x";
    rvp::write_html_report((dir / "report.html").string(), two_frame_report());
    const std::string page = read_text(dir / "report.html");
    EXPECT_NE(page.find("<a href=\"trace.json\">trace.json</a></td><td>trace (open in ui.perfetto.dev"),
              std::string::npos);
    EXPECT_NE(page.find("<a href=\"harris%200..2.fst\">harris 0..2.fst</a></td><td>waveform (GTKWave)"),
              std::string::npos);
    EXPECT_NE(page.find("<a href=\"left_0.png\">"), std::string::npos);
    // Unknown kinds and the page itself are not listed.
    EXPECT_EQ(page.find("notes.bin"), std::string::npos);
    EXPECT_EQ(page.find("href=\"report.html\""), std::string::npos);
}

// Figures read in engineering notation with units, and the page's text has no exponent anywhere.
TEST(HtmlReport, NumbersReadInEngineeringNotation) {
    ordered_json r = two_frame_report();
    r["metrics"]["cpu"] = {{"instructions", 52992410}, {"cycles", 742752013},     {"cpi", 14.016196149599537},
                           {"busy_cpi", 2.152419},     {"wfi_cycles", 628689723}, {"wfi_time_s", 0.75}};
    r["metrics"]["ddr2"] = {{"bytes_read", 272400896}, {"mean_read_ns", 90.99049758285655}};
    r["metrics"]["dvi_out"] = {{"frame_rate_hz", 59.94047619047619}, {"odd_figure", 9.92299e+06}};
    r["metrics"]["slam"] = {{"status", "finished"},
                            {"final_heading_error_deg", 5.129862178733586e-09},
                            {"predict_s", 5.12986e-09},
                            {"final_pose_error_mm", 0.04607106435710751}};
    const std::string page = rvp::render_html_report(r, "");
    const std::string text = rendered_text(page);
    EXPECT_EQ(exponent_numbers(text), std::vector<std::string>{});
    for (const char* shown : {"743 M", "53.0 M", "14.0", "272 MB", "91.0 ns", "59.9 Hz", "9.92 M", "5.13 ns",
                              "46.1 \u00b5m", "0.000\u00b0"})
        EXPECT_NE(text.find(shown), std::string::npos) << shown;
    EXPECT_NE(page.find("<p id=\"cpu-cpi\">Cycles per instruction: 2.15 busy (cycles outside WFI), 14.0 over the "
                        "whole run.</p>"),
              std::string::npos);
}

// Configuration values are the strings the keys print; one with an exponent shows in plain decimals,
// digit for digit, and other text stays as it is.
TEST(HtmlReport, ConfigurationValuesWithExponentsReadAsDecimals) {
    ordered_json r = two_frame_report();
    r["config"]["ekf"] = {{"k3", "5e-07"}, {"big", "1e+06"}, {"upper", "2.5E-3"},  {"negative", "-1.25e2"},
                          {"word", "5e"},  {"name", "edge"}, {"hex", "0x8054e000"}};
    const std::string page = rvp::render_html_report(r, "");
    for (const char* row :
         {"<th>k3</th><td>0.0000005</td>", "<th>big</th><td>1000000</td>", "<th>upper</th><td>0.0025</td>",
          "<th>negative</th><td>-125</td>", "<th>word</th><td>5e</td>", "<th>name</th><td>edge</td>",
          "<th>hex</th><td>0x8054e000</td>"})
        EXPECT_NE(page.find(row), std::string::npos) << row;
    EXPECT_EQ(exponent_numbers(rendered_text(page)), std::vector<std::string>{});
}

TEST(HtmlReport, FrameLabelsNameTheCaptureTheFirmwareCounts) {
    ordered_json r = two_frame_report();
    r["metrics"]["corner_latency"]["frames"][0]["capture"] = 0;
    r["metrics"]["corner_latency"]["frames"][1]["capture"] = 0;
    const std::string chart = figure(rvp::render_html_report(r, ""), "corner-latency-chart");
    EXPECT_EQ(texts(chart, "rowlabel"),
              (std::vector<std::string>{"left frame 1, capture 0", "right frame 1, capture 0"}));
}

ordered_json replay_report(bool truth) {
    ordered_json frames = ordered_json::array();
    for (int k = 0; k < 3; ++k) {
        ordered_json f = {{"frame", k},
                          {"overlay", nullptr},
                          {"corners_left", 26 - k},
                          {"corners_right", 26},
                          {"matched", 25 - k},
                          {"triangulated", 24 - k},
                          {"dropped_before_triangulation", 1},
                          {"landmarks", 24 + k},
                          {"matches", ordered_json::array({{{"disparity", 40.0}, {"probability", 0.5}},
                                                           {{"disparity", 50.0}, {"probability", 0.7}}})}};
        if (truth) {
            f["pose_error_mm"] = 1.5e-5 * k;
            f["designed_corners"] =
                ordered_json::array({{{"corner", "a"}, {"error_mm", 8.0}}, {{"corner", "b"}, {"error_mm", 12.0}}});
        }
        frames.push_back(f);
    }
    ordered_json replay = {{"frames", 3},
                           {"corners_left", {{"min", 24.0}, {"mean", 25.0}, {"max", 26.0}}},
                           {"matched", {{"min", 23.0}, {"mean", 24.0}, {"max", 25.0}}},
                           {"landmarks", 26}};
    if (truth) replay["pose_error_mm"] = {{"min", 0.0}, {"mean", 1.5e-5}, {"max", 3e-5}};
    return {{"source", {{"name", truth ? "door_replay" : "chessboards"}, {"path", "x"}}},
            {"metrics", {{"replay", replay}}},
            {"warnings", ordered_json::array()},
            {"frames", frames},
            {"expectations", ordered_json::array()},
            {"verdict", "pass"}};
}

TEST(ReplayHtmlReport, ShowsPerFrameCountsAndErrorsAgainstTruth) {
    const std::string page = rvp::render_replay_html_report(replay_report(true), "");
    for (const char* id : {"summary", "expectations", "frames"})
        EXPECT_NE(page.find(std::string("<section id=\"") + id + "\">"), std::string::npos) << id;
    EXPECT_NE(page.find("None asked for"), std::string::npos);
    EXPECT_EQ(page.find(" of 0 hold"), std::string::npos);
    EXPECT_NE(page.find("id=\"replay-counts\""), std::string::npos);
    // One row per frame plus the heading; the errors' columns because the source has ground truth.
    const std::size_t table = page.find("id=\"replay-frames\"");
    ASSERT_NE(table, std::string::npos);
    EXPECT_EQ(count(page.substr(table, page.find("</table>", table) - table), "<tr>"), 4u);
    EXPECT_NE(page.find("<th>pose error</th>"), std::string::npos);
    const std::string text = rendered_text(page);
    EXPECT_EQ(exponent_numbers(text), std::vector<std::string>{});
    EXPECT_NE(text.find("30.0 nm"), std::string::npos);  // the largest pose error, 3e-5 mm
    EXPECT_NE(text.find("10.0 mm"), std::string::npos);  // the designed corners' mean error
    EXPECT_NE(text.find("24 / 25 / 26"), std::string::npos);
    EXPECT_NE(page.find("Content-Security-Policy"), std::string::npos);
    EXPECT_EQ(page.find("<script"), std::string::npos);
}

TEST(ReplayHtmlReport, ADirectorySourceSaysItHasNoGroundTruth) {
    const std::string page = rvp::render_replay_html_report(replay_report(false), "");
    EXPECT_NE(page.find("no ground truth"), std::string::npos);
    EXPECT_EQ(page.find("<th>pose error</th>"), std::string::npos);
}

}  // namespace
