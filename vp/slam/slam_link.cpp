#include "vp/slam/slam_link.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "core/input_error.h"
#include "core/number_format.h"
#include "rtl/ekf/ref/ekf_engine_ref.h"
#include "rtl/ekf/ref/ekf_keys.h"
#include "rtl/ekf/ref/ekf_params.h"
#include "rtl/harris/ref/harris_keys.h"
#include "rtl/stereo/ref/stereo_keys.h"
#include "rtl/stereo/ref/triangulation.h"
#include "vp/platform/soc.h"
#include "vp/replay/replay.h"
#include "vp/run/firmware_link.h"
#include "vp/scenario/scenario.h"
#include "vp/slam/firmware_structs.h"
#include "vp/slam/top_view.h"

namespace rvp::slam {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string origin_text(const config::Settings& settings, const std::string& model, const std::string& key) {
    const config::Origin& o = settings.at(model, key).origin;
    return o.file.empty() ? "" : o.file + ":" + std::to_string(o.line) + ": ";
}

// Loop closure: a keyframe after the robot has driven this far and come back this close to where
// it started (true poses); a duplicate made there is one the loop closure should have prevented.
constexpr double kLoopMinPathMm = 2000.0;
constexpr double kLoopRadiusMm = 500.0;

// Two estimated landmarks whose true points lie this close are one physical point mapped twice:
// the map cell (docs/thesis.md 5.8) is 200 mm x 2 deg x 30 mm, and true corners of the worlds stand further
// apart than 30 mm, so a pair this close can only be a duplicate.
constexpr double kDuplicateMm = 30.0;

struct Summary {
    double min = 0, max = 0, sum = 0;
    std::vector<double> values;
    void add(double v) {
        min = values.empty() ? v : std::min(min, v);
        max = values.empty() ? v : std::max(max, v);
        sum += v;
        values.push_back(v);
    }
    nlohmann::ordered_json json() const {
        if (values.empty()) return nullptr;
        std::vector<double> sorted = values;
        std::sort(sorted.begin(), sorted.end());
        return {{"min", min},
                {"mean", sum / static_cast<double>(values.size())},
                {"median", sorted[sorted.size() / 2]},
                {"max", max},
                {"count", values.size()}};
    }
};

// Map frame (the EKF's origin: the robot at the first keyframe) <-> world frame.
struct MapFrame {
    world::Pose2 origin;
    Eigen::Vector3d to_world(const Eigen::Vector3d& p) const {
        const double c = std::cos(origin.heading), s = std::sin(origin.heading);
        return {origin.x + c * p.x() - s * p.y(), origin.y + s * p.x() + c * p.y(), p.z()};
    }
    world::Pose2 to_world(const world::Pose2& p) const {
        const Eigen::Vector3d xy = to_world(Eigen::Vector3d(p.x, p.y, 0));
        return {xy.x(), xy.y(), p.heading + origin.heading};
    }
    Eigen::Matrix2d rotation() const {
        const double c = std::cos(origin.heading), s = std::sin(origin.heading);
        Eigen::Matrix2d r;
        r << c, -s, s, c;
        return r;
    }
};

double wrap(double a) { return std::remainder(a, 2 * kPi); }

// A designed corner (a poster's, a box's, the door's) the left camera shows within this many pixels
// of a landmark's creating corner is its ground truth; as replay counts designed corners found.
constexpr double kDesignedCornerPx = 3.0;

// The nearest unoccluded designed corner at `pixel` of the left camera at `cam`. A corner on a
// silhouette (a box's) needs this: the pixel's own ray may pass the box and hit the wall behind.
std::optional<Eigen::Vector3d> designed_corner_at(const world::Scene& scene, const world::RigidTransform& cam,
                                                  const Eigen::Vector2d& pixel) {
    const world::RigidTransform to_camera = cam.inverse();
    std::optional<Eigen::Vector3d> best;
    double best_px = kDesignedCornerPx;
    for (const world::DesignedCorner& corner : scene.world->designed_corners()) {
        const Eigen::Vector3d p = to_camera.apply(corner.position);
        if (p.z() <= 0) continue;
        const double d = (scene.rig.left.project(p) - pixel).norm();
        if (d <= best_px && scene.world->unoccluded(cam.translation, corner)) best_px = d, best = corner.position;
    }
    return best;
}

}  // namespace

