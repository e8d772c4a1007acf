// Association unit (rtl/ekf/verilog/ekf_assoc.v): for one observation, the squared Mahalanobis
// distance to every landmark of the state store, in the order of firmware/slam/ekf_slam.c
// (innovation_covariance, invert_symmetric3, mahalanobis, the argmin with ties to the lower slot),
// with the engine's float units (f32_add, f32_mul, f32_div); the best and second-best landmark and
// the best one's Psi^-1. The expected measurement, its Jacobian h and the innovation nu stay the
// firmware's (sinf, cosf, atan2f of its libm): it writes them as one table row per landmark.
// Plain C++17: the SystemC device's TLM mode and the tests link it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rtl/ekf/ref/ekf_engine_ref.h"

namespace rvp::ekf {

constexpr std::uint32_t kAssocMaxLandmarks = 100;  // table rows
constexpr std::uint32_t kAssocNone = 0xFFFFFFFFu;  // no landmark
constexpr std::uint32_t kAssocRowStride = 32;      // table words per row (22 used)
constexpr std::uint32_t kAssocRowWords = 22;       // h (18), nu (3), flags (bit 0: skip)

struct AssocRow {
    std::uint32_t h[3][6] = {};
    std::uint32_t nu[3] = {};
    bool skip = false;  // the firmware's prediction was degenerate
};

struct AssocCommand {
    std::uint32_t capacity = 3, size = 3;  // as the engine's: N = (size - 3) / 3 landmarks
    std::uint32_t q[3] = {};               // Q diagonal
    std::vector<AssocRow> rows;            // at least N
};

struct AssocResult {
    std::uint32_t best_slot = kAssocNone, best_pi = 0x7F800000u;
    std::uint32_t second_slot = kAssocNone, second_pi = 0x7F800000u;
    std::uint32_t best_psi_inv[3][3] = {};  // zero when there is no best
};

// "" when the unit accepts the command, else why, naming the register.
std::string assoc_refusal(const AssocCommand& cmd);
// The unit's results on `store` (store_words(capacity) words). Throws std::invalid_argument for a
// refused command.
AssocResult associate(const AssocCommand& cmd, const std::uint32_t* store);

// Clocks of one landmark's microprogram (RUN phase): the issue schedule of ekf_assoc.v's program.
std::uint64_t assoc_program_clocks();
// Clocks from START to DONE with a memory that answers every read the next clock:
// 1 with no landmark, else 8 (robot block) + N (23 (table and store words) + assoc_program_clocks()) + 1.
std::uint64_t assoc_ideal_cycles(const AssocCommand& cmd);
// The store words the unit reads, in its order (no writes).
std::vector<StoreSpan> assoc_store_traffic(const AssocCommand& cmd);

}  // namespace rvp::ekf
