// Calibration files, Bouguet distortion removal and midpoint triangulation, against OpenCV and
// against the chessboard's own geometry (adjacent corners 25 mm apart).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include <unistd.h>

#include <opencv2/calib3d.hpp>

#include "tests/stereo/chessboard_pairs.h"
#include "core/input_error.h"
#include "rtl/stereo/ref/triangulation.h"

using namespace rvp::stereo;
using namespace rvp::stereo::testing;

namespace {

cv::Matx33d camera_matrix(const CameraIntrinsics& k) {
    return cv::Matx33d(k.fx, k.skew * k.fx, k.cx, 0, k.fy, k.cy, 0, 0, 1);
}
cv::Matx<double, 1, 5> distortion(const CameraIntrinsics& k) {
    return cv::Matx<double, 1, 5>(k.k1, k.k2, k.p1, k.p2, k.k3);
}

std::vector<cv::Point2d> opencv_undistort(const CameraIntrinsics& k, const std::vector<cv::Point2f>& px) {
    std::vector<cv::Point2f> out;
    cv::undistortPoints(px, out, camera_matrix(k), distortion(k), cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-14));
    return std::vector<cv::Point2d>(out.begin(), out.end());
}

std::string temp_path(const std::string& name) {
    return std::string(RVP_BINARY_DIR) + "/stereo_" + std::to_string(::getpid()) + "_" + name;
}

std::string write_file(const std::string& name, const std::string& text) {
    const std::string path = temp_path(name);
    std::ofstream(path) << text;
    return path;
}

void expect_input_error(const std::string& path, const std::string& reason) {
    try {
        load_stereo_calibration(path);
        ADD_FAILURE() << "no error for " << path;
    } catch (const rvp::InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(path), std::string::npos) << what;
        EXPECT_NE(what.find(reason), std::string::npos) << what;
    }
    std::remove(path.c_str());
}

const char* kMatrix33 = "   rows: 3\n   cols: 3\n   dt: d\n   data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]\n";
const char* kVector5 = "   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n";

std::string calibration_text(const std::string& d1_body, bool with_m2) {
    std::string t = "%YAML:1.0\nM1: !!opencv-matrix\n" + std::string(kMatrix33) + "D1: !!opencv-matrix\n" + d1_body;
    if (with_m2) t += "M2: !!opencv-matrix\n" + std::string(kMatrix33);
    t += "D2: !!opencv-matrix\n" + std::string(kVector5);
    t += "R: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]\n";
    t += "T: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ -100., 0., 0. ]\n";
    return t;
}

}  // namespace

TEST(StereoCalibrationFile, ThesisFileHoldsTable31) {
    const StereoCalibration file = load_stereo_calibration(RVP_STEREO_THESIS_CALIBRATION);
    const StereoCalibration table = thesis_calibration();
    EXPECT_EQ(file.left.fx, table.left.fx);
    EXPECT_EQ(file.right.cy, table.right.cy);
    EXPECT_EQ(file.left.p2, 0.00449);
    EXPECT_EQ(file.right.k2, 0.14237);
    EXPECT_EQ(file.left.k3, 0.0);
    EXPECT_EQ((file.R - table.R).norm(), 0.0);
    EXPECT_EQ((file.T - table.T).norm(), 0.0);
    // docs/thesis.md 4.1: T_TV = -R^T T = (119.09, 2.54, 5.08) mm.
    const Eigen::Vector3d centre = file.right_centre_in_left();
    EXPECT_NEAR(centre.x(), 119.09, 0.01);
    EXPECT_NEAR(centre.y(), 2.54, 0.01);
    EXPECT_NEAR(centre.z(), 5.08, 0.01);
}

TEST(StereoCalibrationFile, SaveAndLoadRoundTrip) {
    const std::string path = temp_path("roundtrip.yml");
    save_stereo_calibration(thesis_calibration(), path);
    const StereoCalibration back = load_stereo_calibration(path);
    std::remove(path.c_str());
    EXPECT_EQ(back.left.k1, thesis_calibration().left.k1);
    EXPECT_EQ((back.T - thesis_calibration().T).norm(), 0.0);
}

TEST(StereoCalibrationFile, BadFilesNameTheFileAndTheReason) {
    expect_input_error(temp_path("does_not_exist.yml"), "cannot open");
    expect_input_error(write_file("garbage.yml", "%YAML:1.0\nM1: [ unterminated\n"),
                       "YAML syntax");  // with its line and column
    expect_input_error(write_file("no_m2.yml", calibration_text(kVector5, false)), "missing matrix M2");
    expect_input_error(
        write_file("short_d1.yml",
                   calibration_text("   rows: 1\n   cols: 3\n   dt: d\n   data: [ 0., 0., 0. ]\n", true)),
        "D1 is 1x3");
    // OpenCV's lengths are 4, 5, 8, 12 and 14 (tests/calibrate reads the longer models).
    expect_input_error(
        write_file("six.yml",
                   calibration_text("   rows: 1\n   cols: 6\n   dt: d\n   data: [ 0., 0., 0., 0., 0., 0.1 ]\n", true)),
        "must be a vector of 4, 5, 8, 12 or 14 coefficients");
}

