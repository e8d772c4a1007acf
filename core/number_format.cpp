#include "core/number_format.h"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>

namespace rvp {

namespace {

constexpr int kDigits = 3;

// The decimal exponent of |value| after rounding to kDigits significant digits (999.6 -> 3).
int rounded_exponent(double magnitude) {
    int e = static_cast<int>(std::floor(std::log10(magnitude)));
    const double scaled = std::round(magnitude * std::pow(10.0, kDigits - 1 - e));
    if (scaled >= std::pow(10.0, kDigits)) ++e;
    return e;
}

const char* prefix(int exponent3) {
    static const char* const prefixes[] = {"y", "z", "a", "f", "p", "n", "\u00b5", "m", "",
                                           "k", "M", "G", "T", "P", "E", "Z",      "Y"};
    return prefixes[exponent3 / 3 + 8];
}

std::string non_finite(double value) {
    if (std::isnan(value)) return "nan";
    return value > 0 ? "inf" : "-inf";
}

std::string with_unit(std::string number, const char* prefix_text, std::string_view unit) {
    if (*prefix_text == '\0' && unit.empty()) return number;
    return number + " " + prefix_text + std::string(unit);
}

}  // namespace

std::string format_si(double value, std::string_view unit) {
    if (!std::isfinite(value)) return with_unit(non_finite(value), "", unit);
    if (value == 0) return with_unit("0", "", unit);
    const int e = rounded_exponent(std::fabs(value));
    // Engineering exponent: a multiple of three at or below e, within the prefixes.
    int e3 = (e >= 0 ? e / 3 : -((-e + 2) / 3)) * 3;
    e3 = std::max(-24, std::min(24, e3));
    const int decimals = std::max(0, kDigits - 1 - (e - e3));
    return with_unit(fmt::format("{:.{}f}", value / std::pow(10.0, e3), decimals), prefix(e3), unit);
}

std::string format_number(double value) {
    if (!std::isfinite(value)) return non_finite(value);
    if (value == 0) return "0";
    const double a = std::fabs(value);
    if (a < 1e4 && value == std::floor(value)) return fmt::format("{:.0f}", value);
    if (a >= 1e-3 && a < 1e4) {
        const int e = rounded_exponent(a);
        if (e < 3) return fmt::format("{:.{}f}", value, std::max(0, kDigits - 1 - e));
    }
    return format_si(value);
}

std::string format_count(std::uint64_t value) {
    if (value < 10000) return std::to_string(value);
    return format_si(static_cast<double>(value));
}

std::string format_seconds(double seconds) { return format_si(seconds, "s"); }
std::string format_bytes(double bytes) { return format_si(bytes, "B"); }
std::string format_bandwidth(double bytes_per_second) { return format_si(bytes_per_second, "B/s"); }
std::string format_hertz(double hertz) { return format_si(hertz, "Hz"); }

std::string format_percent(double fraction) {
    if (!std::isfinite(fraction)) return non_finite(fraction) + " %";
    const double p = fraction * 100;
    const double a = std::fabs(p);
    if (a == 0) return "0 %";
    const int e = a >= 0.01 ? rounded_exponent(a) : -2;
    return fmt::format("{:.{}f} %", p, std::max(0, std::min(2, kDigits - 1 - e)));
}

}  // namespace rvp
