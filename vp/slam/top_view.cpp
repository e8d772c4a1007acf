#include "vp/slam/top_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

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
constexpr double kArrowPx = 100;     // the heading arrow at the end of a path
constexpr int kInsetPx = 280;        // the enlarged paths' box
constexpr double kInsetBelow = 0.1;  // paths shorter than this share of the plot get the box

const cv::Scalar kTruthColour(40, 150, 40);     // BGR: green
const cv::Scalar kEstimateColour(200, 80, 20);  // blue
const cv::Scalar kLandmarkColour(30, 30, 210);  // red
const cv::Scalar kTruePointColour(60, 60, 60);

// World mm to image pixels: x right, y up, (min_x, min_y) at pixel (left, bottom).
struct View {
    double min_x, min_y, scale;
    double left = kMargin, bottom = kSize - kMargin;
    cv::Point2d at(double x, double y) const { return {left + (x - min_x) * scale, bottom - (y - min_y) * scale}; }
};

// The tick step (mm) of about `ticks` divisions of `span` mm at 1, 2 or 5 times a power of ten.
double tick_step(double span, int ticks) {
    const double raw = span / ticks;
    const double power = std::pow(10.0, std::floor(std::log10(raw)));
    for (const double m : {1.0, 2.0, 5.0})
        if (raw <= m * power) return m * power;
    return 10 * power;
}

// A tick's label in metres with the decimals its step needs ("1 m", "0.5 m", "0.05 m").
std::string metres(double mm, double step_mm) {
    const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step_mm / 1000) - 1e-9)));
    char text[32];
    std::snprintf(text, sizeof text, "%.*f m", decimals, std::fabs(mm) < step_mm * 1e-6 ? 0.0 : mm / 1000);
    return text;
}

// Grid lines every `step` mm over the `width` x `height` pixels of `img` that `v` maps, with
// their values in metres along the bottom and left edges.
void grid_with_ticks(cv::Mat& img, const View& v, double step, int width, int height, double label_scale) {
    const cv::Scalar grid(230, 230, 230), label(110, 110, 110);
    const int font = cv::FONT_HERSHEY_SIMPLEX;
    const double x_start = v.min_x - v.left / v.scale, x_end = v.min_x + (width - v.left) / v.scale;
    const double y_start = v.min_y - (height - v.bottom) / v.scale, y_end = v.min_y + v.bottom / v.scale;
    for (double g = std::ceil(x_start / step) * step; g <= x_end; g += step) {
        const int x = static_cast<int>(std::lround(v.at(g, 0).x));
        cv::line(img, {x, 0}, {x, height}, grid, 1);
        cv::putText(img, metres(g, step), {x + 2, height - 4}, font, label_scale, label, 1, cv::LINE_AA);
    }
    for (double g = std::ceil(y_start / step) * step; g <= y_end; g += step) {
        const int y = static_cast<int>(std::lround(v.at(0, g).y));
        cv::line(img, {0, y}, {width, y}, grid, 1);
        cv::putText(img, metres(g, step), {3, y - 3}, font, label_scale, label, 1, cv::LINE_AA);
    }
}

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

// A path with its pose ellipses and an arrow of `arrow_px` pixels along the last heading.
void draw_path(cv::Mat& img, const View& v, const std::vector<TopViewPose>& poses, const cv::Scalar& colour,
               double arrow_px) {
    for (std::size_t i = 1; i < poses.size(); ++i)
        cv::line(img, v.at(poses[i - 1].x, poses[i - 1].y), v.at(poses[i].x, poses[i].y), colour, 2, cv::LINE_AA);
    for (const auto& p : poses) ellipse(img, v, p.x, p.y, p.covariance_xy, colour);
    if (poses.empty()) return;
    const TopViewPose& end = poses.back();
    const double len = arrow_px / v.scale;
    cv::arrowedLine(img, v.at(end.x, end.y),
                    v.at(end.x + len * std::cos(end.heading), end.y + len * std::sin(end.heading)), colour, 2,
                    cv::LINE_AA, 0, 0.3);
}

