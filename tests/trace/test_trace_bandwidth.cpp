// The DDR2 bandwidth counters of whole runs (the trace_runs fixture): per initiator, the counter
// "<initiator> bytes per <window>" holds the bytes per window of ddr2.trace_bandwidth_window, so the
// integral of the step function (value x time to the next sample / window) is the initiator's read
// and written bytes in the same run's report.json exactly; and those sum to the DDR2 model's totals.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

using Json = nlohmann::json;

Json load_json(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": missing (did the trace_runs fixture run?)");
    return Json::parse(in);
}

std::int64_t ps_of_us(const Json& v) { return std::llround(v.get<double>() * 1e6); }

class TraceBandwidth : public ::testing::TestWithParam<const char*> {};

TEST_P(TraceBandwidth, CountersIntegrateToEachInitiatorsBytes) {
    const std::string dir = std::string(TRACE_OUT) + "/" + GetParam();
    const Json trace = load_json(dir + "/trace.json");
    const Json report = load_json(dir + "/report.json");
    const Json& ddr2 = report["metrics"]["ddr2"];
    const std::string window = report["config"]["ddr2"]["trace_bandwidth_window"].get<std::string>();
    const std::int64_t window_ps = window == "100us" ? 100'000'000 : -1;
    ASSERT_GT(window_ps, 0) << "the runs use the default window, 100us; got " << window;

    std::map<std::string, std::vector<Json>> series;
    for (const auto& e : trace["traceEvents"])
        if (e["ph"] == "C" && e["name"].get<std::string>().find(" bytes per " + window) != std::string::npos)
            series[e["name"]].push_back(e);
    std::uint64_t total = 0;
    std::size_t with_traffic = 0;
    for (const auto& [initiator, figures] : ddr2["initiators"].items()) {
        const auto read = figures["read_bytes"].get<std::uint64_t>(),
                   written = figures["written_bytes"].get<std::uint64_t>();
        total += read + written;
        const auto it = series.find(initiator + " bytes per " + window);
        if (read + written == 0) {
            EXPECT_EQ(it, series.end()) << initiator << ": a series without traffic";
            continue;
        }
        ++with_traffic;
        ASSERT_NE(it, series.end()) << initiator;
        std::int64_t integral_read = 0, integral_write = 0;
        const auto& samples = it->second;
        for (std::size_t i = 0; i < samples.size(); ++i) {
            const std::int64_t at = ps_of_us(samples[i]["ts"]);
            EXPECT_EQ(at % window_ps, 0) << initiator;
            const auto r = samples[i]["args"]["read"].get<std::uint64_t>();
            const auto w = samples[i]["args"]["write"].get<std::uint64_t>();
            if (i > 0) {
                EXPECT_TRUE(samples[i]["args"] != samples[i - 1]["args"]) << initiator << ": a repeated value";
            }
            const std::int64_t next = i + 1 < samples.size() ? ps_of_us(samples[i + 1]["ts"]) : at;
            ASSERT_TRUE(i + 1 == samples.size() || next > at) << initiator << ": samples out of order";
            integral_read += static_cast<std::int64_t>(r) * (next - at) / window_ps;
            integral_write += static_cast<std::int64_t>(w) * (next - at) / window_ps;
        }
        EXPECT_EQ(samples.back()["args"]["read"], 0) << initiator << ": the last sample closes the series";
        EXPECT_EQ(samples.back()["args"]["write"], 0) << initiator;
        EXPECT_EQ(integral_read, static_cast<std::int64_t>(read)) << initiator;
        EXPECT_EQ(integral_write, static_cast<std::int64_t>(written)) << initiator;
    }
    EXPECT_GE(with_traffic, 2u) << "both cameras write in every run";
    EXPECT_EQ(total, ddr2["bytes"].get<std::uint64_t>());
}

INSTANTIATE_TEST_SUITE_P(Runs, TraceBandwidth, ::testing::Values("transaction", "frame", "slam"),
                         [](const ::testing::TestParamInfo<const char*>& info) { return std::string(info.param); });

}  // namespace
