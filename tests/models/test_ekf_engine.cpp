// The EKF engine device: each operation through its registers, with both engines (Verilated RTL and
// the C++ model) and both store placements (EKF_BRAM and DDR2 behind the real DDR2 model), against
// execute() on a copy of the store; timing (ideal cycles in BRAM, stalls in DDR2), the interrupt, the
// refusals and the configuration error of a store that does not fit.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "tests/models/bus_probe.h"
#include "tests/models/register_view.h"
#include "core/input_error.h"
#include "core/run_control.h"
#include "models/ddr2/ddr2.h"
#include "models/ekf/ekf_engine_device.h"
#include "rtl/ekf/ref/ekf_assoc_ref.h"
#include "rtl/ekf/ref/ekf_engine_ref.h"
#include "rtl/ekf/ref/ekf_keys.h"
#include "core/config.h"

using namespace rvp;
using ekf::EngineCommand;
using ekf::EngineOp;

namespace {

constexpr std::uint64_t kDdr2Base = 0x80000000;
constexpr std::uint64_t kBramBase = 0x41000000, kBramSize = 0x40000;
constexpr std::uint32_t kDdr2Store = 0x80123440;  // not line-aligned: the first and last lines are partial
constexpr std::uint32_t kBramStore = kBramBase + 0x100;
constexpr std::uint32_t kLandmarks = 12;  // CAPACITY 39; SIZE up to 39 keeps the RTL runs short
constexpr std::uint32_t kCapacity = 3 + 3 * kLandmarks;
using Keys = std::vector<std::pair<std::string, std::string>>;

config::Registry registry() {
    config::Registry r;
    r.add(EkfEngine::config_spec());
    r.add(Ddr2::config_spec());
    return r;
}

std::uint32_t bits(float f) {
    std::uint32_t b;
    std::memcpy(&b, &f, 4);
    return b;
}

// One engine with its own DDR2, a probe on its registers and one on its EKF_BRAM window (the CPU).
struct Bench {
    config::Registry reg = registry();
    config::Settings settings{reg};
    RunControl run;
    std::unique_ptr<Ddr2> ddr2;
    std::unique_ptr<EkfEngine> engine;
    test::BusProbe probe, cpu;
    bool irq = false;
    std::uint32_t store_addr;

    Bench(const std::string& name, const Keys& ekf_keys, const Keys& ddr2_keys = {})
        : probe((name + "_probe").c_str()), cpu((name + "_cpu").c_str()) {
        settings.set("ekf", "max_landmarks", std::to_string(kLandmarks), config::Origin{"test", 0, 0});
        for (const auto& [k, v] : ekf_keys) settings.set("ekf", k, v, config::Origin{"test", 0, 0});
        for (const auto& [k, v] : ddr2_keys) settings.set("ddr2", k, v, config::Origin{"test", 0, 0});
        ddr2 = std::make_unique<Ddr2>((name + "_ddr2").c_str(), settings.section("ddr2"));
        engine = std::make_unique<EkfEngine>(name.c_str(), settings.section("ekf"), run,
                                             MemoryWindow{kDdr2Base, Ddr2::capacity}, kBramBase, kBramSize);
        engine->dma.bind(ddr2->socket);
        probe.socket.bind(engine->socket);
        cpu.socket.bind(engine->bram);
        engine->irq = [this](bool level) { irq = level; };
        store_addr = engine->sigma_in_bram() ? kBramStore : kDdr2Store;
    }

    std::uint8_t* store_bytes() {
        return engine->sigma_in_bram() ? engine->bram_data() + (store_addr - kBramBase)
                                       : ddr2->data() + (store_addr - kDdr2Base);
    }
    std::vector<std::uint32_t> store() {
        std::vector<std::uint32_t> words(ekf::store_words(kCapacity));
        std::memcpy(words.data(), store_bytes(), 4 * words.size());
        return words;
    }
    void load(const std::vector<std::uint32_t>& words) { std::memcpy(store_bytes(), words.data(), 4 * words.size()); }

