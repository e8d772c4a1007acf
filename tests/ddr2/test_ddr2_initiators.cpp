// Per-initiator DDR2 figures (ddr2.initiators) and the bandwidth counters of the trace, against what
// the initiators themselves saw: random traffic from four initiators on two ports, the ideal and the
// MIG controller, and the functional model. The initiators' bytes sum to the model's totals; the
// latency percentiles agree with the sorted list of every latency (reads: Ddr2AccessInfo; posted
// writes: their WriteCompletion time) within the histogram's stated resolution; min, max and mean are
// exact; the mean waits sum to the mean latency; the counters integrate to each initiator's bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <tlm_utils/simple_initiator_socket.h>

#include "core/tracer.h"
#include "models/common/log_histogram.h"
#include "models/ddr2/ddr2.h"
#include "tests/ddr2/ddr2_test_config.h"

using namespace rvp;
using sc_core::sc_time;

namespace {

// Latencies in SystemC resolution units (ps), as the model records them.
using Latencies = std::vector<std::uint64_t>;

// Issues random reads and writes (8 to 256 bytes, random offsets, gaps and pauses) and keeps, per command,
// the latency of each as the initiator can know it.
struct RandomInitiator : sc_core::sc_module, WriteCompletion::Sink {
    tlm_utils::simple_initiator_socket<RandomInitiator> socket;
    std::mt19937_64 random;
    int requests;
    Latencies read_latencies, write_latencies;
    std::uint64_t read_bytes = 0, written_bytes = 0;
    std::vector<sc_time> write_reached;  // posted writes not yet told, in order
    std::size_t writes_told = 0;

    SC_HAS_PROCESS(RandomInitiator);
    RandomInitiator(sc_core::sc_module_name name, std::uint64_t seed, int count)
        : sc_module(name), socket("socket"), random(seed), requests(count) {
        SC_THREAD(run);
    }

    // Timed: a port serves its requests in order, so completions come in the order of the writes.
    // Functional: the write is done as it arrives and its latency is the annotated one (info).
    bool posted_writes = true;
    void write_completed(const sc_time& done) override {
        if (posted_writes) write_latencies.push_back((done - write_reached[writes_told++]).value());
    }

