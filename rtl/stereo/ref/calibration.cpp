#include "rtl/stereo/ref/calibration.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <fstream>
#include <map>

#include <Eigen/LU>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <yaml-cpp/yaml.h>

#include "core/input_error.h"
#include "core/input_file.h"

namespace rvp::stereo {
namespace {

std::string joined(const std::vector<std::string>& paths) {
    std::string out;
    for (const auto& p : paths) out += (out.empty() ? "" : ", ") + p;
    return out;
}

std::string shape(const cv::Mat& m) { return std::to_string(m.rows) + "x" + std::to_string(m.cols); }

std::string coefficient_list() {
    std::string out;
    for (const char* name : kDistortionNames) out += (out.empty() ? "" : " ") + std::string(name);
    return out;
}

// The matrices of every file, the latest file winning; remembers which file gave each one.
struct Found {
    cv::Mat value;
    std::string file;
};

// A YAML calibration file is read with yaml-cpp, not OpenCV: OpenCV 4.6's YAML parser loops
// forever on some malformed files (two found by tests/fuzz, regressions/calibration/parser_hang*.yml)
// and gives no line numbers. Same keys and layout as OpenCV's (!!opencv-matrix: rows, cols, dt,
// data). OpenCV's "%YAML:1.0" first line is not YAML 1.2's directive syntax: it is blanked,
// keeping the line numbers. Returns false for an XML file, left to OpenCV.
bool read_yaml_file(const std::string& path, std::map<std::string, Found>& found,
                    std::map<std::string, Found>& scalars) {
    std::string text = read_input_file(path, input_limit::kText, "calibration file");
    const std::size_t first = text.find_first_not_of(" \t\r\n");
    if (first != std::string::npos && text[first] == '<') return false;
    if (text.rfind("%YAML:", 0) == 0) text.erase(0, std::min(text.find('\n'), text.size()));
    YAML::Node loaded;
    try {
        loaded = YAML::Load(text);
    } catch (const YAML::Exception& e) {
        throw InputError(Origin{path, e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg);
    }
    const YAML::Node& root = loaded;  // const: lookups insert nothing
    if (!root.IsMap()) throw InputError(path + ": a calibration file must be a YAML mapping (M1 D1 M2 D2 R T)");
    auto at = [&](const YAML::Node& n) { return Origin{path, n.Mark().line + 1, n.Mark().column + 1}; };
    // Every matrix here is at most 3x3 or 1x14 (D).
    constexpr int kMaxDimension = 16;
    for (const char* name : {"M1", "D1", "M2", "D2", "R", "T"}) {
        const YAML::Node node = root[name];
        if (!node || node.IsNull()) continue;
        const std::string what = std::string(name) + " is not an opencv-matrix (rows, cols, dt and data)";
        if (!node.IsMap() || !node["rows"] || !node["cols"] || !node["data"] || !node["data"].IsSequence())
            throw InputError(at(node), what);
        int rows = 0, cols = 0;
        try {
            rows = node["rows"].as<int>();
            cols = node["cols"].as<int>();
        } catch (const YAML::Exception&) {
            throw InputError(at(node), what);
        }
        if (rows < 1 || rows > kMaxDimension || cols < 1 || cols > kMaxDimension)
            throw InputError(at(node), std::string(name) + " is " + std::to_string(rows) + "x" + std::to_string(cols) +
                                           "; allowed: 1.." + std::to_string(kMaxDimension) + " rows and columns");
        const YAML::Node data = node["data"];
        if (data.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols))
            throw InputError(at(data), std::string(name) + " has " + std::to_string(data.size()) + " values for " +
                                           std::to_string(rows) + "x" + std::to_string(cols));
        cv::Mat m(rows, cols, CV_64F);
        for (int i = 0; i < rows * cols; ++i) {
            const YAML::Node v = data[static_cast<std::size_t>(i)];
            double value = 0;
            try {
                value = v.as<double>();
            } catch (const YAML::Exception&) {
                throw InputError(at(v),
                                 std::string(name) + " holds '" + (v.IsScalar() ? v.Scalar() : "") + "', not a number");
            }
            if (!std::isfinite(value)) throw InputError(at(v), std::string(name) + " holds a value that is not finite");
            m.at<double>(i / cols, i % cols) = value;
        }
        found[name] = Found{m, path};
    }
    if (const YAML::Node unit = root["T_unit"]; unit && !unit.IsNull()) {
        const std::string text_unit = unit.IsScalar() ? unit.Scalar() : std::string();
        const double mm = text_unit == "mm" ? 1.0 : text_unit == "cm" ? 10.0 : text_unit == "m" ? 1000.0 : 0.0;
        if (mm == 0) throw InputError(at(unit), "T_unit must be mm, cm or m (the unit of T)");
        if (auto t = found.find("T"); t != found.end() && t->second.file == path) t->second.value *= mm;
    }
    for (const char* name : {"image_width", "image_height"}) {
        const YAML::Node node = root[name];
        if (!node || node.IsNull()) continue;
        int value = 0;
        try {
            value = node.as<int>();
        } catch (const YAML::Exception&) {
            throw InputError(at(node), std::string(name) + " must be an integer");
        }
        scalars[name] = Found{cv::Mat(1, 1, CV_64F, cv::Scalar(value)), path};
    }
    return true;
}

void read_file(const std::string& path, std::map<std::string, Found>& found, std::map<std::string, Found>& scalars) {
    check_input_file(path, input_limit::kText, "calibration file");
    if (read_yaml_file(path, found, scalars)) return;
    cv::FileStorage storage;
    try {
        if (!storage.open(path, cv::FileStorage::READ))
            throw InputError(path + ": cannot open calibration file (missing or unreadable)");
    } catch (const cv::Exception& e) {
        throw InputError(path + ": not a valid OpenCV YAML/XML calibration file (" + e.err + ")");
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        // OpenCV's parser also lets standard exceptions out: a std::length_error for a broken
        // header (found by tests/fuzz).
        throw InputError(path + ": not a valid OpenCV YAML/XML calibration file (" + e.what() + ")");
    }
    for (const char* name : {"M1", "D1", "M2", "D2", "R", "T"}) {
        const cv::FileNode node = storage[name];
        if (node.empty() || node.isNone()) continue;
        // The header is checked before OpenCV reads the matrix: it allocates rows x cols as the
        // file says (`rows: s` reads as 2^31 - 1: a 48 GiB allocation, found by tests/fuzz).
        // Every matrix here is at most 3x3 or 1x14 (D).
        constexpr int kMaxDimension = 16;
        if (!node.isMap()) throw InputError(path + ": " + name + " is not an opencv-matrix (rows, cols, dt and data)");
        cv::Mat m;
        try {
            const cv::FileNode rows = node["rows"], cols = node["cols"], data = node["data"];
            if (!rows.isInt() || !cols.isInt() || !data.isSeq())
                throw InputError(path + ": " + name + " is not an opencv-matrix (rows, cols, dt and data)");
            const int row_count = static_cast<int>(rows), col_count = static_cast<int>(cols);
            if (row_count < 1 || row_count > kMaxDimension || col_count < 1 || col_count > kMaxDimension)
                throw InputError(path + ": " + name + " is " + std::to_string(row_count) + "x" +
                                 std::to_string(col_count) + "; allowed: 1.." + std::to_string(kMaxDimension) +
                                 " rows and columns");
            if (data.size() != static_cast<std::size_t>(row_count) * static_cast<std::size_t>(col_count))
                throw InputError(path + ": " + name + " has " + std::to_string(data.size()) + " values for " +
                                 std::to_string(row_count) + "x" + std::to_string(col_count));
            node >> m;
        } catch (const cv::Exception& e) {
            throw InputError(path + ": " + name + " is not an opencv-matrix (" + e.err + ")");
        } catch (const InputError&) {
            throw;
        } catch (const std::exception& e) {
            throw InputError(path + ": " + name + " is not an opencv-matrix (" + e.what() + ")");
        }
        if (m.empty() || m.channels() != 1)
            throw InputError(path + ": " + name + " is not a one-channel opencv-matrix");
        cv::Mat as_double;
        m.convertTo(as_double, CV_64F);
        for (int r = 0; r < as_double.rows; ++r)
            for (int c = 0; c < as_double.cols; ++c)
                if (!std::isfinite(as_double.at<double>(r, c)))
                    throw InputError(path + ": " + name + " holds a value that is not finite");
        found[name] = Found{as_double, path};
    }
    const cv::FileNode unit = storage["T_unit"];
    if (!unit.empty() && !unit.isNone()) {
        const std::string text = unit.isString() ? static_cast<std::string>(unit) : std::string();
        const double mm = text == "mm" ? 1.0 : text == "cm" ? 10.0 : text == "m" ? 1000.0 : 0.0;
        if (mm == 0) throw InputError(path + ": T_unit must be mm, cm or m (the unit of T)");
        // The unit belongs to this file's T (with several files another may hold it).
        if (auto t = found.find("T"); t != found.end() && t->second.file == path) t->second.value *= mm;
    }
    for (const char* name : {"image_width", "image_height"}) {
        const cv::FileNode node = storage[name];
        if (node.empty() || node.isNone()) continue;
        if (!node.isInt()) throw InputError(path + ": " + name + " must be an integer");
        scalars[name] = Found{cv::Mat(1, 1, CV_64F, cv::Scalar(static_cast<int>(node))), path};
    }
}

const Found& require(const std::map<std::string, Found>& found, const char* name,
                     const std::vector<std::string>& paths) {
    auto it = found.find(name);
    if (it == found.end())
        throw InputError(joined(paths) + ": missing matrix " + name + " (a stereo calibration needs M1 D1 M2 D2 R T)");
    return it->second;
}

CameraIntrinsics intrinsics(const Found& m, const Found& d, const char* m_name, const char* d_name) {
    const cv::Mat& k = m.value;
    if (k.rows != 3 || k.cols != 3) throw InputError(m.file + ": " + m_name + " is " + shape(k) + ", must be 3x3");
    if (!(k.at<double>(0, 0) > 0) || !(k.at<double>(1, 1) > 0) || k.at<double>(1, 0) != 0 || k.at<double>(2, 0) != 0 ||
        k.at<double>(2, 1) != 0 || k.at<double>(2, 2) != 1)
        throw InputError(m.file + ": " + m_name + " is not a camera matrix [fx s cx; 0 fy cy; 0 0 1] with fx, fy > 0");
    CameraIntrinsics c;
    c.fx = k.at<double>(0, 0);
    c.fy = k.at<double>(1, 1);
    c.cx = k.at<double>(0, 2);
    c.cy = k.at<double>(1, 2);
    c.skew = k.at<double>(0, 1) / c.fx;
    const cv::Mat& dist = d.value;
    const int count = static_cast<int>(dist.total());
    const bool opencv_length =
        std::find(std::begin(kDistortionLengths), std::end(kDistortionLengths), count) != std::end(kDistortionLengths);
    if ((dist.rows != 1 && dist.cols != 1) || !opencv_length)
        throw InputError(d.file + ": " + d_name + " is " + shape(dist) +
                         ", must be a vector of 4, 5, 8, 12 or 14 coefficients (OpenCV's order: " + coefficient_list() +
                         ")");
    set_distortion(c, std::vector<double>(dist.begin<double>(), dist.end<double>()));
    return c;
}

}  // namespace

const char* const kDistortionNames[kDistortionCoefficients] = {"k1", "k2", "p1", "p2", "k3", "k4",    "k5",
                                                               "k6", "s1", "s2", "s3", "s4", "tau_x", "tau_y"};

std::vector<double> distortion_coefficients(const CameraIntrinsics& c) {
    return {c.k1, c.k2, c.p1, c.p2, c.k3, c.k4, c.k5, c.k6, c.s1, c.s2, c.s3, c.s4, c.tau_x, c.tau_y};
}

std::vector<double> distortion_vector(const CameraIntrinsics& camera) {
    std::vector<double> all = distortion_coefficients(camera);
    int used = 0;
    for (int i = 0; i < kDistortionCoefficients; ++i)
        if (all[i] != 0) used = i + 1;
    for (int length : kDistortionLengths)
        if (length >= std::max(used, 5)) {
            all.resize(length);
            break;
        }
    return all;
}

void set_distortion(CameraIntrinsics& c, const std::vector<double>& v) {
    if (std::find(std::begin(kDistortionLengths), std::end(kDistortionLengths), static_cast<int>(v.size())) ==
        std::end(kDistortionLengths))
        throw InputError("a distortion vector has " + std::to_string(v.size()) +
                         " coefficients; OpenCV's lengths are 4, 5, 8, 12 and 14 (" + coefficient_list() + ")");
    double* const fields[kDistortionCoefficients] = {&c.k1, &c.k2, &c.p1, &c.p2, &c.k3, &c.k4,    &c.k5,
                                                     &c.k6, &c.s1, &c.s2, &c.s3, &c.s4, &c.tau_x, &c.tau_y};
    for (int i = 0; i < kDistortionCoefficients; ++i) *fields[i] = i < static_cast<int>(v.size()) ? v[i] : 0.0;
}

int first_non_bouguet_coefficient(const CameraIntrinsics& camera) {
    const std::vector<double> all = distortion_coefficients(camera);
    for (int i = 5; i < kDistortionCoefficients; ++i)
        if (all[i] != 0) return i;
    return -1;
}

StereoCalibrationFile read_stereo_calibration(const std::vector<std::string>& paths) {
    if (paths.empty()) throw InputError("no calibration file given");
    std::map<std::string, Found> found, scalars;
    for (const auto& path : paths) read_file(path, found, scalars);

    StereoCalibrationFile file;
    StereoCalibration& out = file.calibration;
    out.left = intrinsics(require(found, "M1", paths), require(found, "D1", paths), "M1", "D1");
    out.right = intrinsics(require(found, "M2", paths), require(found, "D2", paths), "M2", "D2");

    const bool has_r = found.count("R") != 0, has_t = found.count("T") != 0;
    if (has_r != has_t)
        throw InputError(joined(paths) + ": has " + (has_r ? "R but no T" : "T but no R") +
                         " (the extrinsics need both, or neither for intrinsics alone)");
    file.has_extrinsics = has_r;
    if (has_r) {
        const Found& r = found.at("R");
        cv::Mat rotation = r.value;
        if (rotation.total() == 3) {
            cv::Mat matrix;
            cv::Rodrigues(rotation.reshape(1, 3), matrix);  // a rotation vector, as solvePnP writes
            rotation = matrix;
        } else if (rotation.rows != 3 || rotation.cols != 3) {
            throw InputError(r.file + ": R is " + shape(rotation) + ", must be 3x3 (or a 3-element rotation vector)");
        }
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) out.R(i, j) = rotation.at<double>(i, j);
        // The thesis prints R to 4 decimals, so allow that much deviation from a true rotation.
        const double deviation = (out.R.transpose() * out.R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
        if (deviation > 1e-2 || out.R.determinant() < 0)
            throw InputError(r.file + ": R is not a rotation matrix (|R^T R - I| = " + std::to_string(deviation) +
                             ", det = " + std::to_string(out.R.determinant()) + ")");

        const Found& t = found.at("T");
        if (t.value.total() != 3 || (t.value.rows != 1 && t.value.cols != 1))
            throw InputError(t.file + ": T is " + shape(t.value) + ", must be 3x1");
        for (int i = 0; i < 3; ++i) out.T(i) = t.value.at<double>(i);
        if (out.T.norm() == 0) throw InputError(t.file + ": T is zero; the cameras need a baseline");
    }

    for (const char* name : {"image_width", "image_height"}) {
        const auto it = scalars.find(name);
        if (it == scalars.end()) continue;
        const int v = static_cast<int>(it->second.value.at<double>(0));
        if (v <= 0) throw InputError(it->second.file + ": " + name + " must be > 0");
        (std::string(name) == "image_width" ? out.image_width : out.image_height) = v;
        file.has_image_size = true;
    }
    return file;
}

StereoCalibration load_stereo_calibration(const std::vector<std::string>& paths) {
    StereoCalibrationFile file = read_stereo_calibration(paths);
    if (!file.has_extrinsics)
        throw InputError(joined(paths) + ": missing matrix R (a stereo calibration needs M1 D1 M2 D2 R T)");
    return file.calibration;
}

StereoCalibration load_stereo_calibration(const std::string& path) {
    return load_stereo_calibration(std::vector<std::string>{path});
}

void write_stereo_calibration(cv::FileStorage& storage, const StereoCalibration& c) {
    auto camera_matrix = [](const CameraIntrinsics& k) {
        return cv::Mat(cv::Matx33d(k.fx, k.skew * k.fx, k.cx, 0, k.fy, k.cy, 0, 0, 1));
    };
    auto distortion = [](const CameraIntrinsics& k) { return cv::Mat(distortion_vector(k), true).reshape(1, 1); };
    cv::Mat r(3, 3, CV_64F), t(3, 1, CV_64F);
    for (int i = 0; i < 3; ++i) {
        t.at<double>(i) = c.T(i);
        for (int j = 0; j < 3; ++j) r.at<double>(i, j) = c.R(i, j);
    }
    storage << "image_width" << c.image_width << "image_height" << c.image_height;
    storage << "M1" << camera_matrix(c.left) << "D1" << distortion(c.left);
    storage << "M2" << camera_matrix(c.right) << "D2" << distortion(c.right);
    storage << "R" << r << "T" << t << "T_unit"
            << "mm";
}

void save_stereo_calibration(const StereoCalibration& c, const std::string& path) {
    cv::FileStorage storage;
    try {
        storage.open(path, cv::FileStorage::WRITE);
    } catch (const cv::Exception& e) {
        throw InputError(path + ": cannot write calibration file (" + e.err + ")");
    }
    if (!storage.isOpened()) throw InputError(path + ": cannot write calibration file");
    write_stereo_calibration(storage, c);
}

StereoCalibration thesis_calibration() {
    StereoCalibration c;
    c.left =
        CameraIntrinsics{765.72805, 767.65633, 319.57713, 192.06768, 0.0, -0.12995, 0.08416, 0.00208, 0.00449, 0.0};
    c.right =
        CameraIntrinsics{772.77627, 774.91315, 306.84305, 195.22386, 0.0, -0.12112, 0.14237, 0.00167, 0.00133, 0.0};
    c.R << 1.0, -0.0014, -0.0098, 0.0012, 0.9998, -0.0203, 0.0098, 0.0203, 0.9997;
    c.T << -119.02822, -2.57842, -6.2994;
    return c;
}

}  // namespace rvp::stereo
