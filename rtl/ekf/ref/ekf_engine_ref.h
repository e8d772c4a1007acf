// EKF engine: the O(n^2)/O(n) loops of rtl/ekf/ref/ekf.cpp over a packed state store, as the
// Verilog engine (rtl/ekf/verilog) performs them: its float units, operation order, cycle count and
// store traffic. Plain C++17; the SystemC device and the firmware tests link it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rvp::ekf {

enum class EngineOp : std::uint32_t { Predict = 0, AddLandmark = 1, Update = 2 };

// One operation as latched at START; every float is a binary32 bit pattern.
struct EngineCommand {
    EngineOp op = EngineOp::Predict;
    std::uint32_t capacity = 3, size = 3, slot = 0;
    std::uint32_t m[3][6] = {};        // G / Jr in cols 0..2 (PREDICT, ADD_LANDMARK); h (UPDATE)
    std::uint32_t psi_inv[3][3] = {};  // UPDATE
    std::uint32_t nu[3] = {};          // UPDATE
};

// Rows of the engine's pht/K RAMs: SIZE above this is refused.
constexpr std::uint32_t kEngineMaxSize = 303;
// Largest CAPACITY: keeps every store word index inside 32 bits.
constexpr std::uint32_t kEngineMaxCapacity = 65535;
// Outstanding reads (requested, not yet consumed) the engine keeps.
constexpr std::uint32_t kEngineReadCredits = 64;

// Word of Sigma(r, c) in the store (upper triangle packed by rows after the mean).
std::uint32_t sigma_word(std::uint32_t capacity, std::uint32_t r, std::uint32_t c);
// Words of a store laid out for `capacity` rows: capacity + capacity * (capacity + 1) / 2.
std::uint32_t store_words(std::uint32_t capacity);
// "" when CAPACITY and SIZE describe a store the engine and the association unit can use, else why,
// naming the register.
std::string store_shape_refusal(std::uint32_t capacity, std::uint32_t size);
// "" when the engine accepts the command, else why, naming the register.
std::string refusal(const EngineCommand& cmd);

// The engine's float units (bit-exact with the RTL). IEEE binary32, round to nearest even, with:
// subnormal inputs read as zero of their sign; a result that would be subnormal becomes zero of its
// sign (after rounding: a result rounding up to 2^-126 stays normal); any NaN input, inf - inf and
// inf * 0 give the quiet NaN 0x7FC00000; infinities and overflow otherwise as IEEE.
constexpr std::uint32_t kCanonicalNan = 0x7FC00000u;
std::uint32_t f32_add(std::uint32_t a, std::uint32_t b);
std::uint32_t f32_sub(std::uint32_t a, std::uint32_t b);
std::uint32_t f32_mul(std::uint32_t a, std::uint32_t b);
// The association unit's divider (rtl/ekf/verilog/ekf_fp_div.v), the same rules; x / 0 is inf of
// the sign, 0 / 0 and inf / inf the quiet NaN.
std::uint32_t f32_div(std::uint32_t a, std::uint32_t b);

// Performs the operation on `store` (store_words(capacity) words). The command must be accepted
// (refusal() == ""); throws std::invalid_argument otherwise.
void execute(const EngineCommand& cmd, std::uint32_t* store);

// Pipeline depth of the RTL from issuing an element to presenting its write, in clocks.
constexpr std::uint64_t kEnginePipelineClocks = 16;
// Clocks from START to the last write accepted with a memory that accepts every request and answers
// every read the next clock (STATUS.BUSY clocks). 0 for a refused command.
std::uint64_t ideal_cycles(const EngineCommand& cmd);

struct StoreSpan {
    std::uint32_t first_word, words;
    bool write;
};
// Contiguous word runs the operation reads and writes, group by group in the RTL's order (a group:
// one column of PREDICT / ADD_LANDMARK, one row of UPDATE's steps; its reads, then its writes; the RTL's
// reads run up to kEngineReadCredits words ahead of its writes), adjacent runs of the same kind merged.
std::vector<StoreSpan> store_traffic(const EngineCommand& cmd);

}  // namespace rvp::ekf