TEST(StereoTriangulation, UndistortionAgreesWithOpenCV) {
    RVP_REQUIRE_TEST_DATA(chessboard_data_missing());
    // Strong distortion (k1 = -0.27) on real board corners near the image edges: after 20 fixed-point
    // steps (Bouguet's count) the inverse must agree with OpenCV's converged one to 1e-3 px.
    const StereoCalibration& c = estimated_calibration();
    const Rig<double> rig = make_rig<double>(c);
    const Rig<float> rig_f = make_rig<float>(c);
    double worst = 0, worst_f = 0;
    for (const auto& p : chessboard_pairs()) {
        const auto reference = opencv_undistort(c.left, p.left_corners);
        for (std::size_t k = 0; k < reference.size(); ++k) {
            const auto mine = undistort_normalised(rig.left, double(p.left_corners[k].x), double(p.left_corners[k].y));
            const auto mine_f = undistort_normalised(rig_f.left, p.left_corners[k].x, p.left_corners[k].y);
            worst = std::max(worst, std::hypot(mine.x() - reference[k].x, mine.y() - reference[k].y) * c.left.fx);
            worst_f =
                std::max(worst_f, std::hypot(mine_f.x() - reference[k].x, mine_f.y() - reference[k].y) * c.left.fx);
        }
    }
    std::printf("undistortion vs cv::undistortPoints: max %.2e px (double), %.2e px (float)\n", worst, worst_f);
    EXPECT_LT(worst, 1e-3);
    EXPECT_LT(worst_f, 2e-3);
}

TEST(StereoTriangulation, ExactOnSyntheticRaysWithTheThesisRig) {
    // Points projected through the thesis rig with OpenCV come back to within float/double rounding.
    const StereoCalibration c = thesis_calibration();
    cv::Matx33d r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r(i, j) = c.R(i, j);
    cv::Vec3d rvec;
    cv::Rodrigues(r, rvec);
    // Re-orthonormalised R (the thesis prints 4 decimals) is what OpenCV projects with.
    cv::Matx33d r_exact;
    cv::Rodrigues(rvec, r_exact);
    StereoCalibration exact = c;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) exact.R(i, j) = r_exact(i, j);
    const Rig<double> rig_exact = make_rig<double>(exact);
    const Rig<float> rig_exact_f = make_rig<float>(exact);
    cv::RNG rng(3);
    std::vector<cv::Point3d> points;
    for (int k = 0; k < 200; ++k)
        points.emplace_back(rng.uniform(-600.0, 600.0), rng.uniform(-400.0, 400.0), rng.uniform(800.0, 4000.0));
    std::vector<cv::Point2d> left, right;
    cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_matrix(c.left), distortion(c.left), left);
    cv::projectPoints(points, rvec, cv::Vec3d(c.T.x(), c.T.y(), c.T.z()), camera_matrix(c.right), distortion(c.right),
                      right);
    double worst = 0, worst_f = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
        const auto t = triangulate_pixels(rig_exact, left[k].x, left[k].y, right[k].x, right[k].y);
        const auto tf =
            triangulate_pixels(rig_exact_f, float(left[k].x), float(left[k].y), float(right[k].x), float(right[k].y));
        ASSERT_TRUE(t.valid);
        ASSERT_TRUE(tf.valid);
        const Eigen::Vector3d truth(points[k].x, points[k].y, points[k].z);
        worst = std::max(worst, (t.point - truth).norm() / truth.z());
        worst_f = std::max(worst_f, (tf.point.cast<double>() - truth).norm() / truth.z());
    }
    std::printf("synthetic thesis rig: max error / depth %.2e (double), %.2e (float)\n", worst, worst_f);
    EXPECT_LT(worst, 1e-8);
    EXPECT_LT(worst_f, 1e-4);
}

TEST(StereoTriangulation, ParallelRaysAreInvalid) {
    StereoCalibration c = thesis_calibration();
    c.R = Eigen::Matrix3d::Identity();
    const Rig<double> rig = make_rig<double>(c);
    const auto t = triangulate_midpoint<double>(rig, Eigen::Vector2d(0.1, 0.0), Eigen::Vector2d(0.1, 0.0));
    EXPECT_FALSE(t.valid);
    EXPECT_EQ(t.rejection, Rejection::ParallelRays);
}

