// CH7301C: register reset values and access rules through real I2C transactions, the serial port's
// index and auto-increment rules, the address key, and the pixel side's IDF decoding and power rule.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/dvi/dvi_bench.h"

using namespace rvp;
using namespace rvp::test;

TEST(Ch7301c, EveryRegisterReadsItsResetValueOverI2c) {
    DviBench b({}, false);
    b.i2c_enable(49);
    for (const RegisterSpec& spec : Ch7301c::register_table()) {
        const auto v = b.read_regs(0x76, static_cast<std::uint8_t>(spec.offset), 1);
        ASSERT_EQ(v.size(), 1u);
        EXPECT_EQ(v[0], spec.reset) << spec.name;
    }
    EXPECT_EQ(b.read_regs(0x76, 0x4B, 1)[0], 0x17u);  // DID, as the board driver checks it
}

TEST(Ch7301c, IndexWithMsbSetAutoIncrements) {
    DviBench b({}, false);
    b.i2c_enable(49);
    ASSERT_TRUE(b.write_regs(0x76, 0x80 | 0x33, {0x08, 0x16, 0x31}));  // TPCP, TPD, TPVT
    EXPECT_EQ(b.chip->reg(0x33), 0x08u);
    EXPECT_EQ(b.chip->reg(0x34), 0x16u);
    EXPECT_EQ(b.chip->reg(0x35), 0x31u);
    const auto v = b.read_regs(0x76, 0x80 | 0x4A, 2);  // VID, DID in one read
    EXPECT_EQ(v, (std::vector<std::uint8_t>{0x95, 0x17}));
}

TEST(Ch7301c, IndexWithoutMsbRewritesTheSameRegister) {
    DviBench b({}, false);
    b.i2c_enable(49);
    ASSERT_TRUE(b.write_regs(0x76, 0x33, {0x01, 0x08}));
    EXPECT_EQ(b.chip->reg(0x33), 0x08u);
    EXPECT_EQ(b.chip->reg(0x34), 0x00u);            // untouched
    ASSERT_TRUE(b.write_regs(0x76, 0x49, {0xC0}));  // plain index works too
    EXPECT_EQ(b.chip->reg(0x49), 0xC0u);
    EXPECT_EQ(b.read_regs(0x76, 0x49, 2), (std::vector<std::uint8_t>{0xC0, 0xC0}));
}

TEST(Ch7301c, ReadOnlyAndUnknownRegistersIgnoreWrites) {
    DviBench b({}, false);
    b.i2c_enable(49);
    ASSERT_TRUE(b.write_regs(0x76, 0x80 | 0x4B, {0x00}));  // DID: acknowledged, ignored
    ASSERT_TRUE(b.write_regs(0x76, 0x80 | 0x4A, {0x00}));  // VID
    ASSERT_TRUE(b.write_regs(0x76, 0x80 | 0x10, {0x55}));  // no register 0x10
    EXPECT_EQ(b.read_regs(0x76, 0x4B, 1)[0], 0x17u);
    EXPECT_EQ(b.read_regs(0x76, 0x4A, 1)[0], 0x95u);
    EXPECT_EQ(b.read_regs(0x76, 0x10, 1)[0], 0x00u);
    EXPECT_EQ(b.chip->metrics()["ignored_writes"], 3u);
}

TEST(Ch7301c, AddressKeySelectsTheAsPinAddress) {
    DviBench b(Keys{{"ch7301c.address", "0x75"}}, false);
    b.i2c_enable(49);
    EXPECT_FALSE(b.write_regs(0x76, 0x80 | 0x49, {0xC0}));
    EXPECT_TRUE(b.write_regs(0x75, 0x80 | 0x49, {0xC0}));
    EXPECT_EQ(b.chip->reg(0x49), 0xC0u);
}

TEST(Ch7301c, DecodesEachIdfFormat) {
    // Full scale stays full scale; 5-bit 0b10000 -> 0b10000100.
    EXPECT_EQ(Ch7301c::decode(0x7FFF, 3), (std::array<std::uint8_t, 3>{255, 255, 255}));
    EXPECT_EQ(Ch7301c::decode(0x4000, 3), (std::array<std::uint8_t, 3>{0x84, 0, 0}));
    EXPECT_EQ(Ch7301c::decode(0x0210, 3), (std::array<std::uint8_t, 3>{0, 0x84, 0x84}));
    EXPECT_EQ(Ch7301c::decode(0xF800, 2), (std::array<std::uint8_t, 3>{255, 0, 0}));
    EXPECT_EQ(Ch7301c::decode(0x07E0, 2), (std::array<std::uint8_t, 3>{0, 255, 0}));
    EXPECT_EQ(Ch7301c::decode(0x0400, 2), (std::array<std::uint8_t, 3>{0, 0x82, 0}));  // 6-bit 0b100000
    EXPECT_EQ(Ch7301c::decode(0x123456, 0), (std::array<std::uint8_t, 3>{0x12, 0x34, 0x56}));
    EXPECT_EQ(Ch7301c::decode(0x123456, 1), (std::array<std::uint8_t, 3>{0x12, 0x34, 0x56}));
}