    void start(const EngineCommand& cmd, std::uint32_t addr) {
        probe.write32(EkfEngine::OP, static_cast<std::uint32_t>(cmd.op));
        probe.write32(EkfEngine::STATE_ADDR, addr);
        probe.write32(EkfEngine::CAPACITY, cmd.capacity);
        probe.write32(EkfEngine::SIZE, cmd.size);
        probe.write32(EkfEngine::SLOT, cmd.slot);
        for (std::uint32_t r = 0; r < 3; ++r) {
            for (std::uint32_t c = 0; c < 6; ++c) probe.write32(EkfEngine::M00 + 4 * (6 * r + c), cmd.m[r][c]);
            for (std::uint32_t c = 0; c < 3; ++c)
                probe.write32(EkfEngine::PSI_INV00 + 4 * (3 * r + c), cmd.psi_inv[r][c]);
            probe.write32(EkfEngine::NU0 + 4 * r, cmd.nu[r]);
        }
        probe.write32(EkfEngine::CTRL, 3);  // START | IRQ_ENABLE
    }
    std::uint32_t status() { return probe.read32(EkfEngine::STATUS); }

    // ASSOCIATE (OP 3): the rows through M, NU and ASSOC_LOAD, Q, then START.
    void start_association(const ekf::AssocCommand& cmd, std::uint32_t addr) {
        for (std::uint32_t i = 0; i < cmd.rows.size(); ++i) {
            const ekf::AssocRow& row = cmd.rows[i];
            for (std::uint32_t r = 0; r < 3; ++r) {
                for (std::uint32_t c = 0; c < 6; ++c) probe.write32(EkfEngine::M00 + 4 * (6 * r + c), row.h[r][c]);
                probe.write32(EkfEngine::NU0 + 4 * r, row.nu[r]);
            }
            probe.write32(EkfEngine::ASSOC_LOAD, i | (row.skip ? 0x80000000u : 0u));
        }
        for (std::uint32_t k = 0; k < 3; ++k) probe.write32(EkfEngine::ASSOC_Q0 + 4 * k, cmd.q[k]);
        probe.write32(EkfEngine::OP, 3);
        probe.write32(EkfEngine::STATE_ADDR, addr);
        probe.write32(EkfEngine::CAPACITY, cmd.capacity);
        probe.write32(EkfEngine::SIZE, cmd.size);
        probe.write32(EkfEngine::CTRL, 3);  // START | IRQ_ENABLE
    }
    ekf::AssocResult association_result() {
        ekf::AssocResult r;
        r.best_slot = probe.read32(EkfEngine::ASSOC_BEST);
        r.best_pi = probe.read32(EkfEngine::ASSOC_BEST_PI);
        r.second_slot = probe.read32(EkfEngine::ASSOC_SECOND);
        r.second_pi = probe.read32(EkfEngine::ASSOC_SECOND_PI);
        for (std::uint32_t k = 0; k < 9; ++k)
            r.best_psi_inv[k / 3][k % 3] = probe.read32(EkfEngine::ASSOC_PSI_INV00 + 4 * k);
        return r;
    }
};

// Simulates until every bench's operation has ended (STATUS.BUSY low), at most `limit`.
void run_until_idle(std::vector<Bench*> benches, sc_core::sc_time limit = sc_core::sc_time(50, sc_core::SC_MS)) {
    const sc_core::sc_time end = sc_core::sc_time_stamp() + limit;
    while (sc_core::sc_time_stamp() < end) {
        sc_core::sc_start(sc_core::sc_time(2, sc_core::SC_US));
        bool idle = true;
        for (Bench* b : benches) idle = idle && (b->run.stopped() || !(b->status() & 1u));
        if (idle) return;
    }
    ADD_FAILURE() << "an operation did not end within " << limit;
}

std::vector<std::uint32_t> random_store(std::mt19937& rng) {
    std::uniform_real_distribution<float> value(-2.0f, 2.0f);
    std::vector<std::uint32_t> words(ekf::store_words(kCapacity));
    for (auto& w : words) w = bits(value(rng));
    return words;
}

EngineCommand random_command(std::mt19937& rng, EngineOp op, std::uint32_t size, std::uint32_t slot) {
    std::uniform_real_distribution<float> value(-1.5f, 1.5f);
    EngineCommand cmd;
    cmd.op = op;
    cmd.capacity = kCapacity;
    cmd.size = size;
    cmd.slot = slot;
    for (auto& row : cmd.m)
        for (auto& x : row) x = bits(value(rng));
    for (auto& row : cmd.psi_inv)
        for (auto& x : row) x = bits(value(rng));
    for (auto& x : cmd.nu) x = bits(value(rng));
    return cmd;
}

// PREDICT, ADD_LANDMARK (rows 36..38), UPDATE of the new landmark, UPDATE of slot 0.
std::vector<EngineCommand> operation_sequence(std::mt19937& rng) {
    const std::uint32_t n = kCapacity - 3;
    return {random_command(rng, EngineOp::Predict, n, 0), random_command(rng, EngineOp::AddLandmark, n, 0),
            random_command(rng, EngineOp::Update, n + 3, kLandmarks - 1),
            random_command(rng, EngineOp::Update, n + 3, 0)};
}

// Runs the sequence on every bench at once (same store, same commands) and checks each result
// against execute() on a copy; returns the CYCLES and STALL_CYCLES per bench and operation.
struct Timing {
    std::vector<std::uint32_t> cycles, stalls;
};
std::vector<Timing> run_sequence(std::vector<Bench*> benches) {
    std::mt19937 rng(5);
    std::vector<std::uint32_t> expected = random_store(rng);
    for (Bench* b : benches) b->load(expected);
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    std::vector<Timing> timing(benches.size());
    for (const EngineCommand& cmd : operation_sequence(rng)) {
        for (Bench* b : benches) b->start(cmd, b->store_addr);
        run_until_idle(benches);
        ekf::execute(cmd, expected.data());
        for (std::size_t i = 0; i < benches.size(); ++i) {
            Bench& b = *benches[i];
            EXPECT_FALSE(b.run.stopped()) << b.run.message();
            EXPECT_EQ(b.status() & 7u, 2u) << b.engine->name() << " op " << static_cast<int>(cmd.op);  // DONE only
            EXPECT_TRUE(b.irq);
            b.probe.write32(EkfEngine::STATUS, 2);  // W1C DONE
            EXPECT_FALSE(b.irq);
            EXPECT_EQ(b.status() & 7u, 0u);
            const std::vector<std::uint32_t> got = b.store();
            std::size_t differing = 0;
            for (std::size_t w = 0; w < got.size(); ++w) differing += got[w] != expected[w];
            EXPECT_EQ(differing, 0u) << b.engine->name() << ": store words differ from execute() after op "
                                     << static_cast<int>(cmd.op);
            timing[i].cycles.push_back(b.probe.read32(EkfEngine::CYCLES));
            timing[i].stalls.push_back(b.probe.read32(EkfEngine::STALL_CYCLES));
        }
    }
    return timing;
}

}  // namespace