TEST(StereoTriangulation, RaysMeetingBehindTheCamerasAreInvalidAndSaySo) {
    StereoCalibration c = thesis_calibration();
    c.R = Eigen::Matrix3d::Identity();
    const Rig<double> rig = make_rig<double>(c);
    // The same disparity with either sign: the rays meet in front of the rig for one and behind it
    // (both ray parameters negative, the left one is named) for the other.
    const auto a = triangulate_midpoint<double>(rig, Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.05, 0.0));
    const auto b = triangulate_midpoint<double>(rig, Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(-0.05, 0.0));
    EXPECT_NE(a.valid, b.valid);
    const auto& behind = a.valid ? b : a;
    const auto& front = a.valid ? a : b;
    EXPECT_EQ(front.rejection, Rejection::None);
    EXPECT_GT(front.point.z(), 0);
    EXPECT_EQ(behind.rejection, Rejection::BehindLeftCamera);
    EXPECT_STREQ(rejection_name(behind.rejection), "behind_left_camera");
}

TEST(StereoTriangulation, ChessboardAgainstOpenCVAndTheBoardGeometry) {
    RVP_REQUIRE_TEST_DATA(chessboard_data_missing());
    const StereoCalibration& c = estimated_calibration();
    const Rig<double> rig = make_rig<double>(c);
    const Rig<float> rig_f = make_rig<float>(c);
    cv::Matx34d p_left(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0), p_right;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) p_right(i, j) = c.R(i, j);
        p_right(i, 3) = c.T(i);
    }
    double worst_vs_cv = 0, worst_float = 0, sum_err = 0, sum_sq = 0, worst_err = 0, max_gap = 0;
    double worst_cv_rel = 0;
    int edges = 0;
    std::string worst_pair;
    for (const auto& p : chessboard_pairs()) {
        const auto l = opencv_undistort(c.left, p.left_corners), r = opencv_undistort(c.right, p.right_corners);
        cv::Mat homogeneous;
        cv::triangulatePoints(p_left, p_right, l, r, homogeneous);
        std::vector<Eigen::Vector3d> points;
        for (std::size_t k = 0; k < p.left_corners.size(); ++k) {
            const auto t = triangulate_pixels(rig, double(p.left_corners[k].x), double(p.left_corners[k].y),
                                              double(p.right_corners[k].x), double(p.right_corners[k].y));
            const auto tf = triangulate_pixels(rig_f, p.left_corners[k].x, p.left_corners[k].y, p.right_corners[k].x,
                                               p.right_corners[k].y);
            ASSERT_TRUE(t.valid);
            const double w = homogeneous.at<double>(3, static_cast<int>(k));
            const Eigen::Vector3d cv_point(homogeneous.at<double>(0, static_cast<int>(k)) / w,
                                           homogeneous.at<double>(1, static_cast<int>(k)) / w,
                                           homogeneous.at<double>(2, static_cast<int>(k)) / w);
            worst_vs_cv = std::max(worst_vs_cv, (t.point - cv_point).norm());
            worst_cv_rel = std::max(worst_cv_rel, (t.point - cv_point).norm() / std::max(t.gap, 1e-9));
            worst_float = std::max(worst_float, (tf.point.cast<double>() - t.point).norm() / t.point.z());
            max_gap = std::max(max_gap, t.gap);
            points.push_back(t.point);
        }
        for (int row = 0; row < kBoardRows; ++row)
            for (int col = 0; col < kBoardColumns; ++col) {
                const int k = row * kBoardColumns + col;
                for (int next : {col + 1 < kBoardColumns ? k + 1 : -1, row + 1 < kBoardRows ? k + kBoardColumns : -1}) {
                    if (next < 0) continue;
                    const double err = (points[k] - points[next]).norm() - kSquareMm;
                    sum_err += std::abs(err);
                    sum_sq += err * err;
                    if (std::abs(err) > worst_err) worst_pair = p.name;
                    worst_err = std::max(worst_err, std::abs(err));
                    ++edges;
                }
            }
    }
    std::printf("midpoint vs cv::triangulatePoints: max %.3f mm, max %.2f x ray gap (max gap %.3f mm)\n", worst_vs_cv,
                worst_cv_rel, max_gap);
    std::printf("float vs double: max %.2e of depth\n", worst_float);
    std::printf("adjacent corners (%d edges): mean |d - 25| %.3f mm, rms %.3f mm, max %.3f mm (pair %s)\n", edges,
                sum_err / edges, std::sqrt(sum_sq / edges), worst_err, worst_pair.c_str());
    // Both methods are exact when the rays meet and differ only through how far they miss each
    // other, so their disagreement is bounded in units of that gap (measured 0.49).
    EXPECT_LT(worst_cv_rel, 1.0);
    EXPECT_LT(worst_float, 1e-5);  // float32 keeps ~7 digits; measured 8e-7 of depth
    // Measured 0.15 mm mean, 0.39 mm rms; the worst edge sits in pair 02 or 05, whose corners miss
    // the epipolar line by up to 3.8 px (the views were probably not exposed together).
    EXPECT_LT(sum_err / edges, 0.3);
    EXPECT_LT(std::sqrt(sum_sq / edges), 0.6);
    EXPECT_LT(worst_err, 8.0);
}
