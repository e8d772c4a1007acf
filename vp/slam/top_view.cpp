#include "vp/slam/top_view.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

#include "core/output_file.h"
#include "rtl/common/image_codecs.h"

namespace rvp::slam {

namespace {

constexpr int kSize = 900;  // pixels
constexpr int kMargin = 60;
// 95 % of a 2-D Gaussian lies inside its Mahalanobis radius sqrt(chi-square(2, 0.95)).
constexpr double kEllipseScale = 2.4477;

const cv::Scalar kTruthColour(40, 150, 40);     // BGR: green
const cv::Scalar kEstimateColour(200, 80, 20);  // blue
const cv::Scalar kLandmarkColour(30, 30, 210);  // red
const cv::Scalar kTruePointColour(60, 60, 60);

struct View {
    double min_x, min_y, scale;
    cv::Point2d at(double x, double y) const {
        return {kMargin + (x - min_x) * scale, kSize - kMargin - (y - min_y) * scale};
    }
};

void ellipse(cv::Mat& img, const View& v, double x, double y, const Eigen::Matrix2d& cov, const cv::Scalar& colour) {
    if (!(cov.trace() > 0) || !cov.allFinite()) return;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    const Eigen::Vector2d values = eig.eigenvalues().cwiseMax(0.0);
    const Eigen::Vector2d major = eig.eigenvectors().col(1);
    const double angle = -std::atan2(major.y(), major.x()) * 180.0 / 3.14159265358979323846;
    const cv::Size2d axes(std::max(1.0, kEllipseScale * std::sqrt(values(1)) * v.scale),
                          std::max(1.0, kEllipseScale * std::sqrt(values(0)) * v.scale));
    if (axes.width > 4 * kSize) return;  // a landmark the filter knows nothing about yet
    cv::ellipse(img, v.at(x, y), cv::Size(static_cast<int>(axes.width), static_cast<int>(axes.height)), angle, 0, 360,
                colour, 1, cv::LINE_AA);
}

}  // namespace

void write_top_view(const std::string& path, const std::vector<TopViewPose>& truth,
                    const std::vector<TopViewPose>& estimate, const std::vector<TopViewLandmark>& landmarks,
                    const std::string& caption) {
    double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300;
    auto extend = [&](double x, double y) {
        if (!std::isfinite(x) || !std::isfinite(y)) return;
        min_x = std::min(min_x, x), max_x = std::max(max_x, x);
        min_y = std::min(min_y, y), max_y = std::max(max_y, y);
    };
    for (const auto& p : truth) extend(p.x, p.y);
    for (const auto& p : estimate) extend(p.x, p.y);
    for (const auto& l : landmarks) {
        extend(l.estimate.x(), l.estimate.y());
        if (l.truth) extend(l.truth->x(), l.truth->y());
    }
    if (min_x > max_x) min_x = max_x = min_y = max_y = 0;
    const double span = std::max({max_x - min_x, max_y - min_y, 500.0});
    View v{min_x - (span - (max_x - min_x)) / 2, min_y - (span - (max_y - min_y)) / 2, (kSize - 2 * kMargin) / span};

    cv::Mat img(kSize, kSize, CV_8UC3, cv::Scalar(255, 255, 255));
    // 1 m grid.
    for (double g = std::floor(v.min_x / 1000) * 1000; g <= v.min_x + span; g += 1000)
        cv::line(img, v.at(g, v.min_y - span), v.at(g, v.min_y + 2 * span), cv::Scalar(230, 230, 230), 1);
    for (double g = std::floor(v.min_y / 1000) * 1000; g <= v.min_y + span; g += 1000)
        cv::line(img, v.at(v.min_x - span, g), v.at(v.min_x + 2 * span, g), cv::Scalar(230, 230, 230), 1);

    for (const auto& l : landmarks) {
        if (l.truth) {
            cv::line(img, v.at(l.estimate.x(), l.estimate.y()), v.at(l.truth->x(), l.truth->y()),
                     cv::Scalar(180, 180, 180), 1, cv::LINE_AA);
            cv::drawMarker(img, v.at(l.truth->x(), l.truth->y()), kTruePointColour, cv::MARKER_TILTED_CROSS, 7, 1);
        }
        ellipse(img, v, l.estimate.x(), l.estimate.y(), l.covariance_xy, kLandmarkColour);
        cv::circle(img, v.at(l.estimate.x(), l.estimate.y()), 2, kLandmarkColour, cv::FILLED, cv::LINE_AA);
    }
    auto path_of = [&](const std::vector<TopViewPose>& poses, const cv::Scalar& colour) {
        for (std::size_t i = 1; i < poses.size(); ++i)
            cv::line(img, v.at(poses[i - 1].x, poses[i - 1].y), v.at(poses[i].x, poses[i].y), colour, 2, cv::LINE_AA);
        for (const auto& p : poses) ellipse(img, v, p.x, p.y, p.covariance_xy, colour);
        if (!poses.empty()) {
            const TopViewPose& end = poses.back();
            const double len = 25.0 / v.scale * 4;
            cv::arrowedLine(img, v.at(end.x, end.y),
                            v.at(end.x + len * std::cos(end.heading), end.y + len * std::sin(end.heading)), colour, 2,
                            cv::LINE_AA, 0, 0.3);
        }
    };
    path_of(truth, kTruthColour);
    path_of(estimate, kEstimateColour);

    const int font = cv::FONT_HERSHEY_SIMPLEX;
    cv::putText(img, caption, {kMargin, 30}, font, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(img, "true path", {kMargin, kSize - 20}, font, 0.5, kTruthColour, 1, cv::LINE_AA);
    cv::putText(img, "estimated path (95% ellipses)", {kMargin + 110, kSize - 20}, font, 0.5, kEstimateColour, 1,
                cv::LINE_AA);
    cv::putText(img, "landmarks (95% ellipses), x = true point", {kMargin + 400, kSize - 20}, font, 0.5,
                kLandmarkColour, 1, cv::LINE_AA);
    cv::putText(img, "grid 1 m", {kSize - 120, 30}, font, 0.5, cv::Scalar(120, 120, 120), 1, cv::LINE_AA);
    std::vector<unsigned char> png;
    if (!codecs::imencode(".png", img, png)) throw OutputError(path + ": cannot encode the top-view plot");
    write_output_file(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()), "top-view plot");
}

}  // namespace rvp::slam