// In the block RAM both engines give execute()'s store bit for bit and the same clock count, which
// is ideal_cycles(): the C++ model is the RTL's timing, exactly.
TEST(EkfEngine, BramRtlAndTlmMatchExecuteAndIdealCycles) {
    Bench rtl("ekf_rtl", {{"model", "rtl"}, {"sigma", "bram"}});
    Bench tlm("ekf_tlm", {{"model", "tlm"}, {"sigma", "bram"}});
    const std::vector<Timing> t = run_sequence({&rtl, &tlm});
    if (HasFailure()) return;
    std::mt19937 rng(5);
    random_store(rng);
    const std::vector<EngineCommand> ops = operation_sequence(rng);
    for (std::size_t k = 0; k < ops.size(); ++k) {
        const std::uint64_t ideal = ekf::ideal_cycles(ops[k]);
        EXPECT_GT(ideal, 0u);
        EXPECT_EQ(t[0].cycles[k], ideal) << "rtl, op " << k;
        EXPECT_EQ(t[1].cycles[k], ideal) << "tlm, op " << k;
        EXPECT_EQ(t[0].stalls[k], 0u);
        EXPECT_EQ(t[1].stalls[k], 0u);
        const EkfOperation& r = rtl.engine->operations()[k];
        EXPECT_EQ(r.done - r.start, sc_core::sc_time(10, sc_core::SC_NS) * static_cast<double>(ideal));  // 100 MHz
    }
    const auto m = rtl.engine->metrics();
    EXPECT_EQ(m["per_op"]["update"]["operations"], 2u);
    EXPECT_EQ(m["cycles_by_size"]["update"][0]["n"], kCapacity);
    EXPECT_EQ(m["forwarded_reads"], 0u);
}

