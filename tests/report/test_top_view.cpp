// The SLAM top view (vp/slam/top_view.h): metre ticks, and a path short against the map enlarged
// in a box of its own, so door_approach's 146 mm do not hide under the heading arrow.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "vp/slam/top_view.h"

namespace {

namespace fs = std::filesystem;
using rvp::slam::TopViewLandmark;
using rvp::slam::TopViewPose;

// The top-right 280 px box the enlarged paths go into (900 px image, 60 px margin).
const cv::Rect kInset(900 - 60 - 280, 60, 280, 280);

std::vector<TopViewPose> straight_path(double length_mm) {
    std::vector<TopViewPose> path;
    for (int i = 0; i <= 10; ++i) {
        TopViewPose pose;
        pose.x = length_mm * i / 10;
        path.push_back(pose);
    }
    return path;
}

// Pixels of the true path's colour (BGR 40, 150, 40, anti-aliasing aside) inside `area`.
int truth_pixels(const cv::Mat& img, const cv::Rect& area) {
    int n = 0;
    for (int y = area.y; y < area.y + area.height; ++y)
        for (int x = area.x; x < area.x + area.width; ++x) n += img.at<cv::Vec3b>(y, x) == cv::Vec3b(40, 150, 40);
    return n;
}

cv::Mat draw(double path_mm, const std::string& name) {
    std::vector<TopViewLandmark> landmarks(2);
    landmarks[0].estimate = {2550, -500, 2100};
    landmarks[1].estimate = {2550, 500, 900};
    const fs::path file = fs::path(RVP_BINARY_DIR) / "tests" / "report" / name;
    fs::create_directories(file.parent_path());
    rvp::slam::write_top_view(file.string(), straight_path(path_mm), {}, landmarks, "test");
    return cv::imread(file.string(), cv::IMREAD_COLOR);
}

TEST(TopView, AShortPathIsEnlargedInABox) {
    // 146 mm in a view of about 2.6 m: at full scale the path is ~40 px, under a 100 px arrow.
    const cv::Mat img = draw(146, "top_view_short.png");
    ASSERT_FALSE(img.empty());
    // In the box the path fills about 60 % of 280 px, 2 px wide: far more than the ~80 px at full scale.
    EXPECT_GT(truth_pixels(img, kInset), 200);
    // The box has a dark border.
    EXPECT_EQ(img.at<cv::Vec3b>(kInset.y, kInset.x + 100), cv::Vec3b(80, 80, 80));
}

TEST(TopView, APathLongAgainstTheMapHasNoBox) {
    const cv::Mat img = draw(2000, "top_view_long.png");
    ASSERT_FALSE(img.empty());
    EXPECT_NE(img.at<cv::Vec3b>(kInset.y, kInset.x + 100), cv::Vec3b(80, 80, 80));
}

}  // namespace
