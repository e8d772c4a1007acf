#include "rtl/common/image555.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cctype>
#include <optional>
#include <utility>

#include "core/input_error.h"
#include "rtl/common/image_codecs.h"
#include "core/input_file.h"

namespace rvp {

Image555 to_image555(const cv::Mat& input) {
    cv::Mat bgr;
    if (input.channels() == 1)
        cv::cvtColor(input, bgr, cv::COLOR_GRAY2BGR);
    else
        bgr = input;
    Image555 out(bgr.cols, bgr.rows);
    for (int y = 0; y < bgr.rows; ++y) {
        const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
        for (int x = 0; x < bgr.cols; ++x)
            out.at(x, y) = Image555::pack(row[x][2] >> 3, row[x][1] >> 3, row[x][0] >> 3);
    }
    return out;
}

cv::Mat to_bgr(const Image555& image) {
    cv::Mat out(image.height, image.width, CV_8UC3);
    auto expand = [](int v) { return static_cast<unsigned char>((v << 3) | (v >> 2)); };
    for (int y = 0; y < image.height; ++y) {
        cv::Vec3b* row = out.ptr<cv::Vec3b>(y);
        for (int x = 0; x < image.width; ++x) {
            const std::uint16_t p = image.at(x, y);
            row[x] = cv::Vec3b(expand(Image555::blue(p)), expand(Image555::green(p)), expand(Image555::red(p)));
        }
    }
    return out;
}

namespace {

std::uint32_t big_endian(const std::string& b, std::size_t at, int bytes) {
    std::uint32_t v = 0;
    for (int i = 0; i < bytes; ++i) v = v << 8 | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
    return v;
}

std::uint32_t little_endian(const std::string& b, std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
    return v;
}

bool is_jpeg(const std::string& b) { return b.size() >= 3 && b.compare(0, 3, "\xFF\xD8\xFF") == 0; }

// Walks a JPEG's marker segments (ITU-T T.81 B.1): a start-of-frame gives the size; an entropy-coded
// scan ends at the first 0xFF not followed by 0x00 or a restart marker. Sets `complete` when the
// end-of-image marker is reached.
std::optional<std::pair<long long, long long>> jpeg_size(const std::string& b, bool& complete) {
    std::optional<std::pair<long long, long long>> size;
    complete = false;
    std::size_t at = 2;
    while (at + 1 < b.size()) {
        if (static_cast<unsigned char>(b[at]) != 0xFF) return size;  // not a marker: corrupt
        std::size_t m = at + 1;
        while (m < b.size() && static_cast<unsigned char>(b[m]) == 0xFF) ++m;  // fill bytes
        if (m >= b.size()) return size;
        const unsigned marker = static_cast<unsigned char>(b[m]);
        at = m + 1;
        if (marker == 0xD9) {
            complete = true;
            return size;
        }
        if ((marker >= 0xD0 && marker <= 0xD7) || marker == 0x01) continue;  // no length
        if (at + 2 > b.size()) return size;
        const std::size_t length = big_endian(b, at, 2);
        if (length < 2 || at + length > b.size()) return size;
        const bool frame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
        if (frame && length >= 7) size = std::make_pair(big_endian(b, at + 5, 2), big_endian(b, at + 3, 2));
        at += length;
        if (marker != 0xDA) continue;
        // Entropy-coded data up to the next marker.
        while (at + 1 < b.size()) {
            const unsigned next = static_cast<unsigned char>(b[at + 1]);
            if (static_cast<unsigned char>(b[at]) == 0xFF && next != 0x00 && !(next >= 0xD0 && next <= 0xD7)) break;
            ++at;
        }
    }
    return size;
}

// The width and height an image's header claims, for the formats robot-vp's inputs come in.
std::optional<std::pair<long long, long long>> header_size(const std::string& b, bool& truncated_jpeg) {
    truncated_jpeg = false;
    if (b.size() >= 24 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 && b.compare(12, 4, "IHDR") == 0)
        return std::make_pair(big_endian(b, 16, 4), big_endian(b, 20, 4));
    if (is_jpeg(b)) {
        bool complete = false;
        const auto size = jpeg_size(b, complete);
        truncated_jpeg = !complete;
        return size;
    }
    if (b.size() >= 26 && b.compare(0, 2, "BM") == 0) {
        const auto height = static_cast<std::int32_t>(little_endian(b, 22));
        return std::make_pair(static_cast<long long>(static_cast<std::int32_t>(little_endian(b, 18))),
                              height < 0 ? -static_cast<long long>(height) : static_cast<long long>(height));
    }
    if (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6') {
        // "P6 <width> <height> ...", whitespace and '#' comments between the fields.
        std::size_t at = 2;
        long long fields[2] = {-1, -1};
        for (long long& field : fields) {
            for (;;) {
                while (at < b.size() && std::isspace(static_cast<unsigned char>(b[at]))) ++at;
                if (at < b.size() && b[at] == '#') {
                    while (at < b.size() && b[at] != '\n') ++at;
                    continue;
                }
                break;
            }
            if (at >= b.size() || !std::isdigit(static_cast<unsigned char>(b[at]))) return std::nullopt;
            field = 0;
            while (at < b.size() && std::isdigit(static_cast<unsigned char>(b[at])) && field <= kMaxImagePixels)
                field = field * 10 + (b[at++] - '0');
        }
        return std::make_pair(fields[0], fields[1]);
    }
    return std::nullopt;
}

}  // namespace

cv::Mat read_image_bgr(const std::string& path, const std::string& what) {
    const std::string bytes = read_input_file(path, input_limit::kImage, what);
    bool truncated_jpeg = false;
    if (const auto size = header_size(bytes, truncated_jpeg)) {
        const auto [width, height] = *size;
        if (width > kMaxImageSide || height > kMaxImageSide || width * height > kMaxImagePixels)
            throw InputError(path + ": the " + what + "'s header says " + std::to_string(width) + "x" +
                             std::to_string(height) + " pixels; at most " + std::to_string(kMaxImageSide) +
                             " a side and " + std::to_string(kMaxImagePixels) + " pixels are allowed");
    }
    if (truncated_jpeg)
        throw InputError(path + ": the " + what +
                         " is a truncated JPEG (the data ends before the end-of-image marker)");
    cv::Mat m;
    try {
        m = codecs::imdecode(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), cv::IMREAD_COLOR);
    } catch (const cv::Exception& e) {
        throw InputError(path + ": cannot decode the " + what + ": " + e.msg);
    }
    if (m.empty()) throw InputError(path + ": cannot decode the " + what + " (unknown format or corrupt data)");
    return m;
}

Image555 read_image555(const std::string& path) { return to_image555(read_image_bgr(path, "image")); }

}  // namespace rvp
