#include "rtl/ekf/ref/ekf_assoc_ref.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace rvp::ekf {

namespace {

float as_float(std::uint32_t bits) {
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
}

constexpr std::uint32_t kZero = 0x00000000u;

}  // namespace

std::string assoc_refusal(const AssocCommand& cmd) {
    if (std::string why = store_shape_refusal(cmd.capacity, cmd.size); !why.empty()) return why;
    if ((cmd.size - 3) / 3 > kAssocMaxLandmarks)
        return "SIZE " + std::to_string(cmd.size) + " holds more than the unit's " +
               std::to_string(kAssocMaxLandmarks) + " table rows";
    return "";
}

AssocResult associate(const AssocCommand& cmd, const std::uint32_t* store) {
    if (const std::string why = assoc_refusal(cmd); !why.empty()) throw std::invalid_argument(why);
    const std::uint32_t landmarks = (cmd.size - 3) / 3;
    if (cmd.rows.size() < landmarks) throw std::invalid_argument("association: fewer table rows than landmarks");
    AssocResult out;
    for (std::uint32_t i = 0; i < landmarks; ++i) {
        const AssocRow& row = cmd.rows[i];
        if (row.skip) continue;
        const std::uint32_t cols[6] = {0, 1, 2, 3 + 3 * i, 4 + 3 * i, 5 + 3 * i};
        // innovation_covariance: Sigma h^T, then h (Sigma h^T) + Q on the diagonal, sums from +0.
        std::uint32_t sht[6][3];
        for (int m = 0; m < 6; ++m)
            for (int b = 0; b < 3; ++b) {
                std::uint32_t acc = kZero;
                for (int p = 0; p < 6; ++p)
                    acc = f32_add(acc, f32_mul(store[sigma_word(cmd.capacity, cols[m], cols[p])], row.h[b][p]));
                sht[m][b] = acc;
            }
        std::uint32_t psi[3][3];
        for (int a = 0; a < 3; ++a)
            for (int b = a; b < 3; ++b) {
                std::uint32_t acc = kZero;
                for (int m = 0; m < 6; ++m) acc = f32_add(acc, f32_mul(row.h[a][m], sht[m][b]));
                if (a == b) acc = f32_add(acc, cmd.q[a]);
                psi[a][b] = psi[b][a] = acc;
            }
        // invert_symmetric3: explicit cofactors.
        const auto cofactor = [](std::uint32_t a0, std::uint32_t b0, std::uint32_t a1, std::uint32_t b1) {
            return f32_sub(f32_mul(a0, b0), f32_mul(a1, b1));
        };
        const std::uint32_t c00 = cofactor(psi[1][1], psi[2][2], psi[1][2], psi[2][1]);
        const std::uint32_t c01 = cofactor(psi[1][2], psi[2][0], psi[1][0], psi[2][2]);
        const std::uint32_t c02 = cofactor(psi[1][0], psi[2][1], psi[1][1], psi[2][0]);
        const std::uint32_t det =
            f32_add(f32_add(f32_mul(psi[0][0], c00), f32_mul(psi[0][1], c01)), f32_mul(psi[0][2], c02));
        if (!(as_float(det) > 0.0f) || !std::isfinite(as_float(det)) || !(as_float(psi[0][0]) > 0.0f)) continue;
        const std::uint32_t inv_det = f32_div(0x3F800000u, det);
        const std::uint32_t c11 = cofactor(psi[0][0], psi[2][2], psi[0][2], psi[2][0]);
        const std::uint32_t c12 = cofactor(psi[0][2], psi[1][0], psi[0][0], psi[1][2]);
        const std::uint32_t c22 = cofactor(psi[0][0], psi[1][1], psi[0][1], psi[1][0]);
        std::uint32_t inv[3][3];
        inv[0][0] = f32_mul(c00, inv_det);
        inv[0][1] = inv[1][0] = f32_mul(c01, inv_det);
        inv[0][2] = inv[2][0] = f32_mul(c02, inv_det);
        inv[1][1] = f32_mul(c11, inv_det);
        inv[1][2] = inv[2][1] = f32_mul(c12, inv_det);
        inv[2][2] = f32_mul(c22, inv_det);
        // mahalanobis: nu^T (Psi^-1 nu), sums from +0.
        std::uint32_t pi = kZero;
        for (int a = 0; a < 3; ++a) {
            std::uint32_t r = kZero;
            for (int b = 0; b < 3; ++b) r = f32_add(r, f32_mul(inv[a][b], row.nu[b]));
            pi = f32_add(pi, f32_mul(row.nu[a], r));
        }
        if (as_float(pi) < as_float(out.best_pi)) {
            out.second_slot = out.best_slot;
            out.second_pi = out.best_pi;
            out.best_slot = i;
            out.best_pi = pi;
            std::memcpy(out.best_psi_inv, inv, sizeof inv);
        } else if (as_float(pi) < as_float(out.second_pi)) {
            out.second_slot = i;
            out.second_pi = pi;
        }
    }
    return out;
}