// When the robot's paths span less than kInsetBelow of the plot (door_approach drives 146 mm in a
// view of about 2.7 m, where the path hides under its arrow), the paths again, enlarged, in a box
// at the top right with their own metre ticks; a rectangle on the plot marks the enlarged area.
void draw_path_inset(cv::Mat& img, const View& v, const std::vector<TopViewPose>& truth,
                     const std::vector<TopViewPose>& estimate) {
    double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300;
    for (const auto* poses : {&truth, &estimate})
        for (const auto& p : *poses)
            if (std::isfinite(p.x) && std::isfinite(p.y))
                min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x), min_y = std::min(min_y, p.y),
                max_y = std::max(max_y, p.y);
    if (min_x > max_x) return;
    const double plot_span = (kSize - 2 * kMargin) / v.scale;
    const double extent = std::max(max_x - min_x, max_y - min_y);
    if (extent >= kInsetBelow * plot_span) return;
    // The paths fill the middle 60 % of the box; a standing robot still gets a 20 mm wide view.
    const double span = std::max(extent / 0.6, 20.0);
    const int x0 = kSize - kMargin - kInsetPx, y0 = kMargin;
    const View zoom{(min_x + max_x) / 2 - span / 2, (min_y + max_y) / 2 - span / 2, kInsetPx / span, 0.0,
                    static_cast<double>(kInsetPx)};
    const cv::Point2d corner_a = v.at(zoom.min_x, zoom.min_y), corner_b = v.at(zoom.min_x + span, zoom.min_y + span);
    cv::rectangle(img, corner_a, corner_b, cv::Scalar(120, 120, 120), 1, cv::LINE_AA);
    cv::Mat box = img(cv::Rect(x0, y0, kInsetPx, kInsetPx));
    box.setTo(cv::Scalar(255, 255, 255));
    grid_with_ticks(box, zoom, tick_step(span, 4), kInsetPx, kInsetPx, 0.35);
    draw_path(box, zoom, truth, kTruthColour, kInsetPx * 0.12);
    draw_path(box, zoom, estimate, kEstimateColour, kInsetPx * 0.12);
    cv::rectangle(img, cv::Rect(x0, y0, kInsetPx, kInsetPx), cv::Scalar(80, 80, 80), 1);
    char caption[64];
    std::snprintf(caption, sizeof caption, "path enlarged %.0fx", zoom.scale / v.scale);
    cv::putText(img, caption, {x0, y0 + kInsetPx + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(80, 80, 80), 1,
                cv::LINE_AA);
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
    const double step = tick_step(span, 6);
    grid_with_ticks(img, v, step, kSize, kSize, 0.4);

    for (const auto& l : landmarks) {
        if (l.truth) {
            cv::line(img, v.at(l.estimate.x(), l.estimate.y()), v.at(l.truth->x(), l.truth->y()),
                     cv::Scalar(180, 180, 180), 1, cv::LINE_AA);
            cv::drawMarker(img, v.at(l.truth->x(), l.truth->y()), kTruePointColour, cv::MARKER_TILTED_CROSS, 7, 1);
        }
        ellipse(img, v, l.estimate.x(), l.estimate.y(), l.covariance_xy, kLandmarkColour);
        cv::circle(img, v.at(l.estimate.x(), l.estimate.y()), 2, kLandmarkColour, cv::FILLED, cv::LINE_AA);
    }
    draw_path(img, v, truth, kTruthColour, kArrowPx);
    draw_path(img, v, estimate, kEstimateColour, kArrowPx);
    draw_path_inset(img, v, truth, estimate);

    const int font = cv::FONT_HERSHEY_SIMPLEX;
    cv::putText(img, caption, {kMargin, 30}, font, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(img, "true path", {kMargin, kSize - 20}, font, 0.5, kTruthColour, 1, cv::LINE_AA);
    cv::putText(img, "estimated path (95% ellipses)", {kMargin + 110, kSize - 20}, font, 0.5, kEstimateColour, 1,
                cv::LINE_AA);
    cv::putText(img, "landmarks (95% ellipses), x = true point", {kMargin + 400, kSize - 20}, font, 0.5,
                kLandmarkColour, 1, cv::LINE_AA);
    std::vector<unsigned char> png;
    if (!codecs::imencode(".png", img, png)) throw OutputError(path + ": cannot encode the top-view plot");
    write_output_file(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()), "top-view plot");
}

}  // namespace rvp::slam
