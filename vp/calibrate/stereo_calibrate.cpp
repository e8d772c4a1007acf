#include "vp/calibrate/stereo_calibrate.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/input_error.h"
#include "rtl/common/image_codecs.h"
#include "rtl/common/stereo_folder.h"

namespace rvp::calibrate {

namespace fs = std::filesystem;

const char* const kModelChoices = "bouguet, bouguet5, rational, rational_prism";

namespace {

// Zhang's method: each view of a plane gives two constraints on the intrinsics, so five unknowns
// (fx, fy, cx, cy, skew) need three views; fewer pairs is not a calibration.
constexpr int kMinimumPairs = 3;

// cornerSubPix's search window (half size 5: 11x11 px), the size OpenCV's calibration samples use
// for 640x480 boards; it must stay inside one square.
const cv::Size kSubPixelWindow(5, 5);

int calibration_flags(DistortionModel model) {
    switch (model) {
    case DistortionModel::Bouguet: return cv::CALIB_FIX_K3;
    case DistortionModel::Bouguet5: return 0;
    case DistortionModel::Rational: return cv::CALIB_RATIONAL_MODEL;
    case DistortionModel::RationalPrism: return cv::CALIB_RATIONAL_MODEL | cv::CALIB_THIN_PRISM_MODEL;
    }
    return 0;
}

// A distortion vector long enough for the model, so OpenCV fits exactly its coefficients.
int coefficient_count(DistortionModel model) {
    switch (model) {
    case DistortionModel::Bouguet:
    case DistortionModel::Bouguet5: return 5;
    case DistortionModel::Rational: return 8;
    case DistortionModel::RationalPrism: return 12;
    }
    return 5;
}

std::string size_text(const cv::Size& s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

std::string board_text(const BoardSize& b) { return std::to_string(b.columns) + "x" + std::to_string(b.rows); }

// The output must be writable before minutes of work go into it.
void check_writable(const std::string& out) {
    if (out.empty()) throw InputError("--out: needs a file name (e.g. calib.yml)");
    const fs::path path(out);
    const std::string ext = path.extension().string();
    if (ext != ".yml" && ext != ".yaml" && ext != ".xml")
        throw InputError("--out " + out +
                         ": must end in .yml, .yaml or .xml (OpenCV FileStorage picks the format by it)");
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    std::error_code error;
    if (!fs::is_directory(dir, error))
        throw InputError("--out " + out + ": cannot write: the folder " + dir.string() + " does not exist");
    if (fs::is_directory(path, error)) throw InputError("--out " + out + ": cannot write: it is a folder");
    const bool exists = fs::exists(path, error);
    if (::access(exists ? path.c_str() : dir.c_str(), W_OK) != 0)
        throw InputError("--out " + out + ": cannot write: " + (exists ? "the file" : "the folder " + dir.string()) +
                         " is not writable");
}

struct PairFiles {
    std::string name;
    fs::path left, right;
};

// left<suffix> with right<suffix>, in suffix order; a left without its right is a rejected pair.
std::vector<PairFiles> list_pairs(const std::string& dir, std::vector<PairOutcome>& unpaired) {
    std::error_code error;
    if (!fs::is_directory(dir, error))
        throw InputError(dir + ": not a folder of chessboard pairs (left*/right* images)");
    std::map<std::string, PairFiles> pairs;
    for (const auto& [suffix, files] : scan_stereo_folder(dir))
        pairs[suffix] = {fs::path(suffix).stem().string(), files.left, files.right};
    if (pairs.empty())
        throw InputError(dir + ": no left*/right* images (left01.jpg pairs with right01.jpg; png, jpg, bmp, ppm, tif)");
    std::vector<PairFiles> out;
    for (auto& [suffix, p] : pairs) {
        if (!p.left.empty() && !p.right.empty()) {
            out.push_back(p);
            continue;
        }
        PairOutcome o;
        o.name = p.name;
        o.left_file = p.left.string();
        o.right_file = p.right.string();
        o.reason =
            p.left.empty() ? "no left" + suffix + " for right" + suffix : "no right" + suffix + " for left" + suffix;
        unpaired.push_back(o);
    }
    return out;
}

bool find_board(const cv::Mat& grey, const BoardSize& board, std::vector<cv::Point2f>& corners) {
    if (!cv::findChessboardCorners(grey, cv::Size(board.columns, board.rows), corners,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
        return false;
    cv::cornerSubPix(grey, corners, kSubPixelWindow, cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01));
    return true;
}

// findChessboardCorners numbers a board from any of its symmetric starting corners (two for a
// rectangular board, four for a square one), independently in each image. The right image's
// numbering must be the left's: of the symmetric renumberings, take the one whose left-to-right
// displacements agree best (partners move together by the disparity; wrong partners spread over
// the board).
void align_right_to_left(const BoardSize& board, const std::vector<cv::Point2f>& left,
                         std::vector<cv::Point2f>& right) {
    const int w = board.columns, h = board.rows;
    std::vector<std::function<int(int, int)>> orders = {
        [w](int c, int r) { return r * w + c; },                          // as found
        [w, h](int c, int r) { return (h - 1 - r) * w + (w - 1 - c); }};  // turned half way
    if (w == h) {
        orders.push_back([w](int c, int r) { return c * w + (w - 1 - r); });  // quarter turns
        orders.push_back([w](int c, int r) { return (w - 1 - c) * w + r; });
    }
    double best_spread = 0;
    std::vector<cv::Point2f> best;
    for (const auto& order : orders) {
        std::vector<cv::Point2f> candidate(right.size());
        cv::Point2d mean(0, 0);
        for (int r = 0; r < h; ++r)
            for (int c = 0; c < w; ++c) {
                candidate[r * w + c] = right[order(c, r)];
                mean += cv::Point2d(candidate[r * w + c] - left[r * w + c]);
            }
        mean /= static_cast<double>(left.size());
        double spread = 0;
        for (std::size_t k = 0; k < left.size(); ++k) {
            const cv::Point2d d = cv::Point2d(candidate[k] - left[k]) - mean;
            spread += d.dot(d);
        }
        if (best.empty() || spread < best_spread) best_spread = spread, best = candidate;
    }
    right = best;
}

// Both images side by side, each with its board (OpenCV's coloured corners when found, red
// circles around what was found otherwise) and a caption with the verdict.
void write_overlay(const std::string& path, const cv::Mat& left, const cv::Mat& right, const BoardSize& board,
                   const std::vector<cv::Point2f>& left_corners, bool left_found,
                   const std::vector<cv::Point2f>& right_corners, bool right_found, const std::string& caption) {
    auto colour = [](const cv::Mat& grey) {
        cv::Mat out;
        if (grey.empty()) return cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0));
        cv::cvtColor(grey, out, cv::COLOR_GRAY2BGR);
        return out;
    };
    cv::Mat l = colour(left), r = colour(right);
    if (!left_corners.empty())
        cv::drawChessboardCorners(l, cv::Size(board.columns, board.rows), left_corners, left_found);
    if (!right_corners.empty())
        cv::drawChessboardCorners(r, cv::Size(board.columns, board.rows), right_corners, right_found);
    if (r.rows != l.rows) cv::resize(r, r, cv::Size(r.cols * l.rows / std::max(r.rows, 1), l.rows));
    cv::Mat canvas;
    cv::hconcat(l, r, canvas);
    cv::putText(canvas, caption, cv::Point(8, 22), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
    cv::putText(canvas, caption, cv::Point(8, 22), cv::FONT_HERSHEY_SIMPLEX, 0.6,
                caption.rfind("rejected", 0) == 0 ? cv::Scalar(0, 0, 255) : cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
    if (!codecs::imwrite(path, canvas)) throw InputError(path + ": cannot write the overlay image");
}

// Mean distance of each corner to the epipolar line of its partner, both directions, in the
// undistorted images (same camera matrices), so the figure is the rig's, not the lenses'.
double mean_epipolar_error(const std::vector<std::vector<cv::Point2f>>& left,
                           const std::vector<std::vector<cv::Point2f>>& right, const cv::Mat& m1, const cv::Mat& d1,
                           const cv::Mat& m2, const cv::Mat& d2, const cv::Mat& fundamental) {
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t v = 0; v < left.size(); ++v) {
        std::vector<cv::Point2f> l, r;
        cv::undistortPoints(left[v], l, m1, d1, cv::noArray(), m1);
        cv::undistortPoints(right[v], r, m2, d2, cv::noArray(), m2);
        std::vector<cv::Vec3f> lines_in_right, lines_in_left;
        cv::computeCorrespondEpilines(l, 1, fundamental, lines_in_right);
        cv::computeCorrespondEpilines(r, 2, fundamental, lines_in_left);
        for (std::size_t k = 0; k < l.size(); ++k) {
            // computeCorrespondEpilines normalises a^2 + b^2 = 1: the value is the distance.
            sum += std::abs(lines_in_right[k].dot(cv::Vec3f(r[k].x, r[k].y, 1.f)));
            sum += std::abs(lines_in_left[k].dot(cv::Vec3f(l[k].x, l[k].y, 1.f)));
            count += 2;
        }
    }
    return count ? sum / static_cast<double>(count) : 0.0;
}

stereo::CameraIntrinsics intrinsics_of(const cv::Mat& m, const cv::Mat& d) {
    stereo::CameraIntrinsics c;
    c.fx = m.at<double>(0, 0);
    c.fy = m.at<double>(1, 1);
    c.cx = m.at<double>(0, 2);
    c.cy = m.at<double>(1, 2);
    c.skew = m.at<double>(0, 1) / c.fx;
    stereo::set_distortion(c, std::vector<double>(d.begin<double>(), d.end<double>()));
    return c;
}

}  // namespace

const char* model_name(DistortionModel model) {
    switch (model) {
    case DistortionModel::Bouguet: return "bouguet";
    case DistortionModel::Bouguet5: return "bouguet5";
    case DistortionModel::Rational: return "rational";
    case DistortionModel::RationalPrism: return "rational_prism";
    }
    return "";
}

BoardSize parse_board(const std::string& text) {
    const auto x = text.find_first_of("xX");
    auto whole = [](const std::string& s, int& v) {
        if (s.empty() || s.size() > 4 ||
            !std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; }))
            return false;
        v = std::stoi(s);
        return true;
    };
    BoardSize b;
    if (x == std::string::npos || !whole(text.substr(0, x), b.columns) || !whole(text.substr(x + 1), b.rows) ||
        b.columns < 3 || b.rows < 3)
        throw InputError("--board '" + text +
                         "': must be COLUMNSxROWS of inner corners, each at least 3 (e.g. 9x6 for a board of 10x7 "
                         "squares)");
    return b;
}