config::ModelSpec slam_config_spec() {
    using config::Kind;
    config::ModelSpec spec;
    spec.name = "slam";
    spec.doc = "the SLAM firmware's keyframe policy (firmware/slam); filled into its slam_params";
    spec.keys = {
        {"keyframes",
         Kind::Integer,
         "0",
         "0",
         "100000",
         {},
         "keyframes to process before the firmware exits 0; 0 = until the time limit"},
        {"keyframe_distance",
         Kind::Real,
         "20",
         "0",
         "10000",
         {},
         "a frame becomes a keyframe when odometry since the last one exceeds this distance (mm)..."},
        {"keyframe_angle_deg",
         Kind::Real,
         "2",
         "0",
         "360",
         {},
         "...or this turn (degrees); both 0: every frame the robot can take"},
        {"run_time",
         Kind::Time,
         "0s",
         "0s",
         "1000s",
         {},
         "simulated time after which the firmware ends the run (exit 0); 0 = no limit"},
        {"camera_fps", Kind::Integer, "30", "1", "60", {}, "frame rate the firmware programs the cameras for"},
        {"monitor",
         Kind::Boolean,
         "true",
         "",
         "",
         {},
         "draw the DVI monitor picture (cameras, corners, matches, top view) through the CH7301C; false "
         "leaves the DVI off, which saves the scan-out's DDR2 traffic and the drawing (simulation speed)"},
        {"accelerate",
         Kind::Choice,
         "none",
         "",
         "",
         {"none", "association"},
         "what the firmware hands to hardware: none (the thesis SoC, association in software) or association "
         "(the association unit beside the EKF engine computes Psi, its inverse and the Mahalanobis distance of "
         "every landmark; rtl/ekf/README.md); matching and all come with the matcher core"},
    };
    return spec;
}

