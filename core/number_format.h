// Numbers for people: engineering notation with SI prefixes and three significant digits
// (9.92 M, 5.13 ns, 1.53 ms, 12.5 MB/s), plain integers for small counts. Every report and
// terminal summary formats its figures here, so no text shows `9.92299e+06` or `5.12986e-09`.
// report.json keeps the exact values; these functions are presentation only.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace rvp {

// `value` with the SI prefix that leaves 1 to 3 digits before the point, three significant digits
// in all, then `unit` ("s", "B/s", "Hz"; empty: the prefix alone, "9.92 M"). Zero is "0 unit";
// beyond the prefixes (10^-24, 10^27) the mantissa grows instead. NaN and infinities read "nan",
// "inf", "-inf".
std::string format_si(double value, std::string_view unit = {});

// A figure without a unit: integers under 10^4 as they are ("26", "4096"), other values from 10^-3
// to 10^4 with three significant digits ("14.0", "0.983", "1.23 k" from 1234.5), the rest as
// format_si without a unit ("9.92 M", "5.13 n").
std::string format_number(double value);

// A count: plain under 10^4 ("4096"), else engineering notation ("742 M").
std::string format_count(std::uint64_t value);

// Seconds, bytes, bytes per second, hertz: format_si with the unit ("1.53 ms", "260 MB",
// "12.5 MB/s", "59.9 Hz"). Bytes use decimal prefixes (1 kB = 1000 B) like the bandwidth figures.
std::string format_seconds(double seconds);
std::string format_bytes(double bytes);
std::string format_bandwidth(double bytes_per_second);
std::string format_hertz(double hertz);

// A fraction (0..1) as a percentage with three significant digits, at most two decimals ("84.6 %",
// "0.12 %", "100 %").
std::string format_percent(double fraction);

}  // namespace rvp