TEST(Ch7301c, ShowsNothingUntilPoweredUpAndConfigured) {
    DviBench b;
    b.i2c_enable(49);
    const std::vector<std::uint32_t> words(4 * 2, 0x7FFF);
    b.chip->video_frame(0, words, 4, 2, 25.175e6, 60);
    EXPECT_NE(b.chip->last_refusal().find("powered down"), std::string::npos) << b.chip->last_refusal();
    ASSERT_TRUE(b.write_regs(0x76, 0xC9, {0xC0}));  // DVI on, PLL still unconfigured
    b.chip->video_frame(30, words, 4, 2, 25.175e6, 60);
    EXPECT_NE(b.chip->last_refusal().find("PLL not locked"), std::string::npos) << b.chip->last_refusal();
    ASSERT_TRUE(b.write_regs(0x76, 0x80 | 0x33, {0x08, 0x16}));
    ASSERT_TRUE(b.write_regs(0x76, 0x80 | 0x36, {0x60}));
    b.chip->video_frame(60, words, 4, 2, 25.175e6, 60);
    EXPECT_EQ(b.chip->last_refusal(), "");
    // Above 65 MHz the same PLL values do not lock.
    b.chip->video_frame(61, words, 4, 2, 108e6, 60);
    EXPECT_NE(b.chip->last_refusal().find("PLL not locked"), std::string::npos);
    EXPECT_EQ(b.chip->metrics()["frames_shown"], 1u);
    EXPECT_EQ(b.chip->metrics()["frames_refused"], 3u);
    // Only the shown frame (60 = 2 x every) became a file.
    EXPECT_FALSE(std::filesystem::exists(b.out_dir + "/dvi_000000.png"));
    EXPECT_FALSE(std::filesystem::exists(b.out_dir + "/dvi_000030.png"));
    EXPECT_TRUE(std::filesystem::exists(b.out_dir + "/dvi_000060.png"));
    ASSERT_TRUE(b.write_regs(0x76, 0xC9, {0x00}));  // DVI off again
    b.chip->video_frame(90, words, 4, 2, 25.175e6, 60);
    EXPECT_FALSE(std::filesystem::exists(b.out_dir + "/dvi_000090.png"));
}

TEST(Ch7301c, TestPatternReplacesTheInput) {
    DviBench b({}, false);
    b.configure_chip(0x03);
    ASSERT_TRUE(b.write_regs(0x76, 0x80 | 0x48, {0x19}));
    const std::vector<std::uint32_t> words(16, 0);
    b.chip->video_frame(0, words, 16, 1, 25.175e6, 60);
    const auto& p = b.chip->last_picture();
    ASSERT_EQ(p.size(), 48u);
    EXPECT_EQ(p[0], 255);         // white bar
    EXPECT_EQ(p[2 * 3 + 2], 0);   // yellow: no blue
    EXPECT_EQ(p[15 * 3 + 0], 0);  // black bar
}

TEST(Ch7301c, VideoOutputWritesOneFile) {
    DviBench b(Keys{{"ch7301c.output", "video"}, {"ch7301c.every", "1"}});
    b.configure_chip(0x03);
    const std::vector<std::uint32_t> words(64 * 48, 0x001F);
    for (int f = 0; f < 3; ++f) b.chip->video_frame(f, words, 64, 48, 25.175e6, 60);
    b.chip->close_output();
    ASSERT_TRUE(std::filesystem::exists(b.out_dir + "/dvi.avi"));
    EXPECT_GT(std::filesystem::file_size(b.out_dir + "/dvi.avi"), 1000u);
    EXPECT_FALSE(std::filesystem::exists(b.out_dir + "/dvi_000000.png"));
}

// PNGs start at the first picture that is not all black, and a PNG equal to the one before is
// counted as unchanged (the framebuffer was not drawn in between), so a report can say why.
TEST(Ch7301c, PngsStartAtTheFirstDrawnPictureAndCountRepeats) {
    DviBench b(Keys{{"ch7301c.every", "1"}});
    b.configure_chip(0x03);
    const std::vector<std::uint32_t> black(64 * 48, 0), blue(64 * 48, 0x001F), red(64 * 48, 0x7C00);
    b.chip->video_frame(0, black, 64, 48, 25.175e6, 60);
    b.chip->video_frame(1, blue, 64, 48, 25.175e6, 60);
    b.chip->video_frame(2, blue, 64, 48, 25.175e6, 60);
    b.chip->video_frame(3, red, 64, 48, 25.175e6, 60);
    b.chip->video_frame(4, black, 64, 48, 25.175e6, 60);  // drawn black later: a real picture
    EXPECT_FALSE(std::filesystem::exists(b.out_dir + "/dvi_000000.png"));
    for (const char* name : {"/dvi_000001.png", "/dvi_000002.png", "/dvi_000003.png", "/dvi_000004.png"})
        EXPECT_TRUE(std::filesystem::exists(b.out_dir + name)) << name;
    const auto m = b.chip->metrics();
    EXPECT_EQ(m["frames_written"], 4u);
    EXPECT_EQ(m["blank_frames_skipped"], 1u);
    EXPECT_EQ(m["unchanged_files"], 1u);  // frame 2 repeats frame 1
}