double parse_length_mm(const std::string& text) {
    const char* begin = text.c_str();
    char* end = nullptr;
    const double value = std::strtod(begin, &end);
    const std::string unit(end);
    const double scale = unit.empty() || unit == "mm" ? 1.0 : unit == "cm" ? 10.0 : unit == "m" ? 1000.0 : 0.0;
    if (end == begin || scale == 0 || !std::isfinite(value) || !(value > 0))
        throw InputError("--square '" + text +
                         "': must be the side of one square, a length > 0 in mm, cm or m (e.g. 25mm, 2.5cm, 0.025m; "
                         "a bare number is mm)");
    return value * scale;
}

DistortionModel parse_model(const std::string& text) {
    for (DistortionModel m : {DistortionModel::Bouguet, DistortionModel::Bouguet5, DistortionModel::Rational,
                              DistortionModel::RationalPrism})
        if (text == model_name(m)) return m;
    throw InputError("--model '" + text + "': not a distortion model; allowed: " + kModelChoices);
}

Result calibrate(const Options& options, const std::function<void(const std::string&)>& progress) {
    const auto start = std::chrono::steady_clock::now();
    auto say = [&progress](const std::string& text) {
        if (progress) progress(text);
    };
    if (options.board.columns < 3 || options.board.rows < 3)
        throw InputError("--board " + board_text(options.board) + ": each side needs at least 3 inner corners");
    if (!(options.square_mm > 0) || !std::isfinite(options.square_mm))
        throw InputError("--square: must be a length > 0");
    check_writable(options.out);

    Result result;
    std::vector<PairOutcome> unpaired;
    const std::vector<PairFiles> files = list_pairs(options.dir, unpaired);
    if (options.overlays) {
        fs::path dir = options.overlay_dir;
        if (dir.empty()) {
            fs::path out(options.out);
            dir = out.parent_path() / (out.stem().string() + "_overlays");
        }
        std::error_code error;
        fs::create_directories(dir, error);
        if (error || ::access(dir.c_str(), W_OK) != 0)
            throw InputError("--overlays " + dir.string() + ": cannot create or write this folder");
        result.overlay_dir = dir.string();
    }

    const std::string board = board_text(options.board);
    std::vector<std::vector<cv::Point2f>> left_points, right_points;
    std::vector<std::size_t> used_index;  // into result.pairs, per view
    cv::Size image_size;
    for (std::size_t i = 0; i < files.size(); ++i) {
        const PairFiles& f = files[i];
        say("finding the " + board + " board: pair " + std::to_string(i + 1) + "/" + std::to_string(files.size()) +
            " (" + f.left.filename().string() + ")");
        PairOutcome o;
        o.name = f.name;
        o.left_file = f.left.string();
        o.right_file = f.right.string();
        const cv::Mat left = codecs::imread(o.left_file, cv::IMREAD_GRAYSCALE);
        const cv::Mat right = codecs::imread(o.right_file, cv::IMREAD_GRAYSCALE);
        std::vector<cv::Point2f> lc, rc;
        bool left_found = false, right_found = false;
        if (left.empty() || right.empty()) {
            o.reason = "cannot read " + (left.empty() ? f.left : f.right).filename().string() + " as an image";
        } else if (left.size() != right.size()) {
            o.reason = "the left image is " + size_text(left.size()) + ", the right " + size_text(right.size());
        } else if (!image_size.empty() && left.size() != image_size) {
            o.reason = "the images are " + size_text(left.size()) + ", the first pair's " + size_text(image_size);
        } else {
            left_found = find_board(left, options.board, lc);
            right_found = find_board(right, options.board, rc);
            if (!left_found || !right_found)
                o.reason = "no " + board + " board found in the " +
                           (!left_found && !right_found ? "left or the right"
                            : !left_found               ? "left"
                                                        : "right") +
                           " image";
        }
        o.used = o.reason.empty();
        if (o.used) {
            if (image_size.empty()) image_size = left.size();
            align_right_to_left(options.board, lc, rc);
            left_points.push_back(lc);
            right_points.push_back(rc);
            used_index.push_back(result.pairs.size());
        }
        if (options.overlays) {
            o.overlay = (fs::path(result.overlay_dir) / ("pair_" + f.name + ".png")).string();
            write_overlay(
                o.overlay, left, right, options.board, lc, left_found, rc, right_found,
                "pair " + f.name + (o.used ? ": " + board + " board in both images" : ": rejected, " + o.reason));
        }
        result.pairs.push_back(o);
    }
    for (const PairOutcome& o : unpaired) result.pairs.push_back(o);
    std::stable_sort(result.pairs.begin(), result.pairs.end(),
                     [](const PairOutcome& a, const PairOutcome& b) { return a.name < b.name; });
    result.used_pairs = static_cast<int>(left_points.size());
    if (result.used_pairs < kMinimumPairs) {
        std::string rejected;
        for (const PairOutcome& o : result.pairs)
            if (!o.used) rejected += "\n  pair " + o.name + ": " + o.reason;
        throw InputError(options.dir + ": " + std::to_string(result.used_pairs) + " of " +
                         std::to_string(result.pairs.size()) + " pairs show the " + board +
                         " board in both images; a calibration needs at least " + std::to_string(kMinimumPairs) +
                         " (check --board: inner corners, columns x rows)" + rejected);
    }

    std::vector<cv::Point3f> model;
    for (int r = 0; r < options.board.rows; ++r)
        for (int c = 0; c < options.board.columns; ++c)
            model.emplace_back(static_cast<float>(c * options.square_mm), static_cast<float>(r * options.square_mm),
                               0.f);
    const std::vector<std::vector<cv::Point3f>> board_points(left_points.size(), model);
    const int flags = calibration_flags(options.model);
    const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12);
    cv::Mat m1, m2;
    cv::Mat d1 = cv::Mat::zeros(1, coefficient_count(options.model), CV_64F), d2 = d1.clone();
    std::vector<cv::Mat> rotations, translations;
    say("fitting the left camera (" + std::to_string(result.used_pairs) + " views, " + model_name(options.model) + ")");
    result.left_rms_px =
        cv::calibrateCamera(board_points, left_points, image_size, m1, d1, rotations, translations, flags, criteria);
    say("fitting the right camera");
    result.right_rms_px =
        cv::calibrateCamera(board_points, right_points, image_size, m2, d2, rotations, translations, flags, criteria);
    say("fitting the stereo rig");
    cv::Mat r, t, per_view;
    result.stereo_rms_px =
        cv::stereoCalibrate(board_points, left_points, right_points, m1, d1, m2, d2, image_size, r, t, result.essential,
                            result.fundamental, per_view, flags | cv::CALIB_USE_INTRINSIC_GUESS, criteria);
    for (std::size_t v = 0; v < used_index.size(); ++v) {
        PairOutcome& o = result.pairs[used_index[v]];
        o.left_rms_px = per_view.at<double>(static_cast<int>(v), 0);
        o.right_rms_px = per_view.at<double>(static_cast<int>(v), 1);
    }
    result.mean_epipolar_error_px = mean_epipolar_error(left_points, right_points, m1, d1, m2, d2, result.fundamental);

    stereo::StereoCalibration& c = result.calibration;
    c.left = intrinsics_of(m1, d1);
    c.right = intrinsics_of(m2, d2);
    for (int i = 0; i < 3; ++i) {
        c.T(i) = t.at<double>(i);
        for (int j = 0; j < 3; ++j) c.R(i, j) = r.at<double>(i, j);
    }
    c.image_width = image_size.width;
    c.image_height = image_size.height;
    result.baseline_mm = c.T.norm();
    result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

