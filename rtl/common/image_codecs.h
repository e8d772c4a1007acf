// Image and video files through OpenCV's imgcodecs and videoio, loaded on first use.
//
// Those two modules pull in about 220 shared libraries (GDAL, GStreamer, FFmpeg and theirs) whose
// loading and symbol relocation cost about 0.1 s of CPU at every start of a process that links them,
// while most runs never read or write an image file. So they live in a module of their own
// (rvp_image_codecs, rtl/common/image_codecs_module.cpp) that the first call here dlopen()s; the
// functions behave as the cv:: functions of the same name.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace rvp::codecs {

// cv::imencode: ext is ".png", ".jpg", ...; false when OpenCV cannot encode the image.
bool imencode(const std::string& ext, const cv::Mat& image, std::vector<unsigned char>& out);
// cv::imdecode with cv::ImreadModes flags; an empty Mat when the data is not a known format.
cv::Mat imdecode(const unsigned char* data, std::size_t size, int flags);
// cv::imread and cv::imwrite.
cv::Mat imread(const std::string& path, int flags);
bool imwrite(const std::string& path, const cv::Mat& image);

// cv::VideoWriter with a four-character codec such as "MJPG".
class VideoWriter {
public:
    VideoWriter(const std::string& path, const char (&fourcc)[5], double fps, cv::Size size);
    ~VideoWriter();
    VideoWriter(const VideoWriter&) = delete;
    VideoWriter& operator=(const VideoWriter&) = delete;
    bool isOpened() const { return handle_ != nullptr; }
    void write(const cv::Mat& frame);

private:
    void* handle_ = nullptr;  // the module's cv::VideoWriter
};

// What the module exports (one table, so one dlsym): the same operations as plain functions.
struct CodecTable {
    bool (*imencode)(const std::string& ext, const cv::Mat& image, std::vector<unsigned char>& out);
    cv::Mat (*imdecode)(const unsigned char* data, std::size_t size, int flags);
    cv::Mat (*imread)(const std::string& path, int flags);
    bool (*imwrite)(const std::string& path, const cv::Mat& image);
    void* (*video_open)(const std::string& path, int fourcc, double fps, cv::Size size);  // null: not opened
    void (*video_write)(void* writer, const cv::Mat& frame);
    void (*video_close)(void* writer);
};

}  // namespace rvp::codecs

// The module's one entry point.
extern "C" const rvp::codecs::CodecTable* rvp_image_codec_table();