slam_params make_params(const config::Settings& settings, const world::Scene& scene) {
    const config::Section ekf_section = settings.section("ekf");
    const config::Section slam_section = settings.section("slam");
    const config::Section encoders = settings.section("encoders");
    ekf::EkfParams ekf_params;
    try {
        ekf_params = ekf::ekf_params_from(ekf_section);
    } catch (const std::invalid_argument& e) {
        throw InputError(std::string("ekf: ") + e.what());
    }
    if (ekf_params.max_landmarks > static_cast<int>(SLAM_MAX_LANDMARKS))
        throw InputError(origin_text(settings, "ekf", "max_landmarks") +
                         "ekf.max_landmarks = " + std::to_string(ekf_params.max_landmarks) +
                         ": the SLAM firmware holds at most " + std::to_string(SLAM_MAX_LANDMARKS) +
                         " landmarks (allowed: 1.." + std::to_string(SLAM_MAX_LANDMARKS) + ")");
    if (ekf_params.landmark_init != ekf::LandmarkInit::InverseJacobian)
        throw InputError(origin_text(settings, "ekf", "landmark_init") +
                         "ekf.landmark_init = kalman_large_prior: the SLAM firmware implements inverse_jacobian "
                         "only (rtl/ekf/README.md says why float32 needs it); robot-vp replay runs both");
    if (scene.rig.left.width != 640 || scene.rig.left.height != 480)
        throw InputError("stereo: the SLAM firmware captures the OV7720's 640 x 480; the scenario's stereo size is " +
                         std::to_string(scene.rig.left.width) + " x " + std::to_string(scene.rig.left.height));

    slam_params p{};
    p.magic = SLAM_PARAMS_MAGIC;
    p.keyframes = static_cast<std::uint32_t>(slam_section.integer("keyframes"));
    p.keyframe_distance_mm = static_cast<float>(slam_section.real("keyframe_distance"));
    p.keyframe_angle_rad = static_cast<float>(slam_section.real("keyframe_angle_deg") * kPi / 180.0);
    p.max_landmarks = static_cast<std::uint32_t>(ekf_params.max_landmarks);
    p.parametrisation =
        ekf_params.parametrisation == ekf::Parametrisation::Cartesian ? SLAM_CARTESIAN : SLAM_CYLINDRICAL;
    p.gate = static_cast<float>(ekf_params.gate);
    p.new_landmark_threshold = static_cast<float>(ekf_params.new_landmark_threshold);
    p.k1 = static_cast<float>(ekf_params.k1);
    p.k2 = static_cast<float>(ekf_params.k2);
    p.k3 = static_cast<float>(ekf_params.k3);
    p.k4 = static_cast<float>(ekf_params.k4);
    p.sigma_range_mm = static_cast<float>(ekf_params.sigma_range_mm);
    p.sigma_bearing_rad = static_cast<float>(ekf_params.sigma_bearing_rad);
    p.sigma_height_mm = static_cast<float>(ekf_params.sigma_height_mm);
    p.cell_range_mm = static_cast<float>(ekf_params.cell_range_mm);
    p.cell_height_mm = static_cast<float>(ekf_params.cell_height_mm);
    p.cell_angle_deg = static_cast<float>(ekf_params.cell_angle_deg);
    // As replay does: with a rendered world the mount is the world's rig, so heights are floor heights.
    p.camera_forward_mm = static_cast<float>(scene.rig.mount.forward);
    p.camera_left_mm = static_cast<float>(scene.rig.mount.left);
    p.camera_height_mm = static_cast<float>(scene.rig.mount.height);
    p.state_in_bram = ekf_section.choice(ekf::kStateStores, "sigma") == ekf::StateStore::Bram ? 1u : 0u;
    p.counts_per_rev = static_cast<std::uint32_t>(encoders.integer("counts_per_rev"));
    p.wheel_radius_mm = static_cast<float>(encoders.real("wheel_radius"));
    p.wheel_separation_mm = static_cast<float>(encoders.real("wheel_separation"));
    p.matcher = firmware_matcher_params(stereo::matcher_params_from(settings.section("matcher")));
    p.rig = firmware_rig(replay::calibration_of(scene.rig));
    p.undistort_iterations = STEREO_UNDISTORT_ITERATIONS;
    p.width = static_cast<std::uint32_t>(scene.rig.left.width);
    p.height = static_cast<std::uint32_t>(scene.rig.left.height);
    p.fps = static_cast<std::uint32_t>(slam_section.integer("camera_fps"));
    p.xclk_hz = static_cast<std::uint32_t>(std::lround(settings.section("cam_left").frequency_hz("xclk")));
    p.stop_after_ns = static_cast<std::uint64_t>(slam_section.time_ps("run_time") / 1000);
    p.monitor = slam_section.boolean("monitor") ? 1u : 0u;
    p.harris_subpixel =
        static_cast<std::uint32_t>(settings.section("harris").choice(harris::kSubpixelModes, "subpixel"));
    p.accelerate =
        slam_section.string("accelerate") == "association" ? SLAM_ACCELERATE_ASSOCIATION : SLAM_ACCELERATE_NONE;
    return p;
}