// A store in DDR2 (the timed controller) gives the same results; the engine now waits for its
// lines (STALL_CYCLES > 0, CYCLES = the ideal clocks + at least the stalls).
TEST(EkfEngine, Ddr2StoreGivesSameResultsWithStalls) {
    Bench rtl("ekf_rtl", {{"model", "rtl"}, {"sigma", "ddr2"}}, {{"model", "timed"}});
    Bench tlm("ekf_tlm", {{"model", "tlm"}, {"sigma", "ddr2"}}, {{"model", "timed"}});
    const std::vector<Timing> t = run_sequence({&rtl, &tlm});
    if (HasFailure()) return;
    std::mt19937 rng(5);
    random_store(rng);
    const std::vector<EngineCommand> ops = operation_sequence(rng);
    for (std::size_t k = 0; k < ops.size(); ++k) {
        const std::uint64_t ideal = ekf::ideal_cycles(ops[k]);
        // Both wait at least for each operation's first line; the C++ model overlaps compute and
        // memory perfectly, so it is a lower bound of the RTL's time.
        for (int e = 0; e < 2; ++e) {
            EXPECT_GT(t[e].stalls[k], 0u) << (e ? "tlm" : "rtl") << ", op " << k;
            EXPECT_EQ(t[e].cycles[k], ideal + t[e].stalls[k]) << (e ? "tlm" : "rtl") << ", op " << k;
        }
        EXPECT_LE(t[1].cycles[k], t[0].cycles[k]) << "op " << k;
    }
    const auto m = rtl.engine->metrics();
    EXPECT_EQ(m["out_of_order_reads"], 0u);  // the read-ahead followed the RTL's own order
    EXPECT_GT(m["lines_read"], 0u);
    EXPECT_GT(m["bursts_written"], 0u);
}

// The functional DDR2 (fixed latency, annotated) also stalls the engine and gives the same results.
TEST(EkfEngine, FunctionalDdr2AnnotatedLatencyStalls) {
    Bench rtl("ekf_rtl", {{"model", "rtl"}, {"sigma", "ddr2"}}, {{"model", "functional"}, {"latency", "200ns"}});
    Bench tlm("ekf_tlm", {{"model", "tlm"}, {"sigma", "ddr2"}}, {{"model", "functional"}, {"latency", "200ns"}});
    const std::vector<Timing> t = run_sequence({&rtl, &tlm});
    if (HasFailure()) return;
    for (int e = 0; e < 2; ++e)
        for (std::uint32_t s : t[e].stalls) EXPECT_GE(s, 20u) << (e ? "tlm" : "rtl");  // 200 ns at 100 MHz
}

// Refused commands set STATUS.ERROR (and the interrupt) and leave the store alone.
TEST(EkfEngine, RefusedCommandsTouchNothing) {
    Bench b("ekf", {{"model", "rtl"}, {"sigma", "bram"}});
    std::mt19937 rng(7);
    const std::vector<std::uint32_t> before = random_store(rng);
    b.load(before);
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    EngineCommand bad_op = random_command(rng, EngineOp::Predict, 9, 0);
    bad_op.op = static_cast<EngineOp>(4);  // 3 is ASSOCIATE (the association unit)
    const EngineCommand too_big = random_command(rng, EngineOp::Predict, kCapacity + 3, 0);
    const EngineCommand bad_slot = random_command(rng, EngineOp::Update, 9, 2);  // SIZE 9 holds slots 0, 1
    for (const EngineCommand& cmd : {bad_op, too_big, bad_slot}) {
        b.start(cmd, b.store_addr);
        run_until_idle({&b});
        EXPECT_EQ(b.status() & 7u, 4u) << "SIZE " << cmd.size << " SLOT " << cmd.slot;  // ERROR only
        EXPECT_TRUE(b.irq);
        b.probe.write32(EkfEngine::STATUS, 4);  // W1C ERROR
        EXPECT_FALSE(b.irq);
        EXPECT_EQ(b.status() & 7u, 0u);
        EXPECT_EQ(b.probe.read32(EkfEngine::ERROR_ADDR), 0u);  // not a memory fault
    }
    EXPECT_EQ(b.store(), before);
    EXPECT_TRUE(b.engine->operations().empty());
    EXPECT_EQ(b.engine->metrics()["operations_refused"], 3u);
    EXPECT_FALSE(b.run.stopped());
}