void write_calibration_file(const Options& options, const Result& result) {
    cv::FileStorage storage;
    try {
        storage.open(options.out, cv::FileStorage::WRITE);
    } catch (const cv::Exception& e) {
        throw InputError(options.out + ": cannot write the calibration file (" + e.err + ")");
    }
    if (!storage.isOpened()) throw InputError(options.out + ": cannot write the calibration file");
    storage.writeComment("robot-vp calibrate " + options.dir +
                         ": OpenCV FileStorage, Bouguet's / OpenCV's conventions.");
    storage.writeComment(
        "M1 D1 left camera, M2 D2 right; D in OpenCV's order k1 k2 p1 p2 k3 [k4 k5 k6 [s1 s2 s3 s4]].");
    storage.writeComment("X_right = R X_left + T; T in millimetres (T_unit), the unit of the board's square.");
    stereo::write_stereo_calibration(storage, result.calibration);
    storage << "E" << result.essential << "F" << result.fundamental;
    storage << "model" << model_name(options.model);
    storage << "board_inner_corners" << board_text(options.board);
    storage << "square_mm" << options.square_mm;
    storage << "rms_left_px" << result.left_rms_px << "rms_right_px" << result.right_rms_px;
    storage << "rms_stereo_px" << result.stereo_rms_px;
    storage << "mean_epipolar_error_px" << result.mean_epipolar_error_px;
    storage << "baseline_mm" << result.baseline_mm;
    storage << "pairs_used"
            << "[";
    for (const PairOutcome& o : result.pairs)
        if (o.used) storage << o.name;
    storage << "]";
    storage << "pairs_rejected"
            << "[";
    for (const PairOutcome& o : result.pairs)
        if (!o.used)
            storage << "{"
                    << "pair" << o.name << "reason" << o.reason << "}";
    storage << "]";
}

}  // namespace rvp::calibrate
