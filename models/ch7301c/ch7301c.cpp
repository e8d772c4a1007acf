#include "models/ch7301c/ch7301c.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "core/input_error.h"
#include "rtl/common/image_codecs.h"
#include "core/log.h"
#include "core/output_file.h"

namespace rvp {

namespace {
#define RVP_REGS_FILE "models/ch7301c/ch7301c_regs.def"
#include "models/common/register_fields.inc"
#undef RVP_REGS_FILE

std::string hex8(unsigned v) {
    char b[8];
    std::snprintf(b, sizeof b, "0x%02X", v & 0xFFu);
    return b;
}

std::uint8_t widen5(std::uint32_t v) { return static_cast<std::uint8_t>((v << 3) | (v >> 2)); }
std::uint8_t widen6(std::uint32_t v) { return static_cast<std::uint8_t>((v << 2) | (v >> 4)); }

// The eight full-intensity bars of the test pattern, left to right.
constexpr std::uint8_t kBars[8][3] = {{255, 255, 255}, {255, 255, 0}, {0, 255, 255}, {0, 255, 0},
                                      {255, 0, 255},   {255, 0, 0},   {0, 0, 255},   {0, 0, 0}};
}  // namespace

config::ModelSpec Ch7301c::config_spec() {
    using config::Kind;
    return {"ch7301c",
            "Chrontel CH7301C DVI transmitter (I2C registers, pictures to PNG or video)",
            {{"address", Kind::Choice, kCh7301cAddresses.name(0x76), "", "", kCh7301cAddresses.names(),
              "7-bit I2C address: 0x76 with the AS pin low (ML50x), 0x75 with AS high"},
             {"output", Kind::Choice, kDviOutputs.name(DviOutput::Png), "", "", kDviOutputs.names(),
              "What becomes of shown pictures: PNG files, one video file (dvi.avi, MJPG), or nothing"},
             {"every",
              Kind::Integer,
              "30",
              "1",
              "",
              {},
              "Keep every Nth scanned-out frame (frame numbers divisible by N)"}}};
}

const std::vector<RegisterSpec>& Ch7301c::register_table() {
#define RVP_REGS_FILE "models/ch7301c/ch7301c_regs.def"
    static const std::vector<RegisterSpec> table = {
#include "models/common/register_specs.inc"
    };
#undef RVP_REGS_FILE
    return table;
}

Ch7301c::Ch7301c(sc_core::sc_module_name name, const config::Section& cfg, std::string output_dir)
    : sc_module(name),
      address_(cfg.choice(kCh7301cAddresses, "address")),
      output_kind_(cfg.choice(kDviOutputs, "output")),
      every_(static_cast<std::uint64_t>(cfg.integer("every"))),
      output_dir_(std::move(output_dir)) {
    for (const RegisterSpec& spec : register_table()) {
        regs_[spec.offset] = static_cast<std::uint8_t>(spec.reset);
        known_[spec.offset] = true;
        writable_[spec.offset] = spec.access != Access::RO;
    }
}

Ch7301c::~Ch7301c() = default;

void Ch7301c::close_output() { video_.reset(); }

bool Ch7301c::i2c_start(bool read) {
    phase_ = read ? Phase::Read : Phase::Index;
    return true;
}

bool Ch7301c::i2c_write(std::uint8_t byte) {
    switch (phase_) {
    case Phase::Index:
        index_ = byte & 0x7Fu;
        auto_increment_ = byte & 0x80u;
        phase_ = Phase::Data;
        return true;
    case Phase::Data:
        write_register(index_, byte);
        if (auto_increment_) index_ = (index_ + 1) & 0x7Fu;
        return true;
    default: return false;  // no write transaction open
    }
}

std::uint8_t Ch7301c::i2c_read(bool) {
    if (phase_ != Phase::Read) return 0xFF;
    ++reads_;
    const std::uint8_t v = known_[index_] ? regs_[index_] : 0;
    if (auto_increment_) index_ = (index_ + 1) & 0x7Fu;
    return v;
}

void Ch7301c::i2c_stop() { phase_ = Phase::Idle; }

void Ch7301c::write_register(std::uint8_t index, std::uint8_t value) {
    ++writes_;
    if (!known_[index] || !writable_[index]) {
        ++ignored_writes_;
        log::warning(basename(), "write of " + hex8(value) + " to " + (known_[index] ? "read-only" : "unknown") +
                                     " register " + hex8(index) + " ignored");
        return;
    }
    if (index == PM && regs_[PM] != value)
        log::info(basename(),
                  "PM " + hex8(regs_[PM]) + " -> " + hex8(value) +
                      ((value & (PM_DVIL | PM_DVIP)) == (PM_DVIL | PM_DVIP) && !(value & PM_FPD) ? " (DVI on)"
                                                                                                 : " (DVI off)"));
    regs_[index] = value;
}

std::array<std::uint8_t, 3> Ch7301c::decode(std::uint32_t word, unsigned idf) {
    switch (idf) {
    case 2: return {widen5((word >> 11) & 31u), widen6((word >> 5) & 63u), widen5(word & 31u)};
    case 3: return {widen5((word >> 10) & 31u), widen5((word >> 5) & 31u), widen5(word & 31u)};
    default:
        return {static_cast<std::uint8_t>(word >> 16), static_cast<std::uint8_t>(word >> 8),
                static_cast<std::uint8_t>(word)};
    }
}

const std::vector<std::uint8_t>& Ch7301c::last_picture() const {
    if (!picture_stale_) return last_picture_;
    picture_stale_ = false;
    last_picture_.resize(static_cast<std::size_t>(last_width_) * last_height_ * 3);
    for (int y = 0; y < last_height_; ++y)
        for (int x = 0; x < last_width_; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * last_width_ + x;
            std::array<std::uint8_t, 3> rgb;
            if (last_pattern_) {
                const std::uint8_t* bar = kBars[std::min(7, x * 8 / last_width_)];
                rgb = {bar[0], bar[1], bar[2]};
            } else {
                rgb = decode(last_words_[i], last_idf_);
            }
            last_picture_[i * 3] = rgb[0];
            last_picture_[i * 3 + 1] = rgb[1];
            last_picture_[i * 3 + 2] = rgb[2];
        }
    return last_picture_;
}

std::string Ch7301c::refusal(double pixel_clock_hz) const {
    const std::uint8_t pm = regs_[PM];
    if ((pm & PM_FPD) || (pm & (PM_DVIL | PM_DVIP)) != (PM_DVIL | PM_DVIP))
        return "powered down (PM " + hex8(pm) + "; DVI output needs DVIL and DVIP set, FPD clear, e.g. 0xC0)";
    const bool low = pixel_clock_hz <= 65e6;
    const std::uint8_t want_cp = low ? 0x08 : 0x06, want_d = low ? 0x16 : 0x26, want_f = low ? 0x60 : 0xA0;
    if (regs_[TPCP] != want_cp || regs_[TPD] != want_d || regs_[TPF] != want_f)
        return "DVI PLL not locked: TPCP/TPD/TPF are " + hex8(regs_[TPCP]) + "/" + hex8(regs_[TPD]) + "/" +
               hex8(regs_[TPF]) + ", a " + std::to_string(pixel_clock_hz / 1e6).substr(0, 6) +
               " MHz pixel clock needs " + hex8(want_cp) + "/" + hex8(want_d) + "/" + hex8(want_f);
    if ((regs_[IDF] & IDF_FORMAT) > 3)
        return "IDF " + hex8(regs_[IDF]) + " selects YCrCb 4:2:2 (IDF4), which this model does not decode";
    return "";
}

void Ch7301c::video_frame(std::uint64_t frame, const std::vector<std::uint32_t>& words, int width, int height,
                          double pixel_clock_hz, double frame_rate_hz) {
    ++frames_in_;
    last_refusal_ = refusal(pixel_clock_hz);
    if (!last_refusal_.empty()) {
        ++frames_refused_;
        if (!refusal_logged_)
            log::warning(basename(), "frame " + std::to_string(frame) + " not shown: " + last_refusal_);
        refusal_logged_ = true;
        return;
    }
    refusal_logged_ = false;  // a later refusal is news again
    ++frames_shown_;
    last_idf_ = regs_[IDF] & IDF_FORMAT;
    last_pattern_ = regs_[TSTP] & TSTP_ENABLE;
    last_width_ = width;
    last_height_ = height;
    last_words_ = words;
    picture_stale_ = true;
    if (output_dir_.empty() || output_kind_ == DviOutput::None || frame % every_ != 0) return;
    const std::vector<std::uint8_t>& picture = last_picture();
    if (output_kind_ == DviOutput::Png) {
        if (files_written_ == 0 && std::all_of(picture.begin(), picture.end(), [](std::uint8_t v) { return v == 0; })) {
            ++blank_skipped_;  // nothing drawn yet
            return;
        }
        if (files_written_ > 0 && picture == last_file_picture_) ++unchanged_files_;
        last_file_picture_ = picture;
    }
    cv::Mat bgr(height, width, CV_8UC3);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::uint8_t* p = &picture[(static_cast<std::size_t>(y) * width + x) * 3];
            bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(p[2], p[1], p[0]);
        }
    emit(frame, bgr, frame_rate_hz);
}

