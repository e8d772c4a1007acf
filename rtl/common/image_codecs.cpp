#include "rtl/common/image_codecs.h"

#include <dlfcn.h>

#include <stdexcept>

namespace rvp::codecs {

namespace {

// Loaded once per process and kept: OpenCV's modules are not meant to be unloaded.
const CodecTable& table() {
    static const CodecTable* const loaded = [] {
        void* module = dlopen(RVP_IMAGE_CODECS_MODULE, RTLD_NOW | RTLD_LOCAL);
        if (!module)
            throw std::runtime_error(std::string("cannot load the image codecs module (OpenCV imgcodecs, videoio): ") +
                                     dlerror());
        using Entry = const CodecTable* (*)();
        const auto entry = reinterpret_cast<Entry>(dlsym(module, "rvp_image_codec_table"));
        if (!entry) throw std::runtime_error(std::string(RVP_IMAGE_CODECS_MODULE) + " has no rvp_image_codec_table");
        return entry();
    }();
    return *loaded;
}

}  // namespace

bool imencode(const std::string& ext, const cv::Mat& image, std::vector<unsigned char>& out) {
    return table().imencode(ext, image, out);
}

cv::Mat imdecode(const unsigned char* data, std::size_t size, int flags) { return table().imdecode(data, size, flags); }

cv::Mat imread(const std::string& path, int flags) { return table().imread(path, flags); }

bool imwrite(const std::string& path, const cv::Mat& image) { return table().imwrite(path, image); }

VideoWriter::VideoWriter(const std::string& path, const char (&fourcc)[5], double fps, cv::Size size) {
    const int code = fourcc[0] | fourcc[1] << 8 | fourcc[2] << 16 | fourcc[3] << 24;  // cv::VideoWriter::fourcc
    handle_ = table().video_open(path, code, fps, size);
}

VideoWriter::~VideoWriter() {
    if (handle_) table().video_close(handle_);
}

void VideoWriter::write(const cv::Mat& frame) {
    if (handle_) table().video_write(handle_, frame);
}

}  // namespace rvp::codecs
