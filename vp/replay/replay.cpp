#include "vp/replay/replay.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>

#include <opencv2/imgproc.hpp>

#include "core/input_error.h"
#include "core/number_format.h"
#include "rtl/common/image_codecs.h"
#include "core/output_file.h"
#include "core/sha256.h"
#include "rtl/ekf/ref/camera_measurement.h"
#include "rtl/ekf/ref/ekf.h"
#include "rtl/ekf/ref/ekf_keys.h"
#include "rtl/harris/ref/harris_keys.h"
#include "rtl/common/stereo_folder.h"
#include "rtl/harris/ref/harris_ref.h"
#include "rtl/stereo/ref/calibration.h"
#include "rtl/stereo/ref/stereo_keys.h"
#include "rtl/stereo/ref/stereo_matcher.h"
#include "rtl/stereo/ref/triangulation.h"
#include "vp/report/replay_html_report.h"
#include "vp/scenario/scenario.h"
#include "vp/world/renderer.h"

namespace rvp::replay {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

stereo::StereoCalibration calibration_of(const world::StereoRig& rig) {
    auto intrinsics = [](const world::CameraModel& c) {
        stereo::CameraIntrinsics i;
        i.fx = c.fx, i.fy = c.fy, i.cx = c.cx, i.cy = c.cy, i.skew = c.skew;
        i.k1 = c.kc[0], i.k2 = c.kc[1], i.p1 = c.kc[2], i.p2 = c.kc[3], i.k3 = c.kc[4];
        return i;
    };
    stereo::StereoCalibration cal;
    cal.left = intrinsics(rig.left);
    cal.right = intrinsics(rig.right);
    cal.R = rig.R;
    cal.T = rig.T;
    cal.image_width = rig.left.width;
    cal.image_height = rig.left.height;
    return cal;
}

namespace {

// Where a designed corner of the world must appear for a triangulated point to count as it: the
// Harris cores report integer pixels, and the response maximum of a corner seen through the 5x5
// sigma = 1.2 windows sits up to about two pixels inside the geometric corner.
constexpr double kCornerMatchPx = 3.0;

struct Sequence {
    std::string name;
    std::vector<Expectation> expect;
    int frames = 0;
    std::function<world::StereoFrame(int)> frame;
    stereo::StereoCalibration calibration;
    bool has_extrinsics = true;
    std::shared_ptr<const world::Scene> scene;  // ground truth, for rendered sequences
    std::shared_ptr<const world::Renderer> renderer;
    ekf::CameraMount mount;
    std::vector<std::pair<std::string, std::string>> images;  // left, right files by frame (directories)
    std::vector<std::string> calibration_files;               // where `calibration` was read from
};

// left<suffix> pairs with right<suffix> (left01.jpg / right01.jpg, left_3.png / right_3.png).
Sequence directory_sequence(const std::string& dir, const std::vector<std::string>& calibration_files) {
    const auto folder = scan_stereo_folder(dir);
    std::size_t left_count = 0, right_count = 0;
    for (const auto& entry : folder)
        left_count += !entry.second.left.empty(), right_count += !entry.second.right.empty();
    if (!left_count) throw InputError(dir + ": no left*.{png,jpg} images found");
    if (left_count != right_count)
        throw InputError(dir + ": " + std::to_string(left_count) + " left images but " + std::to_string(right_count) +
                         " right images");
    std::vector<std::pair<std::string, std::string>> pairs;
    for (const auto& [suffix, files] : folder) {
        if (files.right.empty()) throw InputError(files.left + ": no right image right" + suffix + " to pair with");
        if (files.left.empty()) throw InputError(files.right + ": no left image left" + suffix + " to pair with");
        pairs.emplace_back(files.left, files.right);
    }
    if (calibration_files.empty())
        throw InputError(dir + ": an image directory needs --calibration FILE (OpenCV YAML/XML with M1 D1 M2 D2 R T)");
    Sequence s;
    s.name = fs::path(dir).filename().string();
    if (s.name.empty()) s.name = fs::path(dir).parent_path().filename().string();
    s.calibration = stereo::load_stereo_calibration(calibration_files);
    s.calibration_files = calibration_files;
    s.images = pairs;
    s.frames = static_cast<int>(pairs.size());
    const int width = s.calibration.image_width, height = s.calibration.image_height;
    s.frame = [pairs, width, height](int k) {
        world::StereoFrame f{read_image555(pairs[k].first), read_image555(pairs[k].second)};
        for (const auto* p : {&pairs[k].first, &pairs[k].second}) {
            const Image555& img = p == &pairs[k].first ? f.left : f.right;
            if (img.width != width || img.height != height)
                throw InputError(*p + ": image is " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                                 ", the calibration is for " + std::to_string(width) + "x" + std::to_string(height));
        }
        return f;
    };
    return s;
}

nlohmann::ordered_json pose_json(double x, double y, double heading) {
    return {{"x_mm", x}, {"y_mm", y}, {"heading_rad", heading}};
}

// Left image with corners (green), matches (yellow lines to the right image's corner) and the map's
// landmarks projected back (red crosses), right image beside it with its corners (cyan).
void write_overlay(const std::string& path, const world::StereoFrame& f, const std::vector<harris::Corner>& left,
                   const std::vector<harris::Corner>& right, const stereo::MatchResult& matches,
                   const std::vector<cv::Point2d>& landmarks) {
    cv::Mat l = to_bgr(f.left), r = to_bgr(f.right), canvas;
    cv::hconcat(l, r, canvas);
    const int offset = l.cols;
    for (const auto& c : left) cv::circle(canvas, {c.x, c.y}, 3, {0, 255, 0}, 1, cv::LINE_AA);
    for (const auto& c : right) cv::circle(canvas, {c.x + offset, c.y}, 3, {255, 255, 0}, 1, cv::LINE_AA);
    for (const auto& m : matches.matches)
        cv::line(canvas, {left[m.left].x, left[m.left].y}, {right[m.right].x + offset, right[m.right].y}, {0, 220, 255},
                 1, cv::LINE_AA);
    for (const auto& p : landmarks)
        cv::drawMarker(canvas, cv::Point(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))),
                       {0, 0, 255}, cv::MARKER_CROSS, 8, 1);
    std::vector<unsigned char> png;
    if (!codecs::imencode(".png", canvas, png)) throw OutputError(path + ": cannot encode the overlay image");
    write_output_file(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()), "overlay image");
}

