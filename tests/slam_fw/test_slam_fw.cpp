// The SLAM firmware's EKF front-end (firmware/slam/ekf_slam.c, C99) built natively, with the EKF
// engine's exact C++ model (rtl/ekf/ref/ekf_engine_ref, rvp_ekf_engine_ref) as its backend, against the reference
// filter Ekf<float> (rtl/ekf/ref): pose, every landmark, every used Sigma element and every
// outcome must be equal bit for bit, over simulated runs in both parametrisations, with the state
// full, and through the rho = 0 singularity guard.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "rtl/ekf/ref/ekf_assoc_ref.h"
#include "rtl/ekf/ref/ekf_engine_ref.h"
#include "rtl/ekf/ref/camera_measurement.h"
#include "rtl/ekf/ref/ekf.h"
#include "firmware/slam/ekf_slam.h"
#include "tests/ekf/slam_simulator.h"

namespace rvp::ekf {
namespace {

std::uint32_t bits(float v) {
    std::uint32_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

// The backend the firmware's front-end calls: the engine model over the same store.
struct ModelEngine {
    std::vector<std::uint32_t> store;
    std::uint64_t operations = 0, ideal_cycles = 0;
    bool refuse_all = false;  // to check that a refusal reaches the caller

    static int run(void* context, const ekf_slam_engine_command* c) {
        auto* self = static_cast<ModelEngine*>(context);
        if (self->refuse_all) return 1;
        EngineCommand cmd;
        cmd.op = static_cast<EngineOp>(c->op);
        cmd.capacity = c->capacity;
        cmd.size = c->size;
        cmd.slot = c->slot;
        for (int r = 0; r < 3; ++r) {
            for (int k = 0; k < 6; ++k) cmd.m[r][k] = bits(c->m[r][k]);
            for (int k = 0; k < 3; ++k) cmd.psi_inv[r][k] = bits(c->psi_inv[r][k]);
            cmd.nu[r] = bits(c->nu[r]);
        }
        if (!refusal(cmd).empty()) {
            ADD_FAILURE() << "engine refused: " << refusal(cmd);
            return 1;
        }
        execute(cmd, self->store.data());
        ++self->operations;
        self->ideal_cycles += rvp::ekf::ideal_cycles(cmd);
        return 0;
    }
};

ekf_slam_config firmware_config(const EkfParams& p) {
    ekf_slam_config c{};
    c.max_landmarks = static_cast<std::uint32_t>(p.max_landmarks);
    c.parametrisation = p.parametrisation == Parametrisation::Cylindrical ? EKF_SLAM_CYLINDRICAL : EKF_SLAM_CARTESIAN;
    c.gate = float(p.gate);
    c.new_landmark_threshold = float(p.new_landmark_threshold);
    c.k1 = float(p.k1);
    c.k2 = float(p.k2);
    c.k3 = float(p.k3);
    c.k4 = float(p.k4);
    c.sigma_range_mm = float(p.sigma_range_mm);
    c.sigma_bearing_rad = float(p.sigma_bearing_rad);
    c.sigma_height_mm = float(p.sigma_height_mm);
    c.cell_range_mm = float(p.cell_range_mm);
    c.cell_height_mm = float(p.cell_height_mm);
    c.cell_angle_deg = float(p.cell_angle_deg);
    return c;
}

// The parameters as the firmware receives them: float keys (slam_params), so the reference gets
// exactly those values too.
EkfParams float_exact(EkfParams p) {
    for (double* v : {&p.gate, &p.new_landmark_threshold, &p.k1, &p.k2, &p.k3, &p.k4, &p.sigma_range_mm,
                      &p.sigma_bearing_rad, &p.sigma_height_mm, &p.cell_range_mm, &p.cell_height_mm, &p.cell_angle_deg})
        *v = double(float(*v));
    p.landmark_init = LandmarkInit::InverseJacobian;
    return p;
}

OutcomeKind reference_kind(std::uint32_t kind) {
    switch (kind) {
    case EKF_SLAM_MATCHED: return OutcomeKind::Matched;
    case EKF_SLAM_NEW: return OutcomeKind::New;
    case EKF_SLAM_DROPPED_AMBIGUOUS: return OutcomeKind::DroppedAmbiguous;
    case EKF_SLAM_DROPPED_BY_CELL: return OutcomeKind::DroppedByCell;
    case EKF_SLAM_DROPPED_FULL: return OutcomeKind::DroppedFull;
    default: return OutcomeKind::DroppedDegenerate;
    }
}

// The association unit's model (rtl/ekf/ref/ekf_assoc_ref.h, bit-exact with the RTL) as the
// firmware's associator, on the engine's store.
struct ModelAssociator {
    const std::vector<std::uint32_t>* store = nullptr;
    std::vector<ekf_slam_association_row> rows = std::vector<ekf_slam_association_row>(EKF_SLAM_MAX_LANDMARKS);
    std::uint64_t runs = 0, ideal_cycles = 0, with_second = 0;

    static void load_row(void* context, std::uint32_t slot, const ekf_slam_association_row* row) {
        static_cast<ModelAssociator*>(context)->rows.at(slot) = *row;
    }

    static int run(void* context, std::uint32_t capacity, std::uint32_t size, const float q_diag[3],
                   ekf_slam_association_result* result) {
        auto* self = static_cast<ModelAssociator*>(context);
        const std::vector<ekf_slam_association_row>& rows = self->rows;
        AssocCommand cmd;
        cmd.capacity = capacity;
        cmd.size = size;
        for (int k = 0; k < 3; ++k) cmd.q[k] = bits(q_diag[k]);
        for (std::uint32_t i = 0; i < (size - 3) / 3; ++i) {
            AssocRow row;
            std::memcpy(row.h, rows[i].h, sizeof row.h);
            std::memcpy(row.nu, rows[i].nu, sizeof row.nu);
            row.skip = rows[i].skip != 0;
            cmd.rows.push_back(row);
        }
        if (!assoc_refusal(cmd).empty()) {
            ADD_FAILURE() << "association unit refused: " << assoc_refusal(cmd);
            return 1;
        }
        const AssocResult r = associate(cmd, self->store->data());
        result->best = r.best_slot == kAssocNone ? -1 : static_cast<std::int32_t>(r.best_slot);
        result->second = r.second_slot == kAssocNone ? -1 : static_cast<std::int32_t>(r.second_slot);
        std::memcpy(&result->best_pi, &r.best_pi, sizeof(float));
        std::memcpy(&result->second_pi, &r.second_pi, sizeof(float));
        std::memcpy(result->best_psi_inv, r.best_psi_inv, sizeof result->best_psi_inv);
        ++self->runs;
        self->with_second += r.second_slot != kAssocNone;
        self->ideal_cycles += assoc_ideal_cycles(cmd);
        return 0;
    }
};

// Firmware front-end and reference side by side.
class Pair {
public:
    // accelerate: association by the unit's model (slam.accelerate = association).
    explicit Pair(const EkfParams& params, bool accelerate = false) : params_(float_exact(params)), ref_(params_) {
        const ekf_slam_config config = firmware_config(params_);
        engine_.store.assign(ekf_slam_store_words(3u + 3u * config.max_landmarks), 0xDEADBEEFu);
        const char* bad = nullptr;
        const int status = ekf_slam_init(&fw_, &config, engine_.store.data(), {&ModelEngine::run, &engine_}, &bad);
        EXPECT_EQ(status, EKF_SLAM_OK) << (bad ? bad : "");
        associator_.store = &engine_.store;
        if (accelerate)
            ekf_slam_set_associator(&fw_, {&ModelAssociator::load_row, &ModelAssociator::run, &associator_});
    }

    void predict(float u_r, float u_beta) {
        ref_.predict(u_r, u_beta);
        ASSERT_EQ(ekf_slam_predict(&fw_, u_r, u_beta), EKF_SLAM_OK);
    }

    // Returns the number of outcomes that differ (kind, landmark or Pi bits).
    int update(const std::vector<Observation<float>>& zs) {
        const auto ref_out = ref_.update(zs);
        std::vector<ekf_slam_observation> obs;
        for (const auto& z : zs) obs.push_back({z.z_r, z.z_alpha, z.z_z});
        std::vector<ekf_slam_outcome> out(obs.size());
        EXPECT_EQ(ekf_slam_update(&fw_, obs.data(), static_cast<std::uint32_t>(obs.size()), out.data(), nullptr),
                  EKF_SLAM_OK);
        int differ = 0;
        for (std::size_t j = 0; j < obs.size(); ++j) {
            const bool same = reference_kind(out[j].kind) == ref_out[j].kind &&
                              out[j].landmark == ref_out[j].landmark &&
                              bits(out[j].mahalanobis) == bits(ref_out[j].mahalanobis);
            if (!same) {
                ++differ;
                ADD_FAILURE() << "observation " << j << ": firmware " << out[j].kind << "/" << out[j].landmark << "/"
                              << out[j].mahalanobis << ", reference " << outcome_name(ref_out[j].kind) << "/"
                              << ref_out[j].landmark << "/" << ref_out[j].mahalanobis;
            }
            if (out[j].kind == EKF_SLAM_MATCHED) ++matched_per_slot_[out[j].landmark];
        }
        outcomes_ += obs.size();
        return differ;
    }

    // Elements (mean and Sigma over the used n x n) whose bits differ; the first few are reported.
    std::uint64_t state_differences() const {
        std::uint64_t differ = 0;
        if (static_cast<int>(fw_.landmark_count) != ref_.landmark_count()) {
            ADD_FAILURE() << "landmarks: firmware " << fw_.landmark_count << ", reference " << ref_.landmark_count();
            return 1;
        }
        const std::uint32_t n = ekf_slam_state_size(&fw_);
        for (std::uint32_t i = 0; i < n; ++i)
            if (bits(ekf_slam_mean(&fw_, i)) != bits(ref_.mean(static_cast<int>(i)))) {
                if (differ++ < 5)
                    ADD_FAILURE() << "mu[" << i << "]: firmware " << ekf_slam_mean(&fw_, i) << ", reference "
                                  << ref_.mean(static_cast<int>(i));
            }
        for (std::uint32_t r = 0; r < n; ++r)
            for (std::uint32_t c = 0; c < n; ++c)
                if (bits(ekf_slam_sigma(&fw_, r, c)) !=
                    bits(ref_.covariance(static_cast<int>(r), static_cast<int>(c)))) {
                    if (differ++ < 5)
                        ADD_FAILURE() << "Sigma(" << r << ", " << c << "): firmware " << ekf_slam_sigma(&fw_, r, c)
                                      << ", reference " << ref_.covariance(static_cast<int>(r), static_cast<int>(c));
                }
        return differ;
    }

    void expect_same_stats() const {
        const UpdateStats& s = ref_.stats();
        EXPECT_EQ(fw_.stats.matched, s.matched);
        EXPECT_EQ(fw_.stats.added, s.added);
        EXPECT_EQ(fw_.stats.dropped_ambiguous, s.dropped_ambiguous);
        EXPECT_EQ(fw_.stats.dropped_by_cell, s.dropped_by_cell);
        EXPECT_EQ(fw_.stats.dropped_full, s.dropped_full);
        EXPECT_EQ(fw_.stats.dropped_degenerate, s.dropped_degenerate);
        for (std::uint32_t slot = 0; slot < fw_.landmark_count; ++slot)
            EXPECT_EQ(fw_.updates[slot], matched_per_slot_[slot]) << "slot " << slot;
    }

    const ekf_slam& fw() const { return fw_; }
    const Ekf<float>& ref() const { return ref_; }
    const ModelEngine& engine() const { return engine_; }
    const ModelAssociator& associator() const { return associator_; }
    std::uint64_t outcomes() const { return outcomes_; }

private:
    EkfParams params_;
    Ekf<float> ref_;
    ModelEngine engine_;
    ModelAssociator associator_;
    ekf_slam fw_{};
    std::uint32_t matched_per_slot_[EKF_SLAM_MAX_LANDMARKS] = {};
    std::uint64_t outcomes_ = 0;
};

std::vector<Observation<float>> to_float(const std::vector<Observation<double>>& zs) {
    std::vector<Observation<float>> out;
    for (const auto& z : zs) out.push_back({float(z.z_r), float(z.z_alpha), float(z.z_z)});
    return out;
}

struct RunSummary {
    std::uint64_t state_differences = 0;
    int outcome_differences = 0;
    std::uint64_t outcomes = 0;
    int landmarks = 0;
    UpdateStats stats;
    std::uint64_t unit_runs = 0, unit_cycles = 0, unit_with_second = 0;
};

// A seeded loop of `steps` keyframes round a textured square room (the robot circles and comes back
// to its start: re-observations and loop closure), compared after every keyframe.
RunSummary run_loop(const EkfParams& params, std::uint32_t seed, int steps, int per_wall, double step_mm,
                    bool accelerate = false) {
    const auto world = test::room_landmarks({0, 1000, 0}, 2600, per_wall, 450, seed);
    test::SlamSimulator sim(world, float_exact(params), seed + 17u);
    Pair pair(params, accelerate);
    RunSummary sum;
    sum.outcome_differences += pair.update(to_float(sim.observe(nullptr)));
    sum.state_differences += pair.state_differences();
    const double turn = 2 * 3.14159265358979323846 * step_mm / (2 * 3.14159265358979323846 * 1000.0);
    for (int t = 0; t < steps && sum.state_differences == 0 && sum.outcome_differences == 0; ++t) {
        const test::SimStep s = sim.step(step_mm, turn);
        pair.predict(float(s.odometry_u_r), float(s.odometry_u_beta));
        sum.state_differences += pair.state_differences();
        sum.outcome_differences += pair.update(to_float(s.observations));
        sum.state_differences += pair.state_differences();
    }
    pair.expect_same_stats();
    sum.outcomes = pair.outcomes();
    sum.landmarks = pair.ref().landmark_count();
    sum.stats = pair.ref().stats();
    sum.unit_runs = pair.associator().runs;
    sum.unit_cycles = pair.associator().ideal_cycles;
    sum.unit_with_second = pair.associator().with_second;
    std::printf(
        "loop %s seed %u: %llu observations, %d landmarks, matched %llu new %llu ambiguous %llu cell %llu "
        "full %llu degenerate %llu; engine %llu ops, %llu ideal cycles; differences %llu state, %d outcomes\n",
        parametrisation_name(params.parametrisation), seed, (unsigned long long)sum.outcomes, sum.landmarks,
        (unsigned long long)sum.stats.matched, (unsigned long long)sum.stats.added,
        (unsigned long long)sum.stats.dropped_ambiguous, (unsigned long long)sum.stats.dropped_by_cell,
        (unsigned long long)sum.stats.dropped_full, (unsigned long long)sum.stats.dropped_degenerate,
        (unsigned long long)pair.engine().operations, (unsigned long long)pair.engine().ideal_cycles,
        (unsigned long long)sum.state_differences, sum.outcome_differences);
    return sum;
}

class SlamFrontEnd : public ::testing::TestWithParam<Parametrisation> {};

TEST_P(SlamFrontEnd, SimulatedLoopsEqualReferenceBitForBit) {
    EkfParams params;
    params.parametrisation = GetParam();
    for (std::uint32_t seed : {3u, 11u, 29u}) {
        const RunSummary s = run_loop(params, seed, 160, 8, 40.0);
        EXPECT_EQ(s.state_differences, 0u) << "seed " << seed;
        EXPECT_EQ(s.outcome_differences, 0) << "seed " << seed;
        // The run must exercise association: re-observations matched, new landmarks, a loop.
        EXPECT_GT(s.stats.matched, 500u) << "seed " << seed;
        EXPECT_GE(s.landmarks, 15) << "seed " << seed;
        EXPECT_EQ(s.stats.dropped_full, 0u);
    }
}

// slam.accelerate = association: the unit's model decides every association; decisions (kind,
// landmark, Pi bits) and the whole state must stay those of the reference, i.e. of the software path.
TEST_P(SlamFrontEnd, AcceleratedAssociationEqualsReferenceBitForBit) {
    EkfParams params;
    params.parametrisation = GetParam();
    for (std::uint32_t seed : {3u, 11u}) {
        const RunSummary s = run_loop(params, seed, 160, 8, 40.0, true);
        EXPECT_EQ(s.state_differences, 0u) << "seed " << seed;
        EXPECT_EQ(s.outcome_differences, 0) << "seed " << seed;
        EXPECT_GT(s.stats.matched, 500u) << "seed " << seed;
        EXPECT_EQ(s.unit_runs, s.outcomes);  // one run per observation
        EXPECT_GT(s.unit_with_second, s.unit_runs / 2) << "seed " << seed;
        std::printf("association unit: %llu runs, %llu ideal cycles (%.1f us per observation at 100 MHz)\n",
                    (unsigned long long)s.unit_runs, (unsigned long long)s.unit_cycles,
                    s.unit_runs ? 1e-2 * double(s.unit_cycles) / double(s.unit_runs) : 0.0);
    }
}

TEST_P(SlamFrontEnd, StateFullDropsAreCountedAndStayBitExact) {
    // Fewer slots than landmarks in view: new ones are refused once N = max_landmarks.
    EkfParams params;
    params.parametrisation = GetParam();
    params.max_landmarks = 12;
    const RunSummary s = run_loop(params, 5u, 80, 10, 40.0);
    EXPECT_EQ(s.state_differences, 0u);
    EXPECT_EQ(s.outcome_differences, 0);
    EXPECT_EQ(s.landmarks, 12);
    EXPECT_GT(s.stats.dropped_full, 0u);
}

TEST_P(SlamFrontEnd, FullCapacityOf100LandmarksStaysBitExact) {
    // N at the firmware's maximum (state 303 = the EKF_BRAM store): a room with more landmarks than
    // slots, short so the O(n^2) comparison after every step stays quick.
    EkfParams params;
    params.parametrisation = GetParam();
    params.max_landmarks = 100;
    const auto world = test::room_landmarks({0, 1000, 0}, 2600, 40, 300, 41u);
    test::SlamSimulator sim(world, float_exact(params), 43u, test::SensorModel{1.2, 300, 6000});
    Pair pair(params);
    int outcome_differences = pair.update(to_float(sim.observe(nullptr)));
    for (int t = 0; t < 40 && pair.fw().landmark_count < 100u; ++t) {
        const test::SimStep s = sim.step(30, 0.08);
        pair.predict(float(s.odometry_u_r), float(s.odometry_u_beta));
        outcome_differences += pair.update(to_float(s.observations));
    }
    for (int t = 0; t < 3; ++t) {
        const test::SimStep s = sim.step(30, 0.08);
        pair.predict(float(s.odometry_u_r), float(s.odometry_u_beta));
        outcome_differences += pair.update(to_float(s.observations));
    }
    EXPECT_EQ(pair.state_differences(), 0u);
    EXPECT_EQ(outcome_differences, 0);
    EXPECT_EQ(pair.fw().landmark_count, 100u);
    EXPECT_GT(pair.fw().stats.dropped_full, 0u);
    pair.expect_same_stats();
}

TEST_P(SlamFrontEnd, SingularityGuardAtRhoZeroMatchesReference) {
    EkfParams params;
    params.parametrisation = GetParam();
    Pair pair(params);
    const std::vector<Observation<float>> zs = {
        {1500.0f, 0.1f, 200.0f}, {2200.0f, -0.2f, -100.0f}, {1800.0f, 0.3f, 0.0f}};
    pair.update(zs);
    // Turning on the spot at the origin: the new radius is 0, the guard keeps r_alpha and uses G = I.
    pair.predict(0.0f, 0.1f);
    EXPECT_EQ(pair.state_differences(), 0u);
    EXPECT_EQ(ekf_slam_mean(&pair.fw(), 0), 0.0f);
    // With landmark cross terms in Sigma_RL now: out and back along the same heading, so the new
    // radius is (within rounding) 0 again.
    EXPECT_EQ(pair.update(zs), 0);
    pair.predict(100.0f, 0.0f);
    pair.predict(-100.0f, 0.05f);
    EXPECT_LT(ekf_slam_mean(&pair.fw(), 0), 1e-3f);
    EXPECT_EQ(pair.state_differences(), 0u);
    EXPECT_EQ(pair.update(zs), 0);
    EXPECT_EQ(pair.state_differences(), 0u);
    pair.expect_same_stats();
}

TEST_P(SlamFrontEnd, DegenerateObservationAtTheRobotIsDropped) {
    // z_r = 0 puts the candidate on the robot; cylindrical with the robot at the origin: k_r = 0.
    EkfParams params;
    params.parametrisation = GetParam();
    Pair pair(params);
    EXPECT_EQ(pair.update({{0.0f, 0.0f, 100.0f}, {1000.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}}), 0);
    pair.predict(1000.0f, 0.0f);  // onto the landmark at 1000 mm: its bearing is undefined
    EXPECT_EQ(pair.update({{0.0f, 0.0f, 0.0f}, {10.0f, 0.5f, 0.0f}}), 0);
    EXPECT_EQ(pair.state_differences(), 0u);
    pair.expect_same_stats();
    if (GetParam() == Parametrisation::Cylindrical) {
        EXPECT_GT(pair.fw().stats.dropped_degenerate, 0u);
    }
}

INSTANTIATE_TEST_SUITE_P(Parametrisations, SlamFrontEnd,
                         ::testing::Values(Parametrisation::Cylindrical, Parametrisation::Cartesian),
                         [](const auto& info) { return std::string(parametrisation_name(info.param)); });

TEST(SlamFrontEndInput, BadInputIsRefusedBeforeTheStateChanges) {
    EkfParams params;
    Pair pair(params);
    pair.update({{1500.0f, 0.1f, 200.0f}});
    ekf_slam& fw = const_cast<ekf_slam&>(pair.fw());
    const std::vector<std::uint32_t> before = pair.engine().store;
    EXPECT_EQ(ekf_slam_predict(&fw, std::numeric_limits<float>::quiet_NaN(), 0.0f), EKF_SLAM_ERR_INPUT);
    EXPECT_EQ(ekf_slam_predict(&fw, 10.0f, std::numeric_limits<float>::infinity()), EKF_SLAM_ERR_INPUT);
    const ekf_slam_observation bad[3] = {{1000.0f, 0.0f, 0.0f}, {2000.0f, 0.1f, 0.0f}, {-1.0f, 0.0f, 0.0f}};
    ekf_slam_outcome out[3];
    std::uint32_t bad_index = 99;
    EXPECT_EQ(ekf_slam_update(&fw, bad, 3, out, &bad_index), EKF_SLAM_ERR_INPUT);
    EXPECT_EQ(bad_index, 2u);
    EXPECT_EQ(pair.engine().store, before);
    EXPECT_EQ(fw.landmark_count, 1u);
}

TEST(SlamFrontEndInput, ConfigOutOfRangeNamesTheField) {
    const ekf_slam_config good = firmware_config(float_exact(EkfParams{}));
    std::vector<std::uint32_t> store(ekf_slam_store_words(303));
    ModelEngine engine;
    struct Case {
        const char* field;
        void (*spoil)(ekf_slam_config&);
    };
    const Case cases[] = {
        {"max_landmarks", [](ekf_slam_config& c) { c.max_landmarks = 0; }},
        {"max_landmarks", [](ekf_slam_config& c) { c.max_landmarks = EKF_SLAM_MAX_LANDMARKS + 1; }},
        {"parametrisation", [](ekf_slam_config& c) { c.parametrisation = 2; }},
        {"gate", [](ekf_slam_config& c) { c.gate = 30.0f; }},
        {"gate", [](ekf_slam_config& c) { c.new_landmark_threshold = std::numeric_limits<float>::infinity(); }},
        {"k1", [](ekf_slam_config& c) { c.k3 = -1.0f; }},
        {"sigma_range_mm", [](ekf_slam_config& c) { c.sigma_bearing_rad = 0.0f; }},
        {"cell_angle_deg", [](ekf_slam_config& c) { c.cell_angle_deg = 400.0f; }},
    };
    for (const Case& k : cases) {
        ekf_slam_config c = good;
        k.spoil(c);
        ekf_slam fw{};
        const char* bad = nullptr;
        EXPECT_EQ(ekf_slam_init(&fw, &c, store.data(), {&ModelEngine::run, &engine}, &bad), EKF_SLAM_ERR_CONFIG);
        ASSERT_NE(bad, nullptr);
        EXPECT_NE(std::string(bad).find(k.field), std::string::npos) << bad;
    }
    ekf_slam fw{};
    EXPECT_EQ(ekf_slam_init(&fw, &good, store.data(), {&ModelEngine::run, &engine}, nullptr), EKF_SLAM_OK);
}

TEST(SlamFrontEndInput, EngineRefusalReachesTheCaller) {
    Pair pair(EkfParams{});
    ekf_slam& fw = const_cast<ekf_slam&>(pair.fw());
    static_cast<ModelEngine*>(fw.engine.context)->refuse_all = true;
    EXPECT_EQ(ekf_slam_predict(&fw, 10.0f, 0.0f), EKF_SLAM_ERR_ENGINE);
    const ekf_slam_observation z = {1500.0f, 0.0f, 0.0f};
    ekf_slam_outcome out;
    EXPECT_EQ(ekf_slam_update(&fw, &z, 1, &out, nullptr), EKF_SLAM_ERR_ENGINE);
}

TEST(SlamFrontEndHelpers, StoreLayoutEqualsTheEngines) {
    for (std::uint32_t d : {3u, 6u, 33u, 303u}) {
        EXPECT_EQ(ekf_slam_store_words(d), store_words(d));
        for (std::uint32_t r = 0; r < d; r += (d > 40 ? 7 : 1))
            for (std::uint32_t c = 0; c < d; c += (d > 40 ? 5 : 1))
                ASSERT_EQ(ekf_slam_sigma_word(d, r, c), sigma_word(d, r, c)) << d << " " << r << " " << c;
    }
    EXPECT_EQ(ekf_slam_store_words(303) * 4u, 185436u);
}

TEST(SlamFrontEndHelpers, WrapAngleAndCameraPointEqualReference) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> angle(-40.0f, 40.0f), coord(-3000.0f, 3000.0f), depth(100.0f, 6000.0f);
    const float edges[] = {kPi<float>, -kPi<float>, 2 * kPi<float>, -2 * kPi<float>, 3 * kPi<float>, 0.0f, -0.0f};
    for (float a : edges) EXPECT_EQ(bits(ekf_slam_wrap_angle(a)), bits(wrap_angle(a))) << a;
    const CameraMount mount{float(85.5), float(-59.5), float(210.25)};
    for (int i = 0; i < 20000; ++i) {
        const float a = angle(rng);
        ASSERT_EQ(bits(ekf_slam_wrap_angle(a)), bits(wrap_angle(a))) << a;
        const CameraPoint<float> p{coord(rng), coord(rng), depth(rng)};
        const Observation<float> ref = camera_point_to_observation(p, mount);
        const ekf_slam_observation fw = ekf_slam_camera_point_to_observation(
            p.x, p.y, p.z, float(mount.forward_mm), float(mount.left_mm), float(mount.height_mm));
        ASSERT_EQ(bits(fw.z_r), bits(ref.z_r));
        ASSERT_EQ(bits(fw.z_alpha), bits(ref.z_alpha));
        ASSERT_EQ(bits(fw.z_z), bits(ref.z_z));
    }
}

}  // namespace
}  // namespace rvp::ekf