Evaluation evaluate(const MemoryReader& read, std::uint32_t report_address, const slam_params& params,
                    const world::Scene& scene, const std::vector<LeftCapture>& left_captures, double frame_period_s,
                    double simulated_s, const std::string& plot_path) {
    Evaluation ev;
    nlohmann::ordered_json& m = ev.metrics;
    nlohmann::ordered_json warnings = nlohmann::ordered_json::array();
    auto report = std::make_unique<slam_report>();
    if (!read(report_address, report.get(), sizeof(slam_report)) || report->magic != SLAM_REPORT_MAGIC) {
        m["status"] = "no report";
        warnings.push_back("the firmware did not start its slam_report (magic missing)");
        m["warnings"] = warnings;
        return ev;
    }
    const std::uint32_t kept = std::min(report->keyframes, SLAM_MAX_FRAMES);
    const std::uint32_t landmarks = std::min(report->landmark_count, SLAM_MAX_LANDMARKS);
    m["status"] = report->status == 1 ? "finished" : report->status == 0 ? "running" : "error";
    m["firmware_status"] = report->status;
    m["keyframes"] = report->keyframes;
    m["frames_seen"] = report->frames_seen;
    m["landmarks"] = report->landmark_count;
    m["state_full_drops"] = report->state_full_drops;
    m["capture_drops"] = report->capture_drops;
    m["latch_overruns"] = report->latch_overruns;
    m["matcher_failures"] = report->matcher_failures;
    if (report->status < 0)
        warnings.push_back(fmt::format("the firmware stopped on error {} (detail {}): firmware/slam/README.md",
                                       report->status, report->error_detail));
    if (report->capture_drops > 0)
        warnings.push_back(
            fmt::format("{} keyframe captures dropped by a camera (predict only)", report->capture_drops));
    if (report->matcher_failures > 0)
        warnings.push_back(
            fmt::format("{} keyframes refused by the matcher (a capacity; predict only)", report->matcher_failures));
    if (report->keyframes > SLAM_MAX_FRAMES)
        warnings.push_back(
            fmt::format("{} keyframes processed, the first {} recorded", report->keyframes, SLAM_MAX_FRAMES));
    if (report->state_full_drops > 0)
        warnings.push_back(fmt::format("EKF state full: {} new landmarks dropped at N = {}", report->state_full_drops,
                                       params.max_landmarks));

    // The state store: mean and packed Sigma, as the engine left it.
    const std::uint32_t capacity = report->state_capacity;
    std::vector<std::uint32_t> store;
    if (capacity >= 3 && capacity <= 3 + 3 * SLAM_MAX_LANDMARKS) {
        store.resize(ekf::store_words(capacity));
        if (!read(report->state_addr, store.data(), store.size() * 4)) store.clear();
    }
    if (store.empty())
        warnings.push_back(fmt::format("EKF state store at 0x{:08x} is not readable", report->state_addr));
    auto word = [&](std::uint32_t index) {
        float f;
        std::memcpy(&f, &store[index], 4);
        return static_cast<double>(f);
    };
    auto sigma = [&](std::uint32_t r, std::uint32_t c) { return word(ekf::sigma_word(capacity, r, c)); };

    // Keyframe k's left capture is the FRAME_COUNT-th record of cam_rx_left.
    auto vsync_of = [&](const slam_frame_record& r) -> const LeftCapture* {
        if (r.left_frame == 0 || r.left_frame > left_captures.size()) return nullptr;
        return &left_captures[r.left_frame - 1];
    };
    if (kept == 0 || !vsync_of(report->frames[0])) {
        warnings.push_back(kept == 0 ? "no keyframe was processed" : "keyframe 0 has no capture record");
        m["warnings"] = warnings;
        return ev;
    }
    // The firmware's odometry starts from the encoders' reset counts: the EKF's origin (mu_0 = 0) is
    // the robot's pose at t = 0.
    MapFrame map;
    map.origin = scene.trajectory.pose_at(0.0);

    Summary pose_error, heading_error, latency, matches, corners_left, corners_right, observations;
    nlohmann::ordered_json timeline = nlohmann::ordered_json::array();
    std::vector<TopViewPose> true_path, estimated_path;
    std::vector<std::optional<world::Pose2>> truth_at(kept);  // by keyframe (a record may lack its capture)
    bool keeps_up = true;
    std::ostringstream table;
    table << fmt::format("{:>4} {:>6} {:>9} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9} {:>5} {:>5} {:>5} {:>8}\n", "kf",
                         "frame", "vsync_s", "capt_ms", "harr_ms", "match_ms", "tri_ms", "pred_ms", "upd_ms",
                         "total_ms", "match", "obs", "lmk", "err_mm");
    for (std::uint32_t k = 0; k < kept; ++k) {
        const slam_frame_record& r = report->frames[k];
        const LeftCapture* cap = vsync_of(r);
        if (!cap) {
            warnings.push_back(fmt::format("keyframe {}: left frame {} has no capture record", k, r.left_frame));
            continue;
        }
        const double vsync = cap->vsync.to_seconds();
        const world::Pose2 truth = scene.trajectory.pose_at(vsync);
        const world::Pose2 est = map.to_world(world::Pose2::from_polar(r.pose[0], r.pose[1], r.pose[2]));
        const double err = std::hypot(est.x - truth.x, est.y - truth.y);
        const double herr = wrap(est.heading - truth.heading) * 180.0 / kPi;
        pose_error.add(err);
        heading_error.add(std::fabs(herr));
        matches.add(r.matches);
        corners_left.add(r.corners_left);
        corners_right.add(r.corners_right);
        observations.add(r.observations);
        if (r.corners_left == 0 || r.corners_right == 0)
            warnings.push_back(fmt::format("keyframe {}: no corners in view (left {}, right {}): no texture?", k,
                                           r.corners_left, r.corners_right));
        auto s = [](std::uint64_t ns) { return static_cast<double>(ns) * 1e-9; };
        const double total = s(r.t_updated_ns) - vsync;
        latency.add(total);
        if (total > frame_period_s) keeps_up = false;
        truth_at[k] = truth;
        true_path.push_back({truth.x, truth.y, truth.heading, {}});
        Eigen::Matrix2d cov_xy = Eigen::Matrix2d::Zero();
        {
            // Position covariance of the polar pose: J = d(x, y)/d(r_r, r_alpha).
            const double rr = r.pose[0], ra = r.pose[1];
            Eigen::Matrix2d j;
            j << std::cos(ra), -rr * std::sin(ra), std::sin(ra), rr * std::cos(ra);
            Eigen::Matrix2d p;
            p << r.pose_cov[0], r.pose_cov[1], r.pose_cov[1], r.pose_cov[3];
            cov_xy = map.rotation() * j * p * j.transpose() * map.rotation().transpose();
        }
        estimated_path.push_back({est.x, est.y, est.heading, cov_xy});
        nlohmann::ordered_json row = {
            {"keyframe", k},
            {"camera_frame", cap->camera_frame},
            {"vsync_s", vsync},
            {"capture_s", s(r.t_captured_ns) - vsync},
            {"harris_s", s(r.t_corners_ns) - s(r.t_captured_ns)},
            {"match_s", s(r.t_matched_ns) - s(r.t_corners_ns)},
            {"triangulate_s", s(r.t_triangulated_ns) - s(r.t_matched_ns)},
            {"predict_s", s(r.t_predicted_ns) - s(r.t_triangulated_ns)},
            {"update_s", s(r.t_updated_ns) - s(r.t_predicted_ns)},
            {"total_s", total},
            {"keeps_up", total <= frame_period_s},
            {"corners_left", r.corners_left},
            {"corners_right", r.corners_right},
            {"matches", r.matches},
            {"observations", r.observations},
            {"ekf_outcomes",
             {{"matched", r.matched},
              {"new", r.added},
              {"dropped_ambiguous", r.dropped_ambiguous},
              {"dropped_by_cell", r.dropped_by_cell},
              {"dropped_full", r.dropped_full},
              {"dropped_degenerate", r.dropped_degenerate}}},
            {"landmarks", r.landmarks},
            {"engine_cycles", r.engine_cycles},
            {"u_r_mm", r.u_r},
            {"u_beta_rad", r.u_beta},
            {"pose", {{"x", est.x}, {"y", est.y}, {"heading_deg", est.heading * 180.0 / kPi}}},
            {"true_pose", {{"x", truth.x}, {"y", truth.y}, {"heading_deg", truth.heading * 180.0 / kPi}}},
            {"pose_error_mm", err},
            {"heading_error_deg", herr}};
        timeline.push_back(row);
        const bool print = kept <= 12 || k < 5 || k + 5 >= kept;
        if (print)
            table << fmt::format(
                "{:>4} {:>6} {:>9.4f} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>9.2f} {:>5} {:>5} {:>5} "
                "{:>8.1f}\n",
                k, cap->camera_frame, vsync, row["capture_s"].get<double>() * 1e3, row["harris_s"].get<double>() * 1e3,
                row["match_s"].get<double>() * 1e3, row["triangulate_s"].get<double>() * 1e3,
                row["predict_s"].get<double>() * 1e3, row["update_s"].get<double>() * 1e3, total * 1e3, r.matches,
                r.observations, r.landmarks, err);
        else if (k == 5)
            table << fmt::format("{:>4}\n", "...");
        // The trajectory leaving the world: the left camera's axis hits no surface.
        const world::RigidTransform cam = scene.rig.left_to_world(truth);
        if (!scene.world->cast(cam.translation, cam.rotation * Eigen::Vector3d::UnitZ()))
            warnings.push_back(
                fmt::format("keyframe {}: the left camera looks at no world surface: the trajectory "
                            "leaves the world",
                            k));
    }

    // Landmarks: estimate (map frame -> world) against the world point seen at the corner that
    // created it, by a ray cast from the true camera pose of that keyframe.
    Summary landmark_error;
    std::vector<TopViewLandmark> plot_landmarks;
    std::vector<std::optional<Eigen::Vector3d>> truth_points(landmarks);
    nlohmann::ordered_json landmark_rows = nlohmann::ordered_json::array();
    for (std::uint32_t j = 0; j < landmarks && !store.empty(); ++j) {
        const std::uint32_t base = 3 + 3 * j;
        const double a = word(base), b = word(base + 1), c = word(base + 2);
        Eigen::Vector3d map_xyz;
        Eigen::Matrix2d j_xy;
        if (params.parametrisation == SLAM_CARTESIAN) {
            map_xyz = {a, b, c};
            j_xy = Eigen::Matrix2d::Identity();
        } else {
            map_xyz = {a * std::cos(b), a * std::sin(b), c};
            j_xy << std::cos(b), -a * std::sin(b), std::sin(b), a * std::cos(b);
        }
        Eigen::Matrix2d p;
        p << sigma(base, base), sigma(base, base + 1), sigma(base, base + 1), sigma(base + 1, base + 1);
        TopViewLandmark lm;
        lm.estimate = map.to_world(map_xyz);
        lm.covariance_xy = map.rotation() * j_xy * p * j_xy.transpose() * map.rotation().transpose();
        const slam_landmark_record& rec = report->landmarks[j];
        nlohmann::ordered_json row = {{"landmark", j},
                                      {"xyz_mm", {lm.estimate.x(), lm.estimate.y(), lm.estimate.z()}},
                                      {"first_keyframe", rec.first_keyframe},
                                      {"updates", rec.updates}};
        if (rec.first_keyframe < kept) {
            const LeftCapture* cap = vsync_of(report->frames[rec.first_keyframe]);
            if (cap) {
                const world::Pose2 truth = scene.trajectory.pose_at(cap->vsync.to_seconds());
                const world::RigidTransform cam = scene.rig.left_to_world(truth);
                const Eigen::Vector2d pixel(rec.first_left_px[0], rec.first_left_px[1]);
                const Eigen::Vector3d ray = cam.rotation * scene.rig.left.pixel_ray(pixel);
                std::optional<Eigen::Vector3d> seen = designed_corner_at(scene, cam, pixel);
                if (!seen)
                    if (const auto hit = scene.world->cast(cam.translation, ray))
                        seen = cam.translation + ray.normalized() * hit->distance;
                if (seen) {
                    const Eigen::Vector3d point = *seen;
                    truth_points[j] = point;
                    lm.truth = point;
                    const double e = (lm.estimate - point).norm();
                    landmark_error.add(e);
                    row["true_xyz_mm"] = {point.x(), point.y(), point.z()};
                    row["error_mm"] = e;
                }
            }
        }
        plot_landmarks.push_back(lm);
        landmark_rows.push_back(row);
    }
    // The same physical point mapped twice; those made at loop closure separately.
    std::vector<bool> closing(kept, false);
    int closing_keyframes = 0;
    {
        double path = 0;
        const world::Pose2 *start = nullptr, *previous = nullptr;
        for (std::uint32_t k = 0; k < kept; ++k) {
            if (!truth_at[k]) continue;
            const world::Pose2& p = *truth_at[k];
            if (previous) path += std::hypot(p.x - previous->x, p.y - previous->y);
            if (!start) start = &p;
            previous = &p;
            closing[k] = path > kLoopMinPathMm && std::hypot(p.x - start->x, p.y - start->y) < kLoopRadiusMm;
            closing_keyframes += closing[k] ? 1 : 0;
        }
    }
    int duplicates = 0, loop_duplicates = 0;
    for (std::uint32_t i = 0; i < landmarks; ++i)
        for (std::uint32_t j = i + 1; j < landmarks; ++j)
            if (truth_points[i] && truth_points[j] && (*truth_points[i] - *truth_points[j]).norm() < kDuplicateMm) {
                // Two landmarks of one keyframe at one point are one corner detected twice (the NMS
                // window lets two responses of a blurred corner through), not a map that failed to
                // recognise a point it knew.
                const std::uint32_t older = report->landmarks[i].first_keyframe,
                                    newer = report->landmarks[j].first_keyframe;
                if (older == newer) continue;
                ++duplicates;
                if (newer < kept && older < kept && closing[newer] && !closing[older]) ++loop_duplicates;
            }

    const slam_frame_record& last = report->frames[kept - 1];
    m["final_pose_error_mm"] = pose_error.values.back();
    m["final_heading_error_deg"] = heading_error.values.back();
    m["pose_error_mm"] = pose_error.json();
    m["heading_error_deg"] = heading_error.json();
    m["landmark_error_mm"] = landmark_error.json();
    m["duplicate_landmarks"] = duplicates;
    m["loop_closure_keyframes"] = closing_keyframes;
    m["loop_closure_duplicates"] = loop_duplicates;
    m["corners_left"] = corners_left.json();
    m["corners_right"] = corners_right.json();
    m["matches"] = matches.json();
    m["observations"] = observations.json();
    m["latency_s"] = latency.json();
    m["frame_period_s"] = frame_period_s;
    m["keeps_up_with_frame_rate"] = keeps_up;
    m["sustainable_keyframe_rate_hz"] =
        latency.sum > 0 ? static_cast<double>(latency.values.size()) / latency.sum : 0.0;
    m["cpu_wfi_s"] = static_cast<double>(report->wfi_ns) * 1e-9;
    m["cpu_wfi_fraction"] = simulated_s > 0 ? static_cast<double>(report->wfi_ns) * 1e-9 / simulated_s : 0.0;
    m["final_landmarks"] = last.landmarks;
    m["warnings"] = warnings;
    m["timeline"] = timeline;
    m["map"] = landmark_rows;
    if (!plot_path.empty()) {
        write_top_view(plot_path, true_path, estimated_path, plot_landmarks,
                       fmt::format("{} keyframes, {} landmarks, final pose error {}", kept, landmarks,
                                   format_si(pose_error.values.back() * 1e-3, "m")));
        m["plot"] = plot_path;
    }
    std::ostringstream summary;
    summary << "SLAM timeline (exposure = left VSYNC to EKF update done; frame period "
            << fmt::format("{:.2f}", frame_period_s * 1e3) << " ms):\n"
            << table.str()
            << fmt::format(
                   "keyframes {}, landmarks {}, final pose error {:.1f} mm / {:.2f} deg, landmark error "
                   "mean {:.1f} mm, duplicates {} ({} at loop closure), keeps up with the frame rate: {}\n",
                   kept, landmarks, pose_error.values.back(), heading_error.values.back(),
                   landmark_error.values.empty() ? 0.0 : landmark_error.sum / landmark_error.values.size(), duplicates,
                   loop_duplicates, keeps_up ? "yes" : "no");
    ev.timeline_table = summary.str();
    return ev;
}