// The matcher's corners, index for index the Harris core's (the only place replay converts them).
std::vector<stereo::Corner> stereo_corners(const std::vector<harris::Corner>& corners) {
    std::vector<stereo::Corner> out;
    out.reserve(corners.size());
    for (const auto& c : corners) out.emplace_back(c.x, c.y, c.response, c.subpixel_x(), c.subpixel_y());
    return out;
}

struct Summary {
    double min = 1e300, max = -1e300, sum = 0;
    int n = 0;
    void add(double v) { min = std::min(min, v), max = std::max(max, v), sum += v, ++n; }
    nlohmann::ordered_json json() const {
        if (!n) return nullptr;
        return {{"min", min}, {"mean", sum / n}, {"max", max}};
    }
};

nlohmann::ordered_json corners_json(const std::vector<harris::Corner>& corners) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const auto& c : corners)
        out.push_back({{"x", c.x},
                       {"y", c.y},
                       {"response", c.response},
                       {"subpixel_x", c.subpixel_x()},
                       {"subpixel_y", c.subpixel_y()}});
    return out;
}

nlohmann::ordered_json matches_json(const stereo::MatchResult& result) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const auto& m : result.matches)
        out.push_back({{"left", m.left},
                       {"right", m.right},
                       {"disparity", m.dx},  // x_left - x_right, px
                       {"dy", m.dy},
                       {"probability", m.probability},
                       {"iteration", m.iteration}});
    return out;
}

// The threshold each image was cut at (its mode's choice) and its largest response.
nlohmann::ordered_json threshold_json(const harris::HarrisFrameResult& left, const harris::HarrisFrameResult& right) {
    auto side = [](const harris::HarrisFrameResult& r) {
        return nlohmann::ordered_json{{"threshold", r.threshold}, {"max_response", r.max_response}};
    };
    return {{"left", side(left)}, {"right", side(right)}};
}

// The matches through triangulation: the points (with their pair) the EKF observes, and the
// matches dropped on the way with the reason.
struct Triangulation {
    nlohmann::ordered_json points = nlohmann::ordered_json::array();
    nlohmann::ordered_json dropped = nlohmann::ordered_json::array();
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector2d>> camera_points;  // point, left pixel
    std::vector<ekf::Observation<double>> observations;
};