void Ch7301c::emit(std::uint64_t frame, const cv::Mat& bgr, double frame_rate_hz) {
    std::error_code ec;
    std::filesystem::create_directories(output_dir_, ec);
    if (output_kind_ == DviOutput::Png) {
        char name[32];
        std::snprintf(name, sizeof name, "dvi_%06llu.png", static_cast<unsigned long long>(frame));
        const std::string path = (std::filesystem::path(output_dir_) / name).string();
        std::vector<unsigned char> png;
        if (!codecs::imencode(".png", bgr, png)) {
            log::error(basename(), "cannot encode " + path);
            return;
        }
        // A frame that cannot be written (a full disk) ends the run with the reason (exit 3).
        write_output_file(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()), "DVI frame");
        files_.push_back(path);
        ++files_written_;
        return;
    }
    if (!video_) {
        const std::string path = (std::filesystem::path(output_dir_) / "dvi.avi").string();
        // Kept frames play at the rate they were kept at, so the video runs in simulated real time.
        video_ = std::make_unique<codecs::VideoWriter>(path, "MJPG", frame_rate_hz / static_cast<double>(every_),
                                                       bgr.size());
        if (!video_->isOpened()) {
            log::error(basename(), "cannot open " + path + " for writing (OpenCV VideoWriter, MJPG)");
            return;
        }
        files_.push_back(path);
    }
    if (video_->isOpened()) {
        video_->write(bgr);
        ++files_written_;
    }
}

nlohmann::ordered_json Ch7301c::metrics() const {
    nlohmann::ordered_json regs;
    for (const RegisterSpec& spec : register_table()) regs[spec.name] = hex8(regs_[spec.offset]);
    return {{"address", hex8(address_)},
            {"register_writes", writes_},
            {"register_reads", reads_},
            {"ignored_writes", ignored_writes_},
            {"frames_in", frames_in_},
            {"frames_shown", frames_shown_},
            {"frames_refused", frames_refused_},
            {"last_refusal", last_refusal_},
            {"frames_written", files_written_},
            {"blank_frames_skipped", blank_skipped_},
            {"unchanged_files", unchanged_files_},
            {"files", files_},
            {"registers", regs}};
}

}  // namespace rvp