// A store that does not lie in its memory is refused with ERROR_ADDR = STATE_ADDR: with
// sigma = bram one running past the end of EKF_BRAM, with sigma = ddr2 one in EKF_BRAM.
TEST(EkfEngine, StoreOutsideItsMemorySetsErrorAddr) {
    Bench bram("ekf_bram", {{"model", "tlm"}, {"sigma", "bram"}});
    Bench ddr2("ekf_ddr2", {{"model", "tlm"}, {"sigma", "ddr2"}});
    std::mt19937 rng(9);
    const std::vector<std::uint32_t> before = random_store(rng);
    bram.load(before);
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    const EngineCommand cmd = random_command(rng, EngineOp::Predict, kCapacity, 0);
    const std::uint32_t past_end = kBramBase + kBramSize - 4 * ekf::store_words(kCapacity) + 4;
    bram.start(cmd, past_end);
    ddr2.start(cmd, kBramStore);
    run_until_idle({&bram, &ddr2});
    EXPECT_EQ(bram.status() & 7u, 4u);
    EXPECT_EQ(bram.probe.read32(EkfEngine::ERROR_ADDR), past_end);
    EXPECT_EQ(ddr2.status() & 7u, 4u);
    EXPECT_EQ(ddr2.probe.read32(EkfEngine::ERROR_ADDR), kBramStore);
    EXPECT_EQ(bram.store(), before);
    EXPECT_FALSE(bram.run.stopped());
    EXPECT_FALSE(ddr2.run.stopped());
}

// EKF_BRAM is memory for the CPU: bus reads and writes, DMI and debug access.
TEST(EkfEngine, BramWindowIsCpuMemory) {
    Bench b("ekf", {{"model", "rtl"}, {"sigma", "bram"}});
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    b.cpu.write32(0x3fffc, 0x3f800000);
    EXPECT_EQ(b.cpu.last, tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(b.cpu.read32(0x3fffc), 0x3f800000u);
    b.cpu.read32(0x40000);
    EXPECT_EQ(b.cpu.last, tlm::TLM_ADDRESS_ERROR_RESPONSE);
    tlm::tlm_generic_payload trans;
    tlm::tlm_dmi dmi;
    trans.set_address(0);
    ASSERT_TRUE(b.cpu.socket->get_direct_mem_ptr(trans, dmi));
    EXPECT_EQ(dmi.get_end_address(), kBramSize - 1);
    EXPECT_TRUE(dmi.is_read_write_allowed());
    std::uint32_t word;
    std::memcpy(&word, dmi.get_dmi_ptr() + 0x3fffc, 4);
    EXPECT_EQ(word, 0x3f800000u);
    std::uint32_t debug_word = 0;
    trans.set_command(tlm::TLM_READ_COMMAND);
    trans.set_address(0x3fffc);
    trans.set_data_ptr(reinterpret_cast<unsigned char*>(&debug_word));
    trans.set_data_length(4);
    EXPECT_EQ(b.cpu.socket->transport_dbg(trans), 4u);
    EXPECT_EQ(debug_word, 0x3f800000u);
}

// The thesis's 100 landmarks need 46 of the XC5VLX50's 48 RAMB36 for the store.
TEST(EkfEngine, ReportsRamb36OfTheStore) {
    config::Registry reg = registry();
    config::Settings settings(reg);
    RunControl run;
    EkfEngine engine("ekf", settings.section("ekf"), run, MemoryWindow{kDdr2Base, Ddr2::capacity}, kBramBase,
                     kBramSize);
    const auto m = engine.metrics();
    EXPECT_EQ(m["store_bytes"], 4u * 46359u);
    EXPECT_EQ(m["ramb36_needed"], 46u);  // ceil(46359 * 32 / 32768)
}

// A store of 3 + 3 * max_landmarks rows that does not fit EKF_BRAM is a configuration error naming
// both keys and the largest max_landmarks that fits (119 for 256 KiB).
TEST(EkfEngine, StoreThatDoesNotFitBramIsAnInputError) {
    config::Registry reg = registry();
    config::Settings settings(reg);
    settings.set("ekf", "max_landmarks", "120", config::Origin{"s.yaml", 7, 18});
    RunControl run;
    try {
        EkfEngine engine("ekf", settings.section("ekf"), run, MemoryWindow{kDdr2Base, Ddr2::capacity}, kBramBase,
                         kBramSize);
        FAIL() << "accepted a 363-row store in 256 KiB";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("s.yaml:7:18"), std::string::npos) << what;
        EXPECT_NE(what.find("ekf.max_landmarks"), std::string::npos) << what;
        EXPECT_NE(what.find("ekf.sigma"), std::string::npos) << what;
        EXPECT_NE(what.find("is 119"), std::string::npos) << what;
    }
}