Triangulation triangulate_matches(const stereo::MatchResult& m, const std::vector<stereo::Corner>& cl,
                                  const stereo::Rig<double>& rig, const ekf::CameraMount& mount) {
    Triangulation out;
    for (std::size_t i = 0; i < m.matches.size(); ++i) {
        const stereo::Match& match = m.matches[i];
        const stereo::Corner& l = cl[match.left];
        // The sub-pixel positions (the integer ones with harris.subpixel = off): the left corner and the
        // right point the matcher paired (the right corner, moved by matcher.window_shift).
        const Eigen::Vector2d left_px(l.subpixel_x, l.subpixel_y), right_px(match.right_x, match.right_y);
        const auto t = stereo::triangulate_pixels<double>(rig, left_px.x(), left_px.y(), right_px.x(), right_px.y());
        if (!t.valid) {
            out.dropped.push_back({{"match", i},
                                   {"left", match.left},
                                   {"right", match.right},
                                   {"reason", stereo::rejection_name(t.rejection)}});
            continue;
        }
        out.camera_points.emplace_back(t.point, left_px);
        out.points.push_back({{"match", i},
                              {"left", match.left},
                              {"right", match.right},
                              {"left_px", {left_px.x(), left_px.y()}},
                              {"right_px", {right_px.x(), right_px.y()}},
                              {"xyz_mm", {t.point.x(), t.point.y(), t.point.z()}},
                              {"ray_gap_mm", t.gap}});
        out.observations.push_back(
            ekf::camera_point_to_observation(ekf::CameraPoint<double>{t.point.x(), t.point.y(), t.point.z()}, mount));
    }
    return out;
}

// "frame 3 left image (left03.jpg): 12 corners, fewer than harris.min_corners = 20", when below.
std::vector<std::string> low_corner_warnings(int frame, const std::string& image, const char* side, std::size_t corners,
                                             int min_corners) {
    if (min_corners <= 0 || corners >= static_cast<std::size_t>(min_corners)) return {};
    return {"frame " + std::to_string(frame) + " " + side + " image" + (image.empty() ? "" : " (" + image + ")") +
            ": " + std::to_string(corners) +
            " corners, fewer than harris.min_corners = " + std::to_string(min_corners)};
}

// The keys this run read, with their values: the configuration the results depend on, not every
// key robot-vp declares (the SoC's clocks and models are never read here).
nlohmann::ordered_json used_settings_json(const config::Settings& settings) {
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    for (const auto& model : settings.registry().models()) {
        nlohmann::ordered_json keys = nlohmann::ordered_json::object();
        for (const auto& key : model.keys)
            if (settings.was_read(model.name, key.name))
                keys[key.name] = config::format_value(key, settings.at(model.name, key.name).value);
        if (!keys.empty()) out[model.name] = keys;
    }
    return out;
}

// Files the run's calibration came from, with their SHA-256: the calibration file of a
// directory, the scenario (its stereo: section) of a rendered world.
nlohmann::ordered_json calibration_json(const Sequence& seq, const Options& options) {
    const std::vector<std::string> files = seq.scene ? std::vector<std::string>{options.source} : seq.calibration_files;
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const auto& file : files) out.push_back({{"file", file}, {"sha256", sha256_file_hex(file)}});
    return out;
}

// "25-26 (mean 25.9)" from a {min, mean, max} summary; "26" when all frames agree.
std::string range_text(const nlohmann::ordered_json& summary, std::string (*format)(double)) {
    if (!summary.is_object()) return "none";
    const double lo = summary["min"].get<double>(), hi = summary["max"].get<double>();
    if (lo == hi) return format(lo);
    return format(lo) + "-" + format(hi) + " (mean " + format(summary["mean"].get<double>()) + ")";
}

std::string millimetres(double mm) { return format_si(mm * 1e-3, "m"); }  // 0.0337 mm: "33.7 µm"

}  // namespace

