// The module rtl/common/image_codecs.h loads: OpenCV's imgcodecs and videoio behind one table.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "rtl/common/image_codecs.h"

namespace {

bool encode(const std::string& ext, const cv::Mat& image, std::vector<unsigned char>& out) {
    return cv::imencode(ext, image, out);
}

cv::Mat decode(const unsigned char* data, std::size_t size, int flags) {
    return cv::imdecode(cv::Mat(1, static_cast<int>(size), CV_8UC1, const_cast<unsigned char*>(data)), flags);
}

cv::Mat read(const std::string& path, int flags) { return cv::imread(path, flags); }

bool write(const std::string& path, const cv::Mat& image) { return cv::imwrite(path, image); }

void* video_open(const std::string& path, int fourcc, double fps, cv::Size size) {
    auto writer = std::make_unique<cv::VideoWriter>(path, fourcc, fps, size);
    return writer->isOpened() ? writer.release() : nullptr;
}

void video_write(void* writer, const cv::Mat& frame) { static_cast<cv::VideoWriter*>(writer)->write(frame); }

void video_close(void* writer) { delete static_cast<cv::VideoWriter*>(writer); }

const rvp::codecs::CodecTable table = {encode, decode, read, write, video_open, video_write, video_close};

}  // namespace

extern "C" const rvp::codecs::CodecTable* rvp_image_codec_table() { return &table; }
