// IEEE-754 binary32 arithmetic exactly as the RISC-V F extension specifies it: all five rounding
// modes, the five accrued exception flags, canonical NaN results, tininess detected after rounding,
// fused multiply-add rounded once. Pure functions on bit patterns, independent of the host FPU's
// state, so results are the same on every host and in every build.
#pragma once

#include <cstdint>

namespace rvp::fpu {

enum Rounding : std::uint8_t { RNE = 0, RTZ = 1, RDN = 2, RUP = 3, RMM = 4 };
enum Flag : std::uint8_t { NX = 1, UF = 2, OF = 4, DZ = 8, NV = 16 };  // fflags bit layout

constexpr std::uint32_t canonical_nan = 0x7FC00000u;

// Each operation ORs the exceptions it raises into `flags`.
std::uint32_t add(std::uint32_t a, std::uint32_t b, Rounding rm, std::uint8_t& flags);
std::uint32_t sub(std::uint32_t a, std::uint32_t b, Rounding rm, std::uint8_t& flags);
std::uint32_t mul(std::uint32_t a, std::uint32_t b, Rounding rm, std::uint8_t& flags);
std::uint32_t div(std::uint32_t a, std::uint32_t b, Rounding rm, std::uint8_t& flags);
std::uint32_t sqrt(std::uint32_t a, Rounding rm, std::uint8_t& flags);
// a*b + c with one rounding; the FMSUB/FNMSUB/FNMADD forms are sign flips of the operands
// (negating a product or addend of a NaN keeps it a NaN: flips happen before the operation).
std::uint32_t fma(std::uint32_t a, std::uint32_t b, std::uint32_t c, Rounding rm, std::uint8_t& flags);

// FMIN.S/FMAX.S (ISA 2.2 / IEEE 754-2019 minimumNumber: -0 < +0, one NaN operand gives the other).
std::uint32_t min(std::uint32_t a, std::uint32_t b, std::uint8_t& flags);
std::uint32_t max(std::uint32_t a, std::uint32_t b, std::uint8_t& flags);
// FEQ (quiet: NV only for signalling NaN), FLT/FLE (signalling: NV for any NaN).
bool eq(std::uint32_t a, std::uint32_t b, std::uint8_t& flags);
bool lt(std::uint32_t a, std::uint32_t b, std::uint8_t& flags);
bool le(std::uint32_t a, std::uint32_t b, std::uint8_t& flags);
std::uint32_t classify(std::uint32_t a);  // FCLASS.S bit mask

// FCVT.W.S / FCVT.WU.S: out-of-range and NaN saturate per the ISA table, raising NV.
std::int32_t to_int32(std::uint32_t a, Rounding rm, std::uint8_t& flags);
std::uint32_t to_uint32(std::uint32_t a, Rounding rm, std::uint8_t& flags);
// FCVT.S.W / FCVT.S.WU
std::uint32_t from_int32(std::int32_t v, Rounding rm, std::uint8_t& flags);
std::uint32_t from_uint32(std::uint32_t v, Rounding rm, std::uint8_t& flags);

}  // namespace rvp::fpu