std::string summary(const Result& result) {
    const auto& m = result.report["metrics"]["replay"];
    std::string out = "robot-vp: replay " + result.report["source"]["name"].get<std::string>() + ": " +
                      std::to_string(m["frames"].get<int>()) + " frames; corners left " +
                      range_text(m["corners_left"], format_number) + ", right " +
                      range_text(m["corners_right"], format_number) + "; matched " +
                      range_text(m["matched"], format_number) + "; triangulated " +
                      range_text(m["triangulated"], format_number);
    if (m.contains("pose_error_mm") && m["pose_error_mm"].is_object())
        out += "; pose error mean " + millimetres(m["pose_error_mm"]["mean"].get<double>()) + ", max " +
               millimetres(m["pose_error_mm"]["max"].get<double>()) + "; designed corners found " +
               std::to_string(m["designed_corners_found"].get<int>()) + "/" +
               std::to_string(m["designed_corners_visible"].get<int>());
    out += "\n";
    const auto& expectations = result.report["expectations"];
    for (const auto& e : expectations) {
        const auto& value = e["value"];
        out += std::string("  ") + (e["verdict"] == "pass" ? "PASS" : "FAIL") + "  " +
               e["expectation"].get<std::string>() +
               " (value: " + (value.is_number_float() ? format_number(value.get<double>()) : value.dump()) + ")\n";
    }
    const std::string held =
        expectations.empty()
            ? "no expectations"
            : std::to_string(expectations.size() - static_cast<std::size_t>(result.failed_expectations)) + "/" +
                  std::to_string(expectations.size()) + " expectations hold";
    return out + "robot-vp: replay: " + held + "; report " + (fs::path(result.out_dir) / "report.json").string() +
           ", " + (fs::path(result.out_dir) / "report.html").string() + "\n";
}