// A reset in the middle of an operation drops it (no DONE, no interrupt, no record, registers at
// their power-up values, CAPACITY the scenario's); the next operation matches execute().
TEST(EkfEngine, ResetMidOperationAbandonsItAndTheNextIsAsAfterPowerUp) {
    Bench b("ekf_reset", {{"model", "tlm"}, {"sigma", "ddr2"}});
    const test::RegisterView power_up = test::register_view(*b.engine);
    EXPECT_EQ(power_up.at("CAPACITY"), kCapacity);
    std::mt19937 rng(9);
    b.load(random_store(rng));
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    const EngineCommand predict = random_command(rng, EngineOp::Predict, kCapacity - 3, 0);
    b.start(predict, b.store_addr);
    sc_core::sc_start(sc_core::sc_time(2, sc_core::SC_US));
    ASSERT_EQ(b.status() & 1u, 1u);  // BUSY

    b.engine->reset();
    EXPECT_EQ(test::register_view(*b.engine), power_up);
    EXPECT_FALSE(b.irq);
    sc_core::sc_start(sc_core::sc_time(5, sc_core::SC_MS));  // the abandoned operation drains
    EXPECT_EQ(test::register_view(*b.engine), power_up);
    EXPECT_TRUE(b.engine->operations().empty());
    EXPECT_FALSE(b.irq);

    std::vector<std::uint32_t> expected = random_store(rng);
    b.load(expected);
    b.start(predict, b.store_addr);
    run_until_idle({&b});
    ekf::execute(predict, expected.data());
    EXPECT_EQ(b.status() & 7u, 2u);
    EXPECT_TRUE(b.irq);
    EXPECT_EQ(b.store(), expected);
    EXPECT_EQ(b.engine->operations().size(), 1u);
}

// --- DMA limits (ekf.dma and its keys) -------------------------------------------------------------

// The presets are the documented values, and a key given explicitly wins over the preset.
TEST(EkfEngine, DmaPresetsAndExplicitKeys) {
    Bench piped("ekf_piped", {{"sigma", "ddr2"}});
    Bench simple("ekf_simple", {{"sigma", "ddr2"}, {"dma", "simple"}});
    Bench mixed("ekf_mixed",
                {{"sigma", "ddr2"}, {"dma", "simple"}, {"dma_outstanding", "2"}, {"dma_read_ahead", "256B"}});
    const DmaPort::Limits p = piped.engine->dma.limits(), s = simple.engine->dma.limits(),
                          m = mixed.engine->dma.limits();
    EXPECT_EQ(p.burst_bytes, 64u);
    EXPECT_EQ(p.outstanding, 4u);
    EXPECT_EQ(p.queue_bytes, 2048u);
    EXPECT_EQ(s.burst_bytes, 64u);
    EXPECT_EQ(s.outstanding, 1u);
    EXPECT_EQ(s.queue_bytes, 64u);
    EXPECT_EQ(m.outstanding, 2u);
    EXPECT_EQ(m.queue_bytes, 256u);
    EXPECT_EQ(p.write_queue, DmaPort::kUnlimitedWrites);
    EXPECT_EQ(s.write_queue, 1u);
    EXPECT_EQ(m.write_queue, 1u);
}

