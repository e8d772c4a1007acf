// The association unit: its divider against the host's IEEE division, the Verilated unit against
// the C++ model (associate(): the firmware's operation order in the engine's float units) on random
// landmark sets, bit for bit, with the cycle formula (ideal memory: cycles == assoc_ideal_cycles,
// no stall; random latencies and refusals: cycles == ideal + stall, the same results), refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "rtl/ekf/ref/ekf_assoc_ref.h"
#include "rtl/ekf/rtl_model/ekf_assoc_rtl.h"
#include "rtl/ekf/rtl_model/ekf_rtl_memory.h"

namespace rvp::ekf {
namespace {

std::uint32_t bits_of(float f) {
    std::uint32_t b;
    std::memcpy(&b, &f, sizeof b);
    return b;
}
float float_of(std::uint32_t b) {
    float f;
    std::memcpy(&f, &b, sizeof f);
    return f;
}
bool normal(float f) { return std::isnormal(f); }

TEST(EkfAssocDivider, EqualsIeeeDivisionForNormalResults) {
    // The host divides in IEEE binary32 with round to nearest even: for normal operands and a
    // normal quotient the flush-to-zero rules do not apply, so the bits must agree.
    std::mt19937_64 rng(5);
    int compared = 0;
    for (int i = 0; i < 2'000'000; ++i) {
        const float a = float_of(static_cast<std::uint32_t>(rng())), b = float_of(static_cast<std::uint32_t>(rng()));
        const volatile float q = a / b;  // volatile: computed at run time in binary32
        if (!normal(a) || !normal(b) || !normal(q)) continue;
        ++compared;
        ASSERT_EQ(f32_div(bits_of(a), bits_of(b)), bits_of(q)) << a << " / " << b;
    }
    EXPECT_GT(compared, 500'000);
    EXPECT_EQ(f32_div(bits_of(1.0f), 0), 0x7F800000u);
    EXPECT_EQ(f32_div(0, 0), kCanonicalNan);
    EXPECT_EQ(f32_div(0x7F800000u, 0xFF800000u), kCanonicalNan);
    EXPECT_EQ(f32_div(bits_of(-3.0f), 0x7F800000u), 0x80000000u);
    // 2^-126 / (1 + 2^-23): just below the smallest normal, flushed; 2^-125 / 2 is exact.
    EXPECT_EQ(f32_div(0x00800000u, 0x3F800001u), 0u);
    EXPECT_EQ(f32_div(0x01000000u, bits_of(2.0f)), 0x00800000u);
}

// A store of `capacity` rows whose used block is a symmetric positive definite covariance of the
// magnitudes the filter holds (mm^2 for positions, rad^2 for angles), and one table row per
// landmark shaped like the firmware's Jacobian (h[1][2] = -1, h[2][5] = 1, the rest of rows 0-1
// in columns 0, 1, 3, 4), some rows skipped.
struct RandomSet {
    AssocCommand cmd;
    std::vector<std::uint32_t> store;
};

RandomSet random_set(std::mt19937_64& rng, std::uint32_t capacity, std::uint32_t landmarks) {
    RandomSet s;
    s.cmd.capacity = capacity;
    s.cmd.size = 3 + 3 * landmarks;
    s.cmd.q[0] = bits_of(100.0f);
    s.cmd.q[1] = bits_of(1e-4f);
    s.cmd.q[2] = bits_of(25.0f);
    s.store.assign(store_words(capacity), 0);
    const std::uint32_t n = s.cmd.size;
    std::normal_distribution<double> normal01(0, 1);
    const auto scale = [](std::uint32_t i) { return i % 3 == 1 ? 0.02 : 30.0; };  // rad or mm
    std::vector<double> l(static_cast<std::size_t>(n) * n);
    for (auto& v : l) v = normal01(rng);
    for (std::uint32_t r = 0; r < n; ++r)
        for (std::uint32_t c = r; c < n; ++c) {
            double acc = r == c ? 1.0 : 0.0;
            for (std::uint32_t k = 0; k < n; ++k) acc += 0.3 * l[r * n + k] * l[c * n + k];
            s.store[sigma_word(capacity, r, c)] = bits_of(static_cast<float>(acc * scale(r) * scale(c)));
        }
    std::uniform_real_distribution<float> unit(-1, 1);
    for (std::uint32_t i = 0; i < landmarks; ++i) {
        AssocRow row;
        for (int r = 0; r < 2; ++r)
            for (int c : {0, 1, 3, 4}) row.h[r][c] = bits_of(unit(rng) * (r == 0 ? 1.0f : 1e-3f) * (c == 1 ? 2000 : 1));
        row.h[1][2] = bits_of(-1.0f);
        row.h[2][5] = bits_of(1.0f);
        row.nu[0] = bits_of(unit(rng) * 40);
        row.nu[1] = bits_of(unit(rng) * 0.05f);
        row.nu[2] = bits_of(unit(rng) * 40);
        row.skip = rng() % 10 == 0;
        s.cmd.rows.push_back(row);
    }
    return s;
}

void expect_same(const AssocResult& rtl, const AssocResult& model, int set) {
    EXPECT_EQ(rtl.best_slot, model.best_slot) << "set " << set;
    EXPECT_EQ(rtl.best_pi, model.best_pi) << "set " << set;
    EXPECT_EQ(rtl.second_slot, model.second_slot) << "set " << set;
    EXPECT_EQ(rtl.second_pi, model.second_pi) << "set " << set;
    if (model.best_slot == kAssocNone) return;
    for (int k = 0; k < 3; ++k)
        for (int b = 0; b < 3; ++b) {
            EXPECT_EQ(rtl.best_psi_inv[k][b], model.best_psi_inv[k][b]) << "set " << set;
        }
}

TEST(EkfAssocRtl, EqualsTheModelAndTheCycleFormulaOnRandomSets) {
    std::mt19937_64 rng(16);
    EkfAssocRtl rtl;
    int with_best = 0, with_second = 0;
    for (int set = 0; set < 60; ++set) {
        const std::uint32_t max_landmarks = set < 2 ? 100 : 1 + static_cast<std::uint32_t>(rng() % 30);
        const std::uint32_t landmarks = set == 2 ? 0 : static_cast<std::uint32_t>(rng() % (max_landmarks + 1));
        RandomSet s = random_set(rng, 3 + 3 * max_landmarks, landmarks);
        const AssocResult model = associate(s.cmd, s.store.data());
        with_best += model.best_slot != kAssocNone;
        with_second += model.second_slot != kAssocNone;

        StoreMemory ideal(s.store);
        rtl.start(s.cmd);
        ASSERT_FALSE(rtl.error());
        const EkfRtlBatch batch = rtl.run(10'000'000, ideal);
        ASSERT_TRUE(batch.done);
        EXPECT_EQ(batch.cycles, assoc_ideal_cycles(s.cmd)) << "set " << set << " N " << landmarks;
        EXPECT_EQ(batch.stall_cycles, 0u);
        expect_same(rtl.result(), model, set);

        // A slow memory: the same results, each extra clock a stall.
        StoreMemory slow(s.store, {0.3, 0, 1, 12}, static_cast<std::uint64_t>(set));
        rtl.start(s.cmd);
        const EkfRtlBatch late = rtl.run(10'000'000, slow);
        ASSERT_TRUE(late.done);
        EXPECT_EQ(late.cycles, assoc_ideal_cycles(s.cmd) + late.stall_cycles) << "set " << set;
        expect_same(rtl.result(), model, set);
        std::uint64_t words = 0;
        for (const StoreSpan& span : assoc_store_traffic(s.cmd)) words += span.words;
        EXPECT_EQ(slow.reads(), words);
    }
    // The sets exercise the comparisons (not all skipped or singular).
    EXPECT_GT(with_best, 40);
    EXPECT_GT(with_second, 30);
}

TEST(EkfAssocRtl, RefusesWhatTheModelRefuses) {
    EkfAssocRtl rtl;
    AssocCommand bad;
    bad.capacity = 12;
    bad.size = 7;  // not 3 + 3N
    EXPECT_NE(assoc_refusal(bad), "");
    rtl.start(bad);
    EXPECT_TRUE(rtl.error());
    EXPECT_FALSE(rtl.busy());
    bad.capacity = 3 + 3 * 120;
    bad.size = 3 + 3 * 101;  // more landmarks than table rows
    EXPECT_NE(assoc_refusal(bad), "");
    rtl.start(bad);
    EXPECT_TRUE(rtl.error());
    EXPECT_EQ(assoc_ideal_cycles(bad), 0u);
    EXPECT_THROW(associate(bad, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace rvp::ekf
