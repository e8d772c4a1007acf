#include "rtl/ekf/ref/ekf_engine_ref.h"

#include <stdexcept>

namespace rvp::ekf {
namespace {

constexpr std::uint32_t kSign = 0x80000000u;
constexpr std::uint32_t kInf = 0x7F800000u;

std::uint32_t exponent_of(std::uint32_t x) { return (x >> 23) & 0xFFu; }
std::uint32_t fraction_of(std::uint32_t x) { return x & 0x7FFFFFu; }
bool is_nan(std::uint32_t x) { return exponent_of(x) == 0xFF && fraction_of(x) != 0; }
bool is_inf(std::uint32_t x) { return exponent_of(x) == 0xFF && fraction_of(x) == 0; }
// Zero or subnormal: both read as zero of their sign.
bool is_zero(std::uint32_t x) { return exponent_of(x) == 0; }

int leading_bit(std::uint64_t v) { return 63 - __builtin_clzll(v); }

// Rounds sign * sig * 2^scale (sig != 0; its bit 0 may be a sticky bit far below the rounding
// point) to binary32, nearest even, flushing a subnormal result to zero of the sign.
std::uint32_t round_pack(std::uint32_t sign, std::uint64_t sig, int scale) {
    const int top = leading_bit(sig);
    int biased = top + scale + 127;
    if (biased < 0) return sign;  // below 2^-127: cannot round up to 2^-126
    // Normal results keep 24 bits; at biased 0 the quantum is that of the subnormals (2^-149).
    const int shift = biased >= 1 ? top - 23 : top - 22;
    std::uint64_t kept;
    if (shift <= 0) {
        kept = sig << -shift;
    } else {
        kept = sig >> shift;
        const std::uint64_t rest = sig & ((std::uint64_t{1} << shift) - 1);
        const std::uint64_t half = std::uint64_t{1} << (shift - 1);
        if (rest > half || (rest == half && (kept & 1))) ++kept;
    }
    if (biased == 0) return kept == (std::uint64_t{1} << 23) ? (sign | 0x00800000u) : sign;
    if (kept == (std::uint64_t{1} << 24)) {
        kept >>= 1;
        ++biased;
    }
    if (biased >= 255) return sign | kInf;
    return sign | (static_cast<std::uint32_t>(biased) << 23) | (static_cast<std::uint32_t>(kept) & 0x7FFFFFu);
}

}  // namespace

std::uint32_t f32_add(std::uint32_t a, std::uint32_t b) {
    if (is_nan(a) || is_nan(b)) return kCanonicalNan;
    const std::uint32_t sa = a & kSign, sb = b & kSign;
    if (is_inf(a) || is_inf(b)) {
        if (is_inf(a) && is_inf(b)) return sa == sb ? a : kCanonicalNan;
        return is_inf(a) ? a : b;
    }
    if (is_zero(a) && is_zero(b)) return sa & sb;  // -0 only from -0 + -0
    if (is_zero(a)) return b;
    if (is_zero(b)) return a;
    // Both normal: align the smaller exponent below the larger, 32 guard bits, sticky in bit 0.
    std::uint32_t ea = exponent_of(a), eb = exponent_of(b);
    std::uint64_t ma = std::uint64_t{fraction_of(a) | 0x800000u} << 32;
    std::uint64_t mb = std::uint64_t{fraction_of(b) | 0x800000u} << 32;
    std::uint32_t sign_big = sa, sign_small = sb;
    if (eb > ea) {
        std::swap(ea, eb);
        std::swap(ma, mb);
        std::swap(sign_big, sign_small);
    }
    const std::uint32_t d = ea - eb;
    if (d >= 60) {
        mb = 1;
    } else if (d > 0) {
        const bool lost = (mb & ((std::uint64_t{1} << d) - 1)) != 0;
        mb = (mb >> d) | (lost ? 1u : 0u);
    }
    const int scale = static_cast<int>(ea) - 150 - 32;
    if (sign_big == sign_small) return round_pack(sign_big, ma + mb, scale);
    if (ma == mb) return 0;  // exact cancellation gives +0
    if (ma > mb) return round_pack(sign_big, ma - mb, scale);
    return round_pack(sign_small, mb - ma, scale);
}

std::uint32_t f32_sub(std::uint32_t a, std::uint32_t b) { return f32_add(a, b ^ kSign); }

std::uint32_t f32_mul(std::uint32_t a, std::uint32_t b) {
    if (is_nan(a) || is_nan(b)) return kCanonicalNan;
    const std::uint32_t sign = (a ^ b) & kSign;
    if (is_inf(a) || is_inf(b)) {
        if (is_zero(a) || is_zero(b)) return kCanonicalNan;
        return sign | kInf;
    }
    if (is_zero(a) || is_zero(b)) return sign;
    const std::uint64_t product = std::uint64_t{fraction_of(a) | 0x800000u} * std::uint64_t{fraction_of(b) | 0x800000u};
    return round_pack(sign, product, static_cast<int>(exponent_of(a) + exponent_of(b)) - 300);
}

std::uint32_t f32_div(std::uint32_t a, std::uint32_t b) {
    if (is_nan(a) || is_nan(b)) return kCanonicalNan;
    const std::uint32_t sign = (a ^ b) & kSign;
    if ((is_inf(a) && is_inf(b)) || (is_zero(a) && is_zero(b))) return kCanonicalNan;
    if (is_inf(a) || is_zero(b)) return sign | kInf;
    if (is_zero(a) || is_inf(b)) return sign;
    // 39 quotient bits (at least 38 significant) and the remainder as a sticky bit: exact rounding.
    const std::uint64_t ma = fraction_of(a) | 0x800000u, mb = fraction_of(b) | 0x800000u;
    const std::uint64_t quotient = (ma << 39) / mb;
    const std::uint64_t sticky = (ma << 39) % mb != 0 ? 1 : 0;
    return round_pack(sign, (quotient << 1) | sticky,
                      static_cast<int>(exponent_of(a)) - static_cast<int>(exponent_of(b)) - 40);
}

std::uint32_t sigma_word(std::uint32_t capacity, std::uint32_t r, std::uint32_t c) {
    if (r > c) std::swap(r, c);
    return capacity + r * capacity - r * (r - 1) / 2 + (c - r);
}

std::uint32_t store_words(std::uint32_t capacity) { return capacity + capacity * (capacity + 1) / 2; }

std::string store_shape_refusal(std::uint32_t capacity, std::uint32_t size) {
    if (capacity < 3 || (capacity - 3) % 3 != 0 || capacity > kEngineMaxCapacity)
        return "CAPACITY " + std::to_string(capacity) + " is not 3 + 3 * max_landmarks in 3.." +
               std::to_string(kEngineMaxCapacity);
    if (size < 3 || size > capacity || (size - 3) % 3 != 0)
        return "SIZE " + std::to_string(size) + " is not 3 + 3N in 3..CAPACITY (" + std::to_string(capacity) + ")";
    return "";
}

std::string refusal(const EngineCommand& cmd) {
    const auto op = static_cast<std::uint32_t>(cmd.op);
    if (op > 2)
        return "OP " + std::to_string(op) +
               " is not an operation (0 PREDICT, 1 ADD_LANDMARK, 2 UPDATE; 3 ASSOCIATE is the association unit's)";
    if (std::string why = store_shape_refusal(cmd.capacity, cmd.size); !why.empty()) return why;
    if (cmd.size > kEngineMaxSize)
        return "SIZE " + std::to_string(cmd.size) + " exceeds the engine's " + std::to_string(kEngineMaxSize) +
               " pht/K rows";
    if (cmd.op == EngineOp::AddLandmark && cmd.size + 3 > cmd.capacity)
        return "ADD_LANDMARK with SIZE " + std::to_string(cmd.size) + " needs rows SIZE..SIZE+2 inside CAPACITY " +
               std::to_string(cmd.capacity);
    if (cmd.op == EngineOp::Update && (cmd.slot > (kEngineMaxSize - 6) / 3 || 3 + 3 * cmd.slot + 3 > cmd.size))
        return "UPDATE SLOT " + std::to_string(cmd.slot) + " is not a used landmark (SIZE " + std::to_string(cmd.size) +
               " holds " + std::to_string((cmd.size - 3) / 3) + ")";
    return "";
}

namespace {

// ((p0 + p1) + p2) of three products (PREDICT, the mean and Sigma updates).
std::uint32_t dot3(std::uint32_t a0, std::uint32_t b0, std::uint32_t a1, std::uint32_t b1, std::uint32_t a2,
                   std::uint32_t b2) {
    return f32_add(f32_add(f32_mul(a0, b0), f32_mul(a1, b1)), f32_mul(a2, b2));
}
// ((x + p0) + p1) + p2: a running sum (x = +0 starts one).
std::uint32_t chain3(std::uint32_t x, std::uint32_t a0, std::uint32_t b0, std::uint32_t a1, std::uint32_t b1,
                     std::uint32_t a2, std::uint32_t b2) {
    return f32_add(f32_add(f32_add(x, f32_mul(a0, b0)), f32_mul(a1, b1)), f32_mul(a2, b2));
}

}  // namespace

void execute(const EngineCommand& cmd, std::uint32_t* store) {
    const std::string why = refusal(cmd);
    if (!why.empty()) throw std::invalid_argument("ekf engine: " + why);
    const std::uint32_t cap = cmd.capacity, n = cmd.size;
    const auto at = [&](std::uint32_t r, std::uint32_t c) -> std::uint32_t& { return store[sigma_word(cap, r, c)]; };
    const auto& m = cmd.m;
    switch (cmd.op) {
    case EngineOp::Predict:
        for (std::uint32_t c = 3; c < n; ++c) {
            const std::uint32_t s0 = at(0, c), s1 = at(1, c), s2 = at(2, c);
            for (std::uint32_t r = 0; r < 3; ++r) at(r, c) = dot3(m[r][0], s0, m[r][1], s1, m[r][2], s2);
        }
        break;
    case EngineOp::AddLandmark:
        for (std::uint32_t c = 0; c < n; ++c) {
            const std::uint32_t s0 = at(0, c), s1 = at(1, c), s2 = at(2, c);
            for (std::uint32_t r = 0; r < 3; ++r) at(n + r, c) = chain3(0, m[r][0], s0, m[r][1], s1, m[r][2], s2);
        }
        break;
    case EngineOp::Update: {
        const std::uint32_t cols[6] = {0, 1, 2, 3 + 3 * cmd.slot, 4 + 3 * cmd.slot, 5 + 3 * cmd.slot};
        std::vector<std::uint32_t> pht(3 * n), gain(3 * n);
        for (std::uint32_t i = 0; i < n; ++i)
            for (std::uint32_t b = 0; b < 3; ++b) {
                const std::uint32_t part =
                    chain3(0, at(i, cols[0]), m[b][0], at(i, cols[1]), m[b][1], at(i, cols[2]), m[b][2]);
                pht[3 * i + b] =
                    chain3(part, at(i, cols[3]), m[b][3], at(i, cols[4]), m[b][4], at(i, cols[5]), m[b][5]);
            }
        const auto& p = cmd.psi_inv;
        for (std::uint32_t i = 0; i < n; ++i)
            for (std::uint32_t b = 0; b < 3; ++b)
                gain[3 * i + b] = chain3(0, pht[3 * i], p[0][b], pht[3 * i + 1], p[1][b], pht[3 * i + 2], p[2][b]);
        for (std::uint32_t i = 0; i < n; ++i)
            store[i] =
                f32_add(store[i], dot3(gain[3 * i], cmd.nu[0], gain[3 * i + 1], cmd.nu[1], gain[3 * i + 2], cmd.nu[2]));
        for (std::uint32_t i = 0; i < n; ++i)
            for (std::uint32_t j = i; j < n; ++j)
                at(i, j) = f32_sub(at(i, j), dot3(gain[3 * i], pht[3 * j], gain[3 * i + 1], pht[3 * j + 1],
                                                  gain[3 * i + 2], pht[3 * j + 2]));
        break;
    }
    }
}

std::uint64_t ideal_cycles(const EngineCommand& cmd) {
    if (!refusal(cmd).empty()) return 0;
    const std::uint64_t n = cmd.size, drain = kEnginePipelineClocks;
    // The sequencer's steps (one clock each with ideal memory): a column of PREDICT / ADD_LANDMARK is
    // 3 loads and 3 issues; UPDATE's Sigma H^T is two such passes per row, K 3 issues per row, the
    // mean and the Sigma update one issue per element, with a pipeline drain after Sigma H^T and K.
    std::uint64_t steps = 0;
    switch (cmd.op) {
    case EngineOp::Predict: steps = 6 * (n - 3); break;
    case EngineOp::AddLandmark: steps = 6 * n; break;
    case EngineOp::Update: steps = 12 * n + drain + 3 * n + drain + n + n * (n + 1) / 2; break;
    }
    // The first read's word reaches the sequencer two clocks after START (request, then response).
    const std::uint64_t first_word_wait = steps > 0 ? 2 : 0;
    return first_word_wait + steps + drain;
}

namespace {

class SpanList {
public:
    void add(std::uint32_t word, bool write) {
        if (!spans_.empty()) {
            StoreSpan& last = spans_.back();
            if (last.write == write && last.first_word + last.words == word) {
                ++last.words;
                return;
            }
        }
        spans_.push_back({word, 1, write});
    }
    std::vector<StoreSpan> take() { return std::move(spans_); }

private:
    std::vector<StoreSpan> spans_;
};

}  // namespace

std::vector<StoreSpan> store_traffic(const EngineCommand& cmd) {
    const std::string why = refusal(cmd);
    if (!why.empty()) throw std::invalid_argument("ekf engine: " + why);
    const std::uint32_t cap = cmd.capacity, n = cmd.size;
    SpanList spans;
    switch (cmd.op) {
    case EngineOp::Predict:
        for (std::uint32_t c = 3; c < n; ++c) {
            for (std::uint32_t k = 0; k < 3; ++k) spans.add(sigma_word(cap, k, c), false);
            for (std::uint32_t r = 0; r < 3; ++r) spans.add(sigma_word(cap, r, c), true);
        }
        break;
    case EngineOp::AddLandmark:
        for (std::uint32_t c = 0; c < n; ++c) {
            for (std::uint32_t k = 0; k < 3; ++k) spans.add(sigma_word(cap, k, c), false);
            for (std::uint32_t r = 0; r < 3; ++r) spans.add(sigma_word(cap, n + r, c), true);
        }
        break;
    case EngineOp::Update: {
        const std::uint32_t cols[6] = {0, 1, 2, 3 + 3 * cmd.slot, 4 + 3 * cmd.slot, 5 + 3 * cmd.slot};
        for (std::uint32_t half = 0; half < 2; ++half)
            for (std::uint32_t i = 0; i < n; ++i)
                for (std::uint32_t p = 0; p < 3; ++p) spans.add(sigma_word(cap, i, cols[3 * half + p]), false);
        for (std::uint32_t i = 0; i < n; ++i) spans.add(i, false);
        for (std::uint32_t i = 0; i < n; ++i) spans.add(i, true);
        for (std::uint32_t i = 0; i < n; ++i) {
            for (std::uint32_t j = i; j < n; ++j) spans.add(sigma_word(cap, i, j), false);
            for (std::uint32_t j = i; j < n; ++j) spans.add(sigma_word(cap, i, j), true);
        }
        break;
    }
    }
    return spans.take();
}

}  // namespace rvp::ekf