// A read-ahead that is not whole lines, or too small for the reads in flight, is an input error at
// the origin of whatever set it.
TEST(EkfEngine, BadDmaLimitsAreInputErrorsAtTheirOrigin) {
    auto error = [](const Keys& keys) {
        config::Registry r = registry();
        config::Settings settings(r);
        int line = 1;
        for (const auto& [k, v] : keys) settings.set("ekf", k, v, config::Origin{"s.yaml", line++, 3});
        RunControl run;
        static int built = 0;
        try {
            EkfEngine e(("ekf_bad" + std::to_string(built++)).c_str(), settings.section("ekf"), run,
                        MemoryWindow{kDdr2Base, Ddr2::capacity}, kBramBase, kBramSize);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    const std::string lines = error({{"dma_read_ahead", "100B"}});
    EXPECT_NE(lines.find("s.yaml:1:3: ekf.dma_read_ahead is 100 B: the read-ahead buffer holds whole 64-byte lines"),
              std::string::npos)
        << lines;
    const std::string room = error({{"dma", "simple"}, {"dma_outstanding", "3"}});
    EXPECT_NE(room.find("s.yaml:1:3: ekf.dma = simple (ekf.dma_read_ahead) is 64 B but ekf.dma_outstanding = 3 "
                        "line reads need 192 B"),
              std::string::npos)
        << room;
    // Out of range: the config layer's own message, at the value's origin.
    config::Registry r = registry();
    config::Settings settings(r);
    try {
        settings.set("ekf", "dma_write_queue", "-1", config::Origin{"s.yaml", 4, 3});
        ADD_FAILURE() << "ekf.dma_write_queue = -1 accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("s.yaml:4:3: value '-1' for 'dma_write_queue' is out of range"),
                  std::string::npos)
            << e.what();
    }
}

// ekf.dma = simple (one line read in flight into a one-line buffer) gives execute()'s store on the
// timed DDR2, one line fetched at a time, and the engine waits longer for its lines than with the
// pipelined read-ahead (4 fetchers, 2 KiB).
TEST(EkfEngine, SimpleDmaGivesTheSameStoreAndStallsMore) {
    Bench piped("ekf_piped", {{"model", "rtl"}, {"sigma", "ddr2"}}, {{"model", "timed"}});
    Bench simple("ekf_simple", {{"model", "rtl"}, {"sigma", "ddr2"}, {"dma", "simple"}}, {{"model", "timed"}});
    const std::vector<Timing> t = run_sequence({&piped, &simple});
    if (HasFailure()) return;
    std::uint64_t piped_stalls = 0, simple_stalls = 0;
    for (std::size_t k = 0; k < t[0].stalls.size(); ++k) {
        piped_stalls += t[0].stalls[k];
        simple_stalls += t[1].stalls[k];
        EXPECT_EQ(t[1].cycles[k] - t[1].stalls[k], t[0].cycles[k] - t[0].stalls[k]) << "op " << k;
    }
    EXPECT_GT(simple_stalls, piped_stalls);
    const auto m = simple.engine->metrics();
    EXPECT_EQ(m["dma"]["preset"], "simple");
    EXPECT_EQ(m["dma"]["outstanding"], 1u);
    EXPECT_EQ(m["out_of_order_reads"], 0u);
}

// ekf.dma_write_queue = 1: the store's line writes go out one in flight at a time on the timed DDR2;
// execute()'s store all the same, and the engine waits longer than with writes posted unlimited.
TEST(EkfEngine, WriteQueueOfOneGivesTheSameStoreAndTakesLonger) {
    Bench piped("ekf_piped", {{"model", "rtl"}, {"sigma", "ddr2"}}, {{"model", "timed"}});
    Bench one("ekf_wq1", {{"model", "rtl"}, {"sigma", "ddr2"}, {"dma_write_queue", "1"}}, {{"model", "timed"}});
    const std::vector<Timing> t = run_sequence({&piped, &one});
    if (HasFailure()) return;
    std::uint64_t piped_cycles = 0, one_cycles = 0;
    for (std::size_t k = 0; k < t[0].cycles.size(); ++k) {
        piped_cycles += t[0].cycles[k];
        one_cycles += t[1].cycles[k];
    }
    EXPECT_GT(one_cycles, piped_cycles);
    const auto m = one.engine->metrics();
    EXPECT_EQ(m["dma"]["write_queue"], 1u);
    EXPECT_EQ(m["dma"]["max_writes_in_flight"], 1u);
    EXPECT_FALSE(piped.engine->metrics()["dma"].contains("write_queue"));
}

namespace {

// A store whose Sigma is symmetric positive definite (diagonally dominant) and rows shaped like the
// firmware's Jacobian: Psi is invertible, so the distances and the best / second-best are exercised.
struct AssociationCase {
    std::vector<std::uint32_t> store;
    ekf::AssocCommand cmd;
};
AssociationCase association_case(std::mt19937& rng) {
    AssociationCase a;
    std::uniform_real_distribution<float> value(-1.0f, 1.0f);
    a.store.assign(ekf::store_words(kCapacity), 0);
    for (std::uint32_t r = 0; r < kCapacity; ++r)
        for (std::uint32_t c = r; c < kCapacity; ++c)
            a.store[ekf::sigma_word(kCapacity, r, c)] = bits(r == c ? 50.0f + 10 * value(rng) : value(rng));
    a.cmd.capacity = kCapacity;
    a.cmd.size = kCapacity;
    a.cmd.q[0] = bits(4.0f);
    a.cmd.q[1] = bits(0.01f);
    a.cmd.q[2] = bits(4.0f);
    for (std::uint32_t i = 0; i < kLandmarks; ++i) {
        ekf::AssocRow row;
        for (int r = 0; r < 2; ++r)
            for (int c : {0, 1, 3, 4}) row.h[r][c] = bits(value(rng));
        row.h[1][2] = bits(-1.0f);
        row.h[2][5] = bits(1.0f);
        for (auto& x : row.nu) x = bits(10 * value(rng));
        row.skip = i == 3;
        a.cmd.rows.push_back(row);
    }
    return a;
}

void expect_association(Bench& b, const ekf::AssocResult& want) {
    EXPECT_FALSE(b.run.stopped()) << b.run.message();
    EXPECT_EQ(b.status() & 7u, 2u) << b.engine->name();  // DONE only
    EXPECT_TRUE(b.irq);
    b.probe.write32(EkfEngine::STATUS, 2);
    const ekf::AssocResult got = b.association_result();
    EXPECT_EQ(got.best_slot, want.best_slot) << b.engine->name();
    EXPECT_EQ(got.best_pi, want.best_pi) << b.engine->name();
    EXPECT_EQ(got.second_slot, want.second_slot) << b.engine->name();
    EXPECT_EQ(got.second_pi, want.second_pi) << b.engine->name();
    for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c) EXPECT_EQ(got.best_psi_inv[k][c], want.best_psi_inv[k][c]) << b.engine->name();
}

}  // namespace