    void run() {
        std::vector<std::uint8_t> data(256);
        for (int n = 0; n < requests; ++n) {
            const bool write = random() % 3 == 0;
            const unsigned length = 8u * static_cast<unsigned>(1 + random() % 32);
            const std::uint64_t address = (random() % (Ddr2::capacity / 8 - 64)) * 8;
            sc_time delay(static_cast<double>(random() % 200), sc_core::SC_NS);
            tlm::tlm_generic_payload trans;
            trans.set_command(write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
            trans.set_address(address);
            trans.set_data_ptr(data.data());
            trans.set_data_length(length);
            trans.set_streaming_width(length);
            trans.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
            Ddr2AccessInfo info;
            WriteCompletion completion;
            completion.sink = this;
            trans.set_extension(&info);
            trans.set_extension(&completion);
            // The request reaches its port once the model has consumed the annotated delay.
            const sc_time reached = sc_core::sc_time_stamp() + delay;
            if (write) write_reached.push_back(reached);
            socket->b_transport(trans, delay);
            trans.clear_extension(&info);
            trans.clear_extension(&completion);
            ASSERT_EQ(trans.get_response_status(), tlm::TLM_OK_RESPONSE);
            if (write) {
                written_bytes += length;
                if (!posted_writes) write_latencies.push_back(info.latency.value());
            } else {
                read_bytes += length;
                read_latencies.push_back(info.latency.value());
            }
            wait(delay);  // functional mode annotates instead of waiting
            // Pauses of up to 10 windows, so the counters have windows without bytes.
            if (n % 50 == 49) wait(sc_time(static_cast<double>(random() % 20000), sc_core::SC_NS));
        }
    }
};

// The nearest-rank percentile of a sorted list (the ceil(q * n)-th smallest).
std::uint64_t nearest_rank(const Latencies& sorted, double q) {
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
    return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

double ns(std::uint64_t ps) { return static_cast<double>(ps) / 1000.0; }

// The histogram's figures of one stream against every latency it saw.
void expect_latencies(const nlohmann::ordered_json& figures, Latencies all, const std::string& what) {
    ASSERT_FALSE(all.empty()) << what;
    std::sort(all.begin(), all.end());
    const auto& latency = figures["latency_ns"];
    // Exact: ns of an integer ps count (the mean is an exact sum divided once).
    EXPECT_DOUBLE_EQ(latency["min"].get<double>(), ns(all.front())) << what;
    EXPECT_DOUBLE_EQ(latency["max"].get<double>(), ns(all.back())) << what;
    double sum = 0;
    for (const auto v : all) sum += static_cast<double>(v);
    EXPECT_NEAR(latency["mean"].get<double>(), sum / static_cast<double>(all.size()) / 1000.0, 1e-9) << what;
    for (const auto& [key, q] :
         std::vector<std::pair<const char*, double>>{{"p50", 0.50}, {"p95", 0.95}, {"p99", 0.99}}) {
        const double truth = ns(nearest_rank(all, q)), reported = latency[key].get<double>();
        // The stated resolution: never above the true value, less than 1/64 of it below.
        EXPECT_LE(reported, truth + 1e-9) << what << " " << key;
        EXPECT_GT(reported, truth * (1 - LogHistogram::kResolution) - 1e-9) << what << " " << key;
    }
    // The latency's parts, each a mean per request, add up to the mean latency.
    double parts = 0;
    for (const auto& [part, value] : figures["mean_wait_ns"].items()) parts += value.get<double>();
    EXPECT_NEAR(parts, latency["mean"].get<double>(), 1e-6) << what;
}

struct CounterSum {
    std::int64_t integral_read = 0, integral_write = 0;  // value x (time to the next sample) / window
};

// Sums each counter series of the trace: the values, and the step function's integral over windows.
std::map<std::string, CounterSum> counter_sums(const std::string& path, std::int64_t window_ps) {
    std::ifstream in(path);
    const auto trace = nlohmann::json::parse(in);
    std::map<std::string, std::vector<nlohmann::json>> series;
    for (const auto& e : trace["traceEvents"])
        if (e["ph"] == "C") series[e["name"]].push_back(e);
    std::map<std::string, CounterSum> out;
    for (auto& [name, samples] : series) {
        CounterSum& s = out[name];
        for (std::size_t i = 0; i < samples.size(); ++i) {
            const std::int64_t at = std::llround(samples[i]["ts"].get<double>() * 1e6);
            EXPECT_EQ(at % window_ps, 0) << name << ": a sample off the window grid";
            const auto read = samples[i]["args"]["read"].get<std::uint64_t>();
            const auto write = samples[i]["args"]["write"].get<std::uint64_t>();
            if (i > 0) {  // a repeated value would be a sample too many
                EXPECT_TRUE(samples[i]["args"] != samples[i - 1]["args"]) << name << " " << samples[i].dump();
            }
            if (i + 1 < samples.size()) {
                const std::int64_t next = std::llround(samples[i + 1]["ts"].get<double>() * 1e6);
                EXPECT_GT(next, at) << name;
                s.integral_read += static_cast<std::int64_t>(read) * (next - at) / window_ps;
                s.integral_write += static_cast<std::int64_t>(write) * (next - at) / window_ps;
            } else {
                EXPECT_EQ(read + write, 0u) << name << ": the last sample closes the series";
            }
        }
    }
    return out;
}

class Ddr2Initiators : public ::testing::TestWithParam<const char*> {};

TEST_P(Ddr2Initiators, RandomTrafficFiguresMatchWhatTheInitiatorsSaw) {
    const std::string mode = GetParam();
    test::Overrides overrides{{"ports", "2"}, {"queue_depth", "2"}, {"trace_bandwidth_window", "2us"}};
    if (mode != "functional") overrides.push_back({"model", "timed"});
    if (mode == "mig") overrides.push_back({"controller", "mig"});
    test::Ddr2Settings settings(overrides);
    Ddr2 ddr2("ddr2", settings.section());
    const std::vector<std::string> names{"cam", "dma", "engine", "cpu"};
    std::vector<std::unique_ptr<RandomInitiator>> initiators;
    for (std::size_t i = 0; i < names.size(); ++i) {
        initiators.push_back(std::make_unique<RandomInitiator>(names[i].c_str(), 7 + i, 400 + 150 * int(i)));
        initiators.back()->posted_writes = mode != "functional";
        initiators.back()->socket.bind(ddr2.socket);
    }
    ddr2.name_initiators(names);
    const std::string trace_path = ::testing::TempDir() + "ddr2_initiators_" + mode + ".json";
    {
        trace::Tracer tracer(trace_path, trace::Level::Frame);
        ddr2.set_tracer(&tracer);
        sc_core::sc_start();
        tracer.finish(sc_core::sc_time_stamp());
    }
    const auto m = ddr2.metrics();
    std::uint64_t bytes = 0, reads = 0, writes = 0;
    for (std::size_t i = 0; i < names.size(); ++i) {
        const RandomInitiator& who = *initiators[i];
        const auto& f = m["initiators"][names[i]];
        EXPECT_EQ(f["read_bytes"], who.read_bytes) << names[i];
        EXPECT_EQ(f["written_bytes"], who.written_bytes) << names[i];
        EXPECT_EQ(f["read"]["requests"], who.read_latencies.size()) << names[i];
        EXPECT_EQ(f["write"]["requests"], who.write_latencies.size()) << names[i];
        bytes += f["read_bytes"].get<std::uint64_t>() + f["written_bytes"].get<std::uint64_t>();
        reads += f["read"]["requests"].get<std::uint64_t>();
        writes += f["write"]["requests"].get<std::uint64_t>();
        expect_latencies(f["read"], who.read_latencies, names[i] + " read");
        expect_latencies(f["write"], who.write_latencies, names[i] + " write");
        // Busy time: within the run, and no shorter than the stream's longest request.
        for (const char* command : {"read", "write"}) {
            const double busy = f[command]["busy_s"].get<double>();
            EXPECT_LE(busy, sc_core::sc_time_stamp().to_seconds() + 1e-12) << names[i];
            EXPECT_GE(busy * 1e9 + 1e-6, f[command]["latency_ns"]["max"].get<double>()) << names[i];
        }
    }
    // The totals the model had before (bytes, reads, writes) are the initiators' sums exactly.
    EXPECT_EQ(bytes, m["bytes"].get<std::uint64_t>());
    EXPECT_EQ(reads, m["reads"].get<std::uint64_t>());
    EXPECT_EQ(writes, m["writes"].get<std::uint64_t>());

    const auto sums = counter_sums(trace_path, 2'000'000);
    ASSERT_EQ(sums.size(), names.size());
    for (std::size_t i = 0; i < names.size(); ++i) {
        const auto it = sums.find(names[i] + " bytes per 2us");
        ASSERT_NE(it, sums.end()) << names[i];
        const auto& f = m["initiators"][names[i]];
        EXPECT_EQ(it->second.integral_read, f["read_bytes"].get<std::int64_t>()) << names[i];
        EXPECT_EQ(it->second.integral_write, f["written_bytes"].get<std::int64_t>()) << names[i];
    }
    std::remove(trace_path.c_str());
}

INSTANTIATE_TEST_SUITE_P(Models, Ddr2Initiators, ::testing::Values("ideal", "mig", "functional"),
                         [](const ::testing::TestParamInfo<const char*>& info) { return std::string(info.param); });

// The histogram alone, on values from 0 to about a second spread over 13 decades.
TEST(LogHistogram, PercentilesWithinTheStatedResolution) {
    std::mt19937_64 random(3);
    LogHistogram h;
    Latencies all;
    for (int i = 0; i < 20000; ++i) {
        const auto v =
            static_cast<std::uint64_t>(std::pow(10.0, std::uniform_real_distribution<>(0, 12)(random))) + random() % 2;
        h.add(v);
        all.push_back(v);
    }
    std::sort(all.begin(), all.end());
    EXPECT_EQ(h.min(), all.front());
    EXPECT_EQ(h.max(), all.back());
    for (double q = 0.01; q <= 1.0; q += 0.01) {
        const std::uint64_t truth = nearest_rank(all, q), reported = h.percentile(q);
        EXPECT_LE(reported, truth) << q;
        if (truth < 64)
            EXPECT_EQ(reported, truth) << q;  // one bucket per value below 2^6
        else
            EXPECT_GT(static_cast<double>(reported), static_cast<double>(truth) * (1 - LogHistogram::kResolution)) << q;
    }
    // Buckets tile the integers: every value lies in its bucket and the bucket's lower bound is its start.
    for (std::uint64_t v : {0ull, 1ull, 63ull, 64ull, 127ull, 128ull, 129ull, 1000ull, 123456789ull, ~0ull >> 1}) {
        const std::size_t b = LogHistogram::bucket(v);
        EXPECT_LE(LogHistogram::lower_bound(b), v);
        EXPECT_GT(LogHistogram::lower_bound(b + 1), v);
        EXPECT_EQ(LogHistogram::bucket(LogHistogram::lower_bound(b)), b);
    }
}

}  // namespace
