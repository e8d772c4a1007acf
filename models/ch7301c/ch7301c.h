// Chrontel CH7301C DVI transmitter: an I2C slave (7-bit address ch7301c.address, 0x76 with the AS
// pin low, 0x75 with it high) with its register file (ch7301c_regs.def), and the pixel side that
// turns the scan-out's data words into RGB pictures in the format IDF selects.
//
// Serial port (Chrontel AN-41, as this model assumes it): after the address byte for writing, the
// first byte is the register index in bits 6:0; bit 7 set (as the PoC driver sends it, 0xC9 for
// 0x49) switches auto-increment on: each further data byte goes to the next register. Bit 7 clear:
// further bytes rewrite the same register. A read (repeated START, address byte for reading) starts
// at the last index written and follows the same increment rule. Every byte is acknowledged; writes
// to read-only or unknown registers are ignored and counted, unknown registers read 0.
//
// Pictures: only when PM has DVIL and DVIP set and FPD clear, and the DVI PLL registers (TPCP, TPD,
// TPF) hold the values for the pixel clock's range (<= 65 MHz: 0x08/0x16/0x60, else 0x06/0x26/0xA0),
// and IDF is 0..3. Every `every`th picture is written as dvi_<frame>.png (frame number of the
// scan-out, six digits) or appended to dvi.avi (MJPG), in the run's output folder. PNGs start at
// the first picture that is not all black (the scan-out runs before the firmware draws); a PNG
// equal to the one before is still written (its frame is a real scan-out) and counted in
// `unchanged_files`: the framebuffer did not change in between (the SLAM firmware draws once per
// keyframe, about 1 s, and every = 30 at 60 Hz samples twice a second).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <systemc>

#include "models/common/register_bank.h"
#include "models/i2c/i2c_slave.h"
#include "core/config.h"

namespace cv {
class Mat;
}  // namespace cv
namespace rvp::codecs {
class VideoWriter;
}  // namespace rvp::codecs

namespace rvp {

// ch7301c.address (the AS pin) and ch7301c.output (what becomes of shown pictures).
inline constexpr auto kCh7301cAddresses = config::choices<std::uint8_t>({{"0x76", 0x76}, {"0x75", 0x75}});
enum class DviOutput { Png, Video, None };
inline constexpr auto kDviOutputs =
    config::choices<DviOutput>({{"png", DviOutput::Png}, {"video", DviOutput::Video}, {"none", DviOutput::None}});

class Ch7301c : public sc_core::sc_module, public I2cSlave {
public:
    static config::ModelSpec config_spec();  // model "ch7301c"
    static const std::vector<RegisterSpec>& register_table();
#define RVP_REGS_FILE "models/ch7301c/ch7301c_regs.def"
#include "models/common/register_offsets.inc"
#undef RVP_REGS_FILE

    // `output_dir` empty: pictures are decoded and counted but no file is written.
    Ch7301c(sc_core::sc_module_name name, const config::Section& cfg, std::string output_dir);
    ~Ch7301c() override;

    // I2cSlave
    std::uint8_t i2c_address() const override { return address_; }
    bool i2c_start(bool read) override;
    bool i2c_write(std::uint8_t byte) override;
    std::uint8_t i2c_read(bool master_acks) override;
    void i2c_stop() override;

    // Pixel side: one scanned-out picture, `width` x `height` data words (low 24 bits as the chip
    // assembles each pixel's two input words), at `pixel_clock_hz` and `frame_rate_hz`. Decoded per
    // IDF when the chip is on and configured; else counted as not shown.
    void video_frame(std::uint64_t frame, const std::vector<std::uint32_t>& words, int width, int height,
                     double pixel_clock_hz, double frame_rate_hz);

    // Finishes the video file (also done at destruction).
    void close_output();
    // The register as the chip holds it (tests, metrics).
    std::uint8_t reg(std::uint8_t index) const { return regs_[index & 0x7Fu]; }
    // The last picture shown (RGB, 3 bytes per pixel, row-major); empty before the first. Decoded
    // when asked for or written out, not per frame: at 60 frames/s most pictures are never looked at.
    const std::vector<std::uint8_t>& last_picture() const;
    int last_width() const { return last_width_; }
    int last_height() const { return last_height_; }
    // Why the last picture was not shown ("" when it was).
    const std::string& last_refusal() const { return last_refusal_; }
    // Decodes one data word per IDF format 0..3 into 8-bit R, G, B (5- and 6-bit fields widened by
    // repeating their top bits, so full scale stays full scale).
    static std::array<std::uint8_t, 3> decode(std::uint32_t word, unsigned idf);
    nlohmann::ordered_json metrics() const;

private:
    enum class Phase { Idle, Index, Data, Read };
    void write_register(std::uint8_t index, std::uint8_t value);
    std::string refusal(double pixel_clock_hz) const;
    void emit(std::uint64_t frame, const cv::Mat& bgr, double frame_rate_hz);

    std::uint8_t address_;
    DviOutput output_kind_;
    std::uint64_t every_;
    std::string output_dir_;
    std::array<std::uint8_t, 128> regs_{};
    std::array<bool, 128> known_{}, writable_{};
    Phase phase_ = Phase::Idle;
    std::uint8_t index_ = 0;
    bool auto_increment_ = false;
    std::vector<std::uint32_t> last_words_;  // the last shown frame's input words
    unsigned last_idf_ = 0;
    bool last_pattern_ = false;
    mutable std::vector<std::uint8_t> last_picture_;
    mutable bool picture_stale_ = false;
    int last_width_ = 0, last_height_ = 0;
    std::string last_refusal_;
    std::unique_ptr<codecs::VideoWriter> video_;
    std::vector<std::string> files_;
    std::uint64_t writes_ = 0, reads_ = 0, ignored_writes_ = 0, frames_in_ = 0, frames_shown_ = 0, frames_refused_ = 0,
                  files_written_ = 0, blank_skipped_ = 0, unchanged_files_ = 0;
    std::vector<std::uint8_t> last_file_picture_;  // the last PNG's picture, to count unchanged ones
    bool refusal_logged_ = false;
};

}  // namespace rvp