namespace {

// The RTL's microprogram, for its timing only: registers each instruction reads and writes.
enum class Kind { Mac, Div, Check, End };
struct Instruction {
    Kind kind;
    int d, a, b, c;
};

// Register numbers of ekf_assoc.v.
constexpr int kRZero = 0, kRNeg0 = 1, kROne = 2, kRQ = 3, kRS = 8, kRH = 32, kRNu = 50, kRSht = 64, kRPsi = 82,
              kRCof = 88, kRDet = 91, kRInvDet = 92, kRCof2 = 93, kRInv = 96, kRRow = 102, kRPi = 105, kRTmp = 106;

int tri(int base, int n, int i, int j) {
    const int lo = std::min(i, j), hi = std::max(i, j);
    return base + lo * n - lo * (lo - 1) / 2 + (hi - lo);
}

std::vector<Instruction> program() {
    std::vector<Instruction> p;
    const auto mac = [&](int d, int a, int b, int c) { p.push_back({Kind::Mac, d, a, b, c}); };
    const auto psi = [](int i, int j) { return tri(kRPsi, 3, i, j); };
    const auto inv = [](int i, int j) { return tri(kRInv, 3, i, j); };
    const auto cofactor = [&](int d, int a0, int b0, int a1, int b1, int t) {
        mac(t, a0, b0, kRNeg0);
        mac(t + 1, a1, b1, kRNeg0);
        mac(d, t + 1, kROne, t);
    };
    for (int q = 0; q < 6; ++q)
        for (int m = 0; m < 6; ++m)
            for (int b = 0; b < 3; ++b)
                mac(kRSht + m * 3 + b, tri(kRS, 6, m, q), kRH + b * 6 + q, q == 0 ? kRZero : kRSht + m * 3 + b);
    for (int m = 0; m < 6; ++m)
        for (int k = 0; k < 9; ++k)
            if (k / 3 <= k % 3)
                mac(psi(k / 3, k % 3), kRH + (k / 3) * 6 + m, kRSht + m * 3 + k % 3,
                    m == 0 ? kRZero : psi(k / 3, k % 3));
    for (int k = 0; k < 3; ++k) mac(psi(k, k), kRQ + k, kROne, psi(k, k));
    cofactor(kRCof + 0, psi(1, 1), psi(2, 2), psi(1, 2), psi(2, 1), kRTmp + 0);
    cofactor(kRCof + 1, psi(1, 2), psi(2, 0), psi(1, 0), psi(2, 2), kRTmp + 2);
    cofactor(kRCof + 2, psi(1, 0), psi(2, 1), psi(1, 1), psi(2, 0), kRTmp + 4);
    mac(kRTmp + 6, psi(0, 0), kRCof + 0, kRNeg0);
    mac(kRTmp + 7, psi(0, 1), kRCof + 1, kRTmp + 6);
    mac(kRDet, psi(0, 2), kRCof + 2, kRTmp + 7);
    p.push_back({Kind::Check, 0, kRDet, psi(0, 0), 0});
    p.push_back({Kind::Div, kRInvDet, kROne, kRDet, 0});
    cofactor(kRCof2 + 0, psi(0, 0), psi(2, 2), psi(0, 2), psi(2, 0), kRTmp + 8);
    cofactor(kRCof2 + 1, psi(0, 2), psi(1, 0), psi(0, 0), psi(1, 2), kRTmp + 10);
    cofactor(kRCof2 + 2, psi(0, 0), psi(1, 1), psi(0, 1), psi(1, 0), kRTmp + 12);
    for (int k = 0; k < 3; ++k) mac(inv(0, k), kRCof + k, kRInvDet, kRNeg0);
    for (int k = 0; k < 3; ++k) mac(inv(1 + k / 2, 1 + (k + 1) / 2), kRCof2 + k, kRInvDet, kRNeg0);
    for (int b = 0; b < 3; ++b)
        for (int k = 0; k < 3; ++k) mac(kRRow + k, inv(k, b), kRNu + b, b == 0 ? kRZero : kRRow + k);
    for (int k = 0; k < 3; ++k) mac(kRPi, kRNu + k, kRRow + k, k == 0 ? kRZero : kRPi);
    p.push_back({Kind::End, 0, 0, 0, 0});
    return p;
}

// Issue to the write of a multiply-add's result (the next dependent issue): stage 1, the
// multiplier's 3 and the adder's 4 stages, the register write.
constexpr std::uint64_t kMacLatency = 9;
// A division's issue to the next issue: the operand latch, 25 quotient bits, the rounding clock.
constexpr std::uint64_t kDivClocks = 27;

}  // namespace