// ASSOCIATE on the device: the Verilated unit and the C++ model give associate()'s results in the
// ASSOC_* registers and leave the store as it was; they take assoc_ideal_cycles() plus their stalls
// (none in block RAM).
void check_association(const std::string& sigma) {
    Bench rtl("assoc_rtl_" + sigma, {{"model", "rtl"}, {"sigma", sigma}}, {{"model", "timed"}});
    Bench tlm("assoc_tlm_" + sigma, {{"model", "tlm"}, {"sigma", sigma}}, {{"model", "timed"}});
    std::mt19937 rng(16);
    const AssociationCase a = association_case(rng);
    const ekf::AssocResult want = ekf::associate(a.cmd, a.store.data());
    ASSERT_NE(want.best_slot, ekf::kAssocNone);
    ASSERT_NE(want.second_slot, ekf::kAssocNone);
    const std::uint64_t ideal = ekf::assoc_ideal_cycles(a.cmd);
    for (Bench* b : {&rtl, &tlm}) b->load(a.store);
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    for (Bench* b : {&rtl, &tlm}) b->start_association(a.cmd, b->store_addr);
    run_until_idle({&rtl, &tlm});
    for (Bench* b : {&rtl, &tlm}) {
        expect_association(*b, want);
        const std::uint32_t cycles = b->probe.read32(EkfEngine::CYCLES);
        const std::uint32_t stalls = b->probe.read32(EkfEngine::STALL_CYCLES);
        EXPECT_EQ(cycles, ideal + stalls) << b->engine->name();
        if (sigma == "bram") {
            EXPECT_EQ(stalls, 0u) << b->engine->name();
        } else {
            EXPECT_GT(stalls, 0u) << b->engine->name();
        }
        EXPECT_EQ(b->store(), a.store) << b->engine->name() << ": ASSOCIATE wrote the store";
        EXPECT_EQ(b->engine->metrics()["per_op"]["associate"]["operations"], 1u);
    }
    if (sigma == "ddr2") {
        EXPECT_EQ(rtl.engine->metrics()["out_of_order_reads"], 0u);  // assoc_store_traffic() is the RTL's order
        EXPECT_LE(tlm.probe.read32(EkfEngine::CYCLES), rtl.probe.read32(EkfEngine::CYCLES));
    }
}

TEST(EkfEngine, AssociateRtlAndTlmMatchTheModelInBram) { check_association("bram"); }
TEST(EkfEngine, AssociateRtlAndTlmMatchTheModelInDdr2) { check_association("ddr2"); }

// A SIZE the unit refuses sets ERROR and leaves the result registers; a row beyond the table is ignored.
TEST(EkfEngine, AssociateRefusalAndRowOutsideTheTable) {
    Bench b("assoc_refusal", {{"model", "tlm"}, {"sigma", "bram"}});
    std::mt19937 rng(3);
    AssociationCase a = association_case(rng);
    b.load(a.store);
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    b.probe.write32(EkfEngine::ASSOC_LOAD, 120);  // ignored, with a warning
    a.cmd.size = 7;                               // not 3 + 3N
    a.cmd.rows.clear();
    b.start_association(a.cmd, b.store_addr);
    run_until_idle({&b});
    EXPECT_EQ(b.status() & 7u, 4u);  // ERROR only
    EXPECT_EQ(b.probe.read32(EkfEngine::ASSOC_BEST), ekf::kAssocNone);
    EXPECT_EQ(b.engine->operations().size(), 0u);
}