namespace {

class SlamFirmwareLink : public run::FirmwareLink {
public:
    std::string name() const override { return "slam"; }

    bool applies(const run::LinkContext& run) const override { return run.soc.firmware_symbols().has("slam_params"); }

    void before_run(const run::LinkContext& run) override {
        const Scenario& scenario = run.scenario;
        if (!scenario.scene)
            throw InputError(scenario.file + ":1:1: firmware '" + scenario.firmware +
                             "' is the SLAM firmware: the scenario needs world:, trajectory: and stereo:");
        params_ = make_params(run.settings, *scenario.scene);
        const std::uint32_t address = *run.soc.firmware_symbols().object("slam_params", sizeof params_);
        if (!run.soc.write_memory(address, &params_, sizeof params_))
            throw InputError(scenario.firmware_path + ": slam_params at " + fmt::format("0x{:08x}", address) +
                             " is not in memory");
    }

    std::string after_run(const run::LinkContext& run, double simulated_s, nlohmann::ordered_json& metrics) override {
        const Soc& soc = run.soc;
        const std::optional<std::uint32_t> report = soc.firmware_symbols().object("slam_report", sizeof(slam_report));
        if (!report) {
            metrics["slam"] = {{"status", "no report"}, {"warnings", {"the firmware has no slam_report symbol"}}};
            return "";
        }
        std::vector<LeftCapture> captures;
        for (const CaptureRecord& r : soc.cam_rx_left.records()) captures.push_back({r.camera_frame, r.frame_start});
        double frame_period = soc.cam_left.metrics().value("frame_period_s", 0.0);
        if (!(frame_period > 0)) frame_period = 1.0 / params_.fps;
        const Evaluation ev = evaluate(
            [&soc](std::uint64_t a, void* out, std::size_t n) { return soc.read_memory(a, out, n); }, *report, params_,
            *run.scenario.scene, captures, frame_period, simulated_s, (run.out_dir / "top_view.png").string());
        metrics["slam"] = ev.metrics;
        add_keyframe_phases(soc.simctl.phases(), metrics["slam"]);
        return ev.timeline_table;
    }

private:
    // Each keyframe's named firmware phases (simctl PHASE) in its timeline row, as "phases": {name:
    // seconds}. The firmware names a keyframe's stages back to back from "capture" to the end of
    // "ekf update" and then ends the phase, so keyframe k is the k-th run of phases without a gap.
    static void add_keyframe_phases(const std::vector<SimCtl::Phase>& phases, nlohmann::ordered_json& slam) {
        std::vector<nlohmann::ordered_json> keyframes;
        for (std::size_t i = 0; i < phases.size(); ++i) {
            if (i == 0 || phases[i].start != phases[i - 1].end)
                keyframes.emplace_back(nlohmann::ordered_json::object());
            keyframes.back()[phases[i].name] = (phases[i].end - phases[i].start).to_seconds();
        }
        if (!slam.contains("timeline")) return;
        for (auto& row : slam["timeline"]) {
            const std::size_t k = row.value("keyframe", keyframes.size());
            if (k < keyframes.size()) row["phases"] = keyframes[k];
        }
    }

    slam_params params_{};  // as written before the run; the evaluation needs them
};

}  // namespace

void register_firmware_link(run::FirmwareLinkRegistry& registry) {
    registry.add("slam", [] { return std::make_unique<SlamFirmwareLink>(); });
}

}  // namespace rvp::slam