std::uint64_t assoc_program_clocks() {
    static const std::uint64_t clocks = [] {
        std::uint64_t ready[128] = {};  // clock from which a register may be read by an issue
        std::uint64_t t = 0;
        const auto all_ready = [&] { return *std::max_element(std::begin(ready), std::end(ready)); };
        for (const Instruction& i : program()) {
            switch (i.kind) {
            case Kind::Mac: {
                const std::uint64_t at = std::max({t, ready[i.a], ready[i.b], ready[i.c], ready[i.d]});
                ready[i.d] = at + kMacLatency;
                t = at + 1;
                break;
            }
            case Kind::Check: t = std::max({t, ready[i.a], ready[i.b]}) + 1; break;
            case Kind::Div: {
                const std::uint64_t at = std::max(t, all_ready());
                ready[i.d] = at + kDivClocks;
                t = at + kDivClocks;
                break;
            }
            case Kind::End: t = std::max(t, all_ready()) + 1; break;
            }
        }
        return t;
    }();
    return clocks;
}

std::uint64_t assoc_ideal_cycles(const AssocCommand& cmd) {
    if (!assoc_refusal(cmd).empty()) return 0;
    const std::uint64_t landmarks = (cmd.size - 3) / 3;
    if (landmarks == 0) return 1;
    return 8 + landmarks * (23 + assoc_program_clocks()) + 1;
}

std::vector<StoreSpan> assoc_store_traffic(const AssocCommand& cmd) {
    std::vector<StoreSpan> spans;
    const std::uint32_t landmarks = (cmd.size - 3) / 3;
    if (landmarks == 0) return spans;
    const auto read = [&](std::uint32_t r, std::uint32_t c, std::uint32_t words) {
        const std::uint32_t first = sigma_word(cmd.capacity, r, c);
        if (!spans.empty() && spans.back().first_word + spans.back().words == first)
            spans.back().words += words;
        else
            spans.push_back({first, words, false});
    };
    read(0, 0, 3);
    read(1, 1, 2);
    read(2, 2, 1);
    for (std::uint32_t i = 0; i < landmarks; ++i) {
        const std::uint32_t c = 3 + 3 * i;
        for (std::uint32_t r = 0; r < 3; ++r) read(r, c, 3);
        read(c, c, 3);
        read(c + 1, c + 1, 2);
        read(c + 2, c + 2, 1);
    }
    return spans;
}

}  // namespace rvp::ekf
