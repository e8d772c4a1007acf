// The one formatter of figures shown to people (core/number_format.h): engineering notation, three
// significant digits, SI prefixes, and never an exponent (e+ / e-) in the text.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/number_format.h"

namespace {

TEST(NumberFormat, SiPrefixesWithThreeSignificantDigits) {
    EXPECT_EQ(rvp::format_si(9.92299e+06), "9.92 M");
    EXPECT_EQ(rvp::format_seconds(5.12986e-09), "5.13 ns");
    EXPECT_EQ(rvp::format_seconds(1.5312e-3), "1.53 ms");
    EXPECT_EQ(rvp::format_bandwidth(12.5e6), "12.5 MB/s");
    EXPECT_EQ(rvp::format_seconds(7.42752), "7.43 s");
    EXPECT_EQ(rvp::format_seconds(32.54e-6), "32.5 \u00b5s");
    EXPECT_EQ(rvp::format_bytes(272400896), "272 MB");
    EXPECT_EQ(rvp::format_hertz(59.94047619), "59.9 Hz");
    EXPECT_EQ(rvp::format_si(-0.0012345, "s"), "-1.23 ms");
    EXPECT_EQ(rvp::format_si(0, "s"), "0 s");
    EXPECT_EQ(rvp::format_si(0), "0");
}

TEST(NumberFormat, RoundingCarriesIntoTheNextPrefix) {
    // 999.6 rounds to 1000 at three digits: it is 1.00 k, not "1000" or "1.00e+03".
    EXPECT_EQ(rvp::format_si(999.6), "1.00 k");
    EXPECT_EQ(rvp::format_seconds(0.0009996), "1.00 ms");
    EXPECT_EQ(rvp::format_si(999.4), "999");
    EXPECT_EQ(rvp::format_number(9.9996), "10.0");
}

TEST(NumberFormat, BeyondThePrefixesTheMantissaGrows) {
    EXPECT_EQ(rvp::format_si(1e27), "1000 Y");
    EXPECT_EQ(rvp::format_si(1.5e-27, "s"), "0.00150 ys");
}

TEST(NumberFormat, PlainNumbersAndCounts) {
    EXPECT_EQ(rvp::format_number(26.0), "26");
    EXPECT_EQ(rvp::format_number(4096), "4096");
    EXPECT_EQ(rvp::format_number(-3), "-3");
    EXPECT_EQ(rvp::format_number(-0.0), "0");
    EXPECT_EQ(rvp::format_number(14.016196149599537), "14.0");
    EXPECT_EQ(rvp::format_number(0.9834680052758961), "0.983");
    EXPECT_EQ(rvp::format_number(0.00123456), "0.00123");
    EXPECT_EQ(rvp::format_number(1234.5), "1.23 k");
    EXPECT_EQ(rvp::format_number(742752013), "743 M");
    EXPECT_EQ(rvp::format_number(5.129862178733586e-09), "5.13 n");
    EXPECT_EQ(rvp::format_count(9999), "9999");
    EXPECT_EQ(rvp::format_count(10000), "10.0 k");
    EXPECT_EQ(rvp::format_count(52992410), "53.0 M");
}

TEST(NumberFormat, Percentages) {
    EXPECT_EQ(rvp::format_percent(0.845728900049292), "84.6 %");
    EXPECT_EQ(rvp::format_percent(1.0), "100 %");
    EXPECT_EQ(rvp::format_percent(0.0012), "0.12 %");
    EXPECT_EQ(rvp::format_percent(1e-9), "0.00 %");
    EXPECT_EQ(rvp::format_percent(0), "0 %");
}

TEST(NumberFormat, NonFiniteValuesAreNamed) {
    EXPECT_EQ(rvp::format_number(std::numeric_limits<double>::quiet_NaN()), "nan");
    EXPECT_EQ(rvp::format_seconds(std::numeric_limits<double>::infinity()), "inf s");
    EXPECT_EQ(rvp::format_si(-std::numeric_limits<double>::infinity()), "-inf");
}

// Over 60 decades and both signs, no result carries an exponent and each reads back within half a
// unit of its third significant digit (the rounding the format promises).
TEST(NumberFormat, NoExponentAndThreeDigitsEverywhere) {
    for (double e = -30; e <= 30; e += 0.137) {
        for (const double sign : {1.0, -1.0}) {
            const double v = sign * std::pow(10.0, e);
            for (const std::string& text : {rvp::format_si(v, "s"), rvp::format_number(v)}) {
                ASSERT_EQ(text.find("e+"), std::string::npos) << text;
                ASSERT_EQ(text.find("e-"), std::string::npos) << text;
            }
            if (std::fabs(e) > 24) continue;  // outside the prefixes the mantissa is not 3 digits
            const std::string text = rvp::format_si(v);
            const double mantissa = std::stod(text);
            const std::string p = text.substr(text.find(' ') == std::string::npos ? text.size() : text.find(' ') + 1);
            static const std::pair<const char*, int> table[] = {
                {"y", -24},     {"z", -21}, {"a", -18}, {"f", -15}, {"p", -12}, {"n", -9},
                {"\u00b5", -6}, {"m", -3},  {"", 0},    {"k", 3},   {"M", 6},   {"G", 9},
                {"T", 12},      {"P", 15},  {"E", 18},  {"Z", 21},  {"Y", 24}};
            int exponent = 99;
            for (const auto& [name, x] : table)
                if (p == name) exponent = x;
            ASSERT_NE(exponent, 99) << text;
            const double back = mantissa * std::pow(10.0, exponent);
            const double half_unit = 0.5 * std::pow(10.0, std::floor(std::log10(std::fabs(v))) - 2);
            EXPECT_LE(std::fabs(back - v), half_unit * 1.0001) << text << " for " << v;
            EXPECT_GE(std::fabs(mantissa), 1.0) << text;
            EXPECT_LT(std::fabs(mantissa), 1000.0) << text;
        }
    }
}

}  // namespace