Result run(const Options& options, const config::Registry& registry) {
    config::Settings settings(registry);
    Sequence seq;
    std::uint64_t seed = 1;
    std::error_code ec;  // a name stat() refuses is no directory: load_scenario words why
    if (fs::is_directory(options.source, ec)) {
        for (const auto& item : options.sets) {
            const auto eq = item.find('='), dot = item.find('.');
            const config::Origin origin{"--set " + item, 0, 0};
            if (eq == std::string::npos || dot == std::string::npos || dot > eq)
                throw InputError(origin, "expected MODEL.KEY=VALUE (e.g. harris.threshold=6000)");
            settings.set(item.substr(0, dot), item.substr(dot + 1, eq - dot - 1), item.substr(eq + 1), origin);
        }
        seq = directory_sequence(options.source, options.calibration);
    } else {
        const Scenario scenario = load_scenario(options.source, settings, options.sets, "");
        if (!scenario.scene)
            throw InputError({options.source, 1, 1},
                             "replay needs a rendered world: the scenario has no world:, trajectory: and stereo:");
        seq.name = scenario.name;
        seq.expect = scenario.expect;
        seed = scenario.seed;
        seq.scene = scenario.scene;
        seq.frames = scenario.scene->trajectory.frame_count();
        seq.calibration = calibration_of(scenario.scene->rig);
        seq.mount = {scenario.scene->rig.mount.forward, scenario.scene->rig.mount.left,
                     scenario.scene->rig.mount.height};
        auto renderer = std::make_shared<const world::Renderer>(scenario.scene->world, scenario.scene->rig, seed, 2);
        auto scene = scenario.scene;
        seq.renderer = renderer;
        seq.frame = [renderer, scene](int k) {
            return renderer->render_pair(scene->trajectory.pose_at_frame(k), static_cast<std::uint64_t>(k));
        };
    }

    const harris::HarrisParams harris_params = harris::harris_params_from(settings.section("harris"));
    const int min_corners = harris::min_corners_from(settings.section("harris"));
    const stereo::MatcherParams matcher_params = stereo::matcher_params_from(settings.section("matcher"));
    ekf::EkfParams ekf_params = ekf::ekf_params_from(settings.section("ekf"));
    if (!seq.scene) seq.mount = ekf::camera_mount_from(settings.section("ekf"));
    ekf::Ekf<double> filter(ekf_params);
    const stereo::Rig<double> rig = stereo::make_rig<double>(seq.calibration);

    // As `robot-vp run` (vp/cli/run_folder.h): a replay with --set writes out/<name>--<8 hex digits of
    // the SHA-256 of its effective configuration>, so it never overwrites the replay as written.
    std::string out = options.out_dir.empty() ? (fs::path("out") / seq.name).string() : options.out_dir;
    if (options.out_dir.empty() && !options.sets.empty()) {
        const std::string effective =
            nlohmann::ordered_json{{"seed", seed}, {"config", settings_json(settings)}}.dump();
        out += "--" + sha256_hex(effective.data(), effective.size()).substr(0, 8);
    }
    std::string problem = output_directory_problem(out);
    if (problem.empty()) problem = output_directory_problem((fs::path(out) / "frames").string());
    if (!problem.empty()) throw InputError("--out " + out + ": cannot write the replay's output there: " + problem);

    nlohmann::ordered_json frames = nlohmann::ordered_json::array();
    nlohmann::ordered_json host_frames = nlohmann::ordered_json::array();
    nlohmann::ordered_json warnings = nlohmann::ordered_json::array();
    Summary corners_left, corners_right, matched, triangulated, corner_error, pose_error;
    int designed_found = 0, designed_visible = 0, frames_below_min_corners = 0;
    const auto wall_start = Clock::now();
    for (int k = 0; k < seq.frames; ++k) {
        const auto t0 = Clock::now();
        const world::StereoFrame f = seq.frame(k);
        const auto t_frame = Clock::now();
        const harris::HarrisFrameResult hl = harris::detect_corners(f.left, harris_params);
        const harris::HarrisFrameResult hr = harris::detect_corners(f.right, harris_params);
        const auto t_harris = Clock::now();
        const std::vector<stereo::Corner> cl = stereo_corners(hl.corners), cr = stereo_corners(hr.corners);
        const stereo::MatchResult m = stereo::match_corners(f.left, f.right, cl, cr, matcher_params, &seq.calibration);
        const auto t_match = Clock::now();
        const Triangulation tri = triangulate_matches(m, cl, rig, seq.mount);
        const auto t_tri = Clock::now();

        // Known motion between frames (the thesis's experiment supplied it); a directory has none.
        if (k > 0 && seq.scene) {
            const auto motion = seq.scene->trajectory.motion_between(k - 1, k);
            filter.predict(motion.u_r, motion.u_beta);
        }
        const auto outcomes = filter.update(tri.observations);
        const auto t_ekf = Clock::now();
        std::map<std::string, int> outcome_counts;
        for (const auto& o : outcomes) ++outcome_counts[ekf::outcome_name(o.kind)];

        char overlay_name[32];
        std::snprintf(overlay_name, sizeof overlay_name, "frame_%04d.png", k);
        const std::string overlay = (fs::path("frames") / overlay_name).string();
        nlohmann::ordered_json images = nullptr;  // a rendered frame has no image files
        std::string left_file, right_file;
        if (!seq.images.empty()) {
            left_file = seq.images[k].first, right_file = seq.images[k].second;
            images = {{"left", left_file}, {"right", right_file}};
        }
        nlohmann::ordered_json frame_warnings = nlohmann::ordered_json::array();
        for (const auto& w :
             low_corner_warnings(k, fs::path(left_file).filename().string(), "left", hl.corners.size(), min_corners))
            frame_warnings.push_back(w);
        for (const auto& w :
             low_corner_warnings(k, fs::path(right_file).filename().string(), "right", hr.corners.size(), min_corners))
            frame_warnings.push_back(w);
        if (!frame_warnings.empty()) ++frames_below_min_corners;
        for (const auto& w : frame_warnings) warnings.push_back(w);

        const ekf::Pose<double> est = filter.pose();
        nlohmann::ordered_json frame = {{"frame", k},
                                        {"images", images},
                                        {"overlay", options.overlays ? nlohmann::ordered_json(overlay) : nullptr},
                                        {"corners_left", hl.corners.size()},
                                        {"corners_right", hr.corners.size()},
                                        {"harris", threshold_json(hl, hr)},
                                        {"matched", m.matches.size()},
                                        {"triangulated", tri.observations.size()},
                                        {"dropped_before_triangulation", tri.dropped.size()},
                                        {"ekf_outcomes", outcome_counts},
                                        {"landmarks", filter.landmark_count()},
                                        {"pose", pose_json(est.x(), est.y(), est.r_beta)},
                                        {"warnings", frame_warnings}};
        corners_left.add(static_cast<double>(hl.corners.size()));
        corners_right.add(static_cast<double>(hr.corners.size()));
        matched.add(static_cast<double>(m.matches.size()));
        triangulated.add(static_cast<double>(tri.observations.size()));

        std::vector<cv::Point2d> landmark_pixels;
        if (seq.scene) {
            const world::Pose2 truth = seq.scene->trajectory.pose_at_frame(k);
            frame["true_pose"] = pose_json(truth.x, truth.y, truth.heading);
            const double err = std::hypot(est.x() - truth.x, est.y() - truth.y);
            frame["pose_error_mm"] = err;
            pose_error.add(err);
            // Designed corners against the triangulated points seen at their pixels.
            const world::Renderer& truth_view = *seq.renderer;
            const world::RigidTransform cam_to_world = truth_view.camera_to_world(truth, world::Side::Left);
            nlohmann::ordered_json found = nlohmann::ordered_json::array();
            for (const auto& view : truth_view.visible_corners(truth, world::Side::Left, 3.0)) {
                ++designed_visible;
                const auto& corner = seq.scene->world->designed_corners()[view.corner];
                const std::pair<Eigen::Vector3d, Eigen::Vector2d>* best = nullptr;
                double best_px = kCornerMatchPx;
                for (const auto& cp : tri.camera_points) {
                    const double d = (cp.second - view.pixel).norm();
                    if (d <= best_px) best_px = d, best = &cp;
                }
                if (!best) continue;
                ++designed_found;
                const double e = (cam_to_world.apply(best->first) - corner.position).norm();
                corner_error.add(e);
                found.push_back({{"corner", corner.name}, {"error_mm", e}});
            }
            frame["designed_corners"] = found;
            const world::RigidTransform world_to_cam = cam_to_world.inverse();
            for (int i = 0; i < filter.landmark_count(); ++i) {
                const auto xyz = filter.landmark_xyz(i);  // map frame = world frame (start at origin)
                const Eigen::Vector3d in_cam = world_to_cam.apply(Eigen::Vector3d(xyz[0], xyz[1], xyz[2]));
                if (in_cam.z() > 0) {
                    const Eigen::Vector2d px = seq.scene->rig.left.project(in_cam);
                    landmark_pixels.emplace_back(px.x(), px.y());
                }
            }
        }
        frame["corners"] = {{"left", corners_json(hl.corners)}, {"right", corners_json(hr.corners)}};
        frame["matches"] = matches_json(m);
        frame["points"] = tri.points;
        frame["dropped"] = tri.dropped;
        frames.push_back(frame);
        if (options.overlays)
            write_overlay((fs::path(out) / overlay).string(), f, hl.corners, hr.corners, m, landmark_pixels);
        auto ms = [](Clock::time_point a, Clock::time_point b) {
            return std::chrono::duration<double, std::milli>(b - a).count();
        };
        host_frames.push_back({{"frame", k},
                               {"source_ms", ms(t0, t_frame)},
                               {"harris_ms", ms(t_frame, t_harris)},
                               {"match_ms", ms(t_harris, t_match)},
                               {"triangulate_ms", ms(t_match, t_tri)},
                               {"ekf_ms", ms(t_tri, t_ekf)}});
    }

    nlohmann::ordered_json replay = {{"frames", seq.frames},
                                     {"corners_left", corners_left.json()},
                                     {"corners_right", corners_right.json()},
                                     {"matched", matched.json()},
                                     {"triangulated", triangulated.json()},
                                     {"landmarks", filter.landmark_count()},
                                     {"frames_below_min_corners", frames_below_min_corners}};
    if (seq.scene) {
        replay["designed_corners_visible"] = designed_visible;
        replay["designed_corners_found"] = designed_found;
        replay["designed_corner_error_mm"] = corner_error.json();
        replay["pose_error_mm"] = pose_error.json();
        replay["final_pose_error_mm"] =
            frames.empty() ? nlohmann::ordered_json(nullptr) : frames.back()["pose_error_mm"];
    }
    nlohmann::ordered_json metrics = {{"replay", replay}};

    Result result;
    result.out_dir = out;
    const nlohmann::ordered_json expectations = evaluate_all(seq.expect, metrics, result.failed_expectations);
    const double wall = std::chrono::duration<double>(Clock::now() - wall_start).count();
    result.report = {{"source",
                      {{"name", seq.name},
                       {"path", options.source},
                       {"seed", seed},
                       {"calibration", calibration_json(seq, options)}}},
                     {"config", used_settings_json(settings)},
                     {"metrics", metrics},
                     {"warnings", warnings},
                     {"frames", frames},
                     {"expectations", expectations},
                     {"verdict", result.failed_expectations ? "fail" : "pass"},
                     {"host", {{"wall_time_s", wall}, {"frames", host_frames}}}};
    write_output_file((fs::path(out) / "report.json").string(), result.report.dump(2) + "\n", "replay report");
    write_replay_html_report((fs::path(out) / "report.html").string(), result.report);
    if (options.csv) write_csv_tables(out, frames);
    return result;
}

}  // namespace rvp::replay
