// report.json of a run and the terminal's summary, from a made-up RunRecord: the verdict, the order of
// the report's sections (host last), the summary text, write errors; and the firmware-link registry.
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "core/output_file.h"
#include "vp/report/run_report.h"
#include "vp/run/firmware_link.h"
#include "vp/run/session.h"

namespace {

using nlohmann::ordered_json;
namespace fs = std::filesystem;

rvp::config::Registry one_model() {
    rvp::config::Registry r;
    r.add({"cpu", "the CPU", {{"clock", rvp::config::Kind::Frequency, "100MHz", "1MHz", "1GHz", {}, "core clock"}}});
    return r;
}

rvp::Scenario scenario() {
    rvp::Scenario s;
    s.name = "made_up";
    s.file = "made_up.yaml";
    s.description = "a made-up run";
    s.seed = 3;
    s.firmware = "hello";
    s.time_limit_ps = 2000000000000;
    return s;
}

rvp::report::RunRecord record(rvp::StopKind stop, int failed) {
    rvp::report::RunRecord r;
    r.stop = stop;
    r.firmware_exit_code = 0;
    r.message = stop == rvp::StopKind::TimeLimit ? "time limit of 2s reached" : "";
    r.simulated_s = 0.5;
    r.wall_s = 2.0;
    r.metrics = {{"cpu", {{"instructions", 4000000}}}};
    r.expectations = ordered_json::array();
    r.expectations.push_back({{"expectation", "cpu.instructions above 1"}, {"value", 4000000}, {"verdict", "pass"}});
    if (failed)
        r.expectations.push_back(
            {{"expectation", "cpu.instructions below 2"}, {"value", 4000000}, {"verdict", "fail"}});
    r.failed_expectations = failed;
    r.console_table = "  a table\n";
    r.host_models = {{"harris", {{"wall_s", 0.1}}}};
    return r;
}

TEST(RunReport, TheVerdictIsErrorUnlessTheFirmwareExitedThenFailOnAnExpectation) {
    using rvp::report::Verdict;
    EXPECT_EQ(rvp::report::verdict_of(record(rvp::StopKind::FirmwareExit, 0)), Verdict::Pass);
    EXPECT_EQ(rvp::report::verdict_of(record(rvp::StopKind::FirmwareExit, 1)), Verdict::Fail);
    EXPECT_EQ(rvp::report::verdict_of(record(rvp::StopKind::TimeLimit, 0)), Verdict::Error);
    EXPECT_EQ(rvp::report::verdict_of(record(rvp::StopKind::Trap, 1)), Verdict::Error);
    EXPECT_EQ(rvp::report::verdict_of(record(rvp::StopKind::Interrupted, 0)), Verdict::Interrupted);
}

TEST(RunReport, AnEndTheScenarioExpectsEndsTheRunLikeAnExit) {
    using rvp::report::Verdict;
    rvp::report::RunRecord trapped = record(rvp::StopKind::Trap, 0);
    trapped.end_expected = true;
    EXPECT_EQ(rvp::report::verdict_of(trapped), Verdict::Pass);
    trapped.failed_expectations = 1;  // e.g. the trap's mcause is not the expected one
    EXPECT_EQ(rvp::report::verdict_of(trapped), Verdict::Fail);
    rvp::report::RunRecord interrupted = record(rvp::StopKind::Interrupted, 0);
    interrupted.end_expected = true;  // never a normal end, whatever the scenario says
    EXPECT_EQ(rvp::report::verdict_of(interrupted), Verdict::Interrupted);
}

TEST(RunReport, EachExpectationExcusesOnlyTheEndItNames) {
    using rvp::StopKind;
    rvp::Scenario trap_scenario, bus_error_scenario;
    rvp::Expectation trap;
    trap.op = rvp::Expectation::Op::Trap;
    trap.metric = "run.trap";
    trap_scenario.expect = {trap};
    rvp::Expectation stop;
    stop.metric = "run.stop";
    stop.text = "bus_error";
    bus_error_scenario.expect = {stop};
    EXPECT_TRUE(rvp::expects_end(trap_scenario, StopKind::Trap));
    EXPECT_FALSE(rvp::expects_end(trap_scenario, StopKind::TimeLimit));
    EXPECT_FALSE(rvp::expects_end(trap_scenario, StopKind::BusError));
    EXPECT_TRUE(rvp::expects_end(bus_error_scenario, StopKind::BusError));
    EXPECT_FALSE(rvp::expects_end(bus_error_scenario, StopKind::Trap));
    EXPECT_FALSE(rvp::expects_end(bus_error_scenario, StopKind::TimeLimit));
    EXPECT_FALSE(rvp::expects_end(bus_error_scenario, StopKind::Error));
    EXPECT_TRUE(rvp::expects_end(rvp::Scenario{}, StopKind::FirmwareExit));
}

TEST(RunReport, SectionsInTheirOrderWithTheHostFiguresLast) {
    const rvp::config::Registry registry = one_model();
    const rvp::config::Settings settings(registry);
    rvp::report::RunRecord run = record(rvp::StopKind::FirmwareExit, 1);
    run.trace = rvp::report::TraceFile{"t.json", rvp::trace::Level::Transaction, 10, 200};
    const ordered_json report = rvp::report::run_report(scenario(), settings, run, 1);
    std::vector<std::string> keys;
    for (const auto& item : report.items()) keys.push_back(item.key());
    EXPECT_EQ(keys, (std::vector<std::string>{"scenario", "config", "metrics", "expectations", "warnings", "trace",
                                              "verdict", "exit_code", "host"}));
    EXPECT_EQ(report["scenario"]["time_limit"], "2s");
    EXPECT_EQ(report["config"]["cpu"]["clock"], "100MHz");
    EXPECT_EQ(report["trace"]["level"], "transaction");
    EXPECT_EQ(report["verdict"], "fail");
    EXPECT_EQ(report["exit_code"], 1);
    EXPECT_DOUBLE_EQ(report["host"]["speed_ratio"].get<double>(), 0.25);
    EXPECT_DOUBLE_EQ(report["host"]["mips"].get<double>(), 2.0);
    EXPECT_EQ(report["host"]["harris"]["wall_s"], 0.1);
}

TEST(RunReport, TheSummaryShowsTheTableTheExpectationsAndOneLine) {
    const rvp::report::RunRecord run = record(rvp::StopKind::FirmwareExit, 1);
    EXPECT_EQ(rvp::report::run_summary(scenario(), run, "out/made_up/report.json", false),
              "  a table\n"
              "  PASS  cpu.instructions above 1 (value: 4000000)\n"
              "  FAIL  cpu.instructions below 2 (value: 4000000)\n"
              "robot-vp: made_up: firmware exit 0 after 500 ms simulated (2.00 s wall, 2 MIPS); "
              "1/2 expectations hold; report out/made_up/report.json\n");
    EXPECT_EQ(rvp::report::run_summary(scenario(), record(rvp::StopKind::TimeLimit, 0), "r.json", true),
              "robot-vp: made_up: time_limit: time limit of 2s reached after 500 ms simulated (2.00 s wall, "
              "2 MIPS); 1/1 expectations hold; report r.json\n");
    // --quiet: the failing expectations and the line, no table, no passing expectations.
    EXPECT_EQ(rvp::report::run_summary(scenario(), run, "r.json", true),
              "  FAIL  cpu.instructions below 2 (value: 4000000)\n"
              "robot-vp: made_up: firmware exit 0 after 500 ms simulated (2.00 s wall, 2 MIPS); "
              "1/2 expectations hold; report r.json\n");
}

TEST(RunReport, WarningsAreListedInTheReportAndSummaryAndCountedInTheLastLine) {
    const rvp::config::Registry registry = one_model();
    const rvp::config::Settings settings(registry);
    rvp::report::RunRecord run = record(rvp::StopKind::FirmwareExit, 0);
    for (int i = 0; i < 12; ++i) run.warnings.push_back("run " + std::to_string(i) + ": few corners");
    const ordered_json report = rvp::report::run_report(scenario(), settings, run, 0);
    EXPECT_EQ(report["warnings"].size(), 12u);
    EXPECT_EQ(report["warnings"][11], "run 11: few corners");
    const std::string summary = rvp::report::run_summary(scenario(), run, "r.json", false);
    EXPECT_NE(summary.find("robot-vp: warning: run 0: few corners\n"), std::string::npos) << summary;
    EXPECT_NE(summary.find("robot-vp: warning: run 9: few corners\n"), std::string::npos) << summary;
    EXPECT_EQ(summary.find("run 10: few corners"), std::string::npos) << summary;  // the report has the rest
    EXPECT_NE(summary.find("... and 2 more"), std::string::npos) << summary;
    EXPECT_NE(summary.find("1/1 expectations hold; 12 warnings; report r.json\n"), std::string::npos) << summary;
    // --quiet keeps one line, and the count in it.
    EXPECT_EQ(rvp::report::run_summary(scenario(), run, "r.json", true),
              "robot-vp: made_up: firmware exit 0 after 500 ms simulated (2.00 s wall, 2 MIPS); "
              "1/1 expectations hold; 12 warnings; report r.json\n");
}

TEST(RunReport, AFolderThatCannotBeWrittenIsAnOutputErrorNamingTheFileAndWhy) {
    const fs::path dir = fs::temp_directory_path() / "rvp_run_report_missing" / "no" / "such";
    try {
        rvp::report::write_run_report(dir, ordered_json::object());
        FAIL() << "expected OutputError";
    } catch (const rvp::OutputError& e) {
        EXPECT_EQ(std::string(e.what()),
                  (dir / "report.json").string() + ": cannot write the report: No such file or directory");
    }
}

class NamedLink : public rvp::run::FirmwareLink {
public:
    explicit NamedLink(std::string name) : name_(std::move(name)) {}
    std::string name() const override { return name_; }
    bool applies(const rvp::run::LinkContext&) const override { return true; }
    void before_run(const rvp::run::LinkContext&) override {}
    std::string after_run(const rvp::run::LinkContext&, double, ordered_json&) override { return ""; }

private:
    std::string name_;
};

TEST(FirmwareLinks, RegisteredByNameMadeInRegistrationOrderNamesUnique) {
    rvp::run::FirmwareLinkRegistry links;
    links.add("b", [] { return std::make_unique<NamedLink>("b"); });
    links.add("a", [] { return std::make_unique<NamedLink>("a"); });
    EXPECT_EQ(links.names(), (std::vector<std::string>{"b", "a"}));
    const auto made = links.make_all();
    ASSERT_EQ(made.size(), 2u);
    EXPECT_EQ(made[0]->name(), "b");
    EXPECT_EQ(made[1]->name(), "a");
    EXPECT_THROW(links.add("a", [] { return std::make_unique<NamedLink>("a"); }), std::logic_error);
}

TEST(FirmwareLinks, RobotVpRunsWithTheSlamAndXBeeLinks) {
    const rvp::run::FirmwareLinkRegistry links = rvp::run::builtin_firmware_links();
    EXPECT_EQ(links.names(), (std::vector<std::string>{"slam", "xbee"}));
    for (const auto& link : links.make_all()) EXPECT_TRUE(link->name() == "slam" || link->name() == "xbee");
}

}  // namespace
