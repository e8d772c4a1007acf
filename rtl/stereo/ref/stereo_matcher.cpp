#include "rtl/stereo/ref/stereo_matcher.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/input_error.h"
#include "rtl/stereo/ref/triangulation.h"

namespace rvp::stereo {
namespace {

int expand_to_8bit(int v) { return (v << 3) | (v >> 2); }

int intensity(std::uint16_t pixel, Intensity kind, IntensityScale scale) {
    int r = Image555::red(pixel), g = Image555::green(pixel), b = Image555::blue(pixel);
    if (scale == IntensityScale::EightBit) {
        r = expand_to_8bit(r);
        g = expand_to_8bit(g);
        b = expand_to_8bit(b);
    }
    switch (kind) {
    case Intensity::Green: return g;
    case Intensity::Luminance: return (77 * r + 150 * g + 29 * b) >> 8;
    case Intensity::SumRgb: return r + g + b;
    }
    return g;
}

// The SSD patch of every corner, read once (side x side values, row by row, side = window + 2 x
// window_shift): a frame has a few hundred corners but thousands of candidate pairs. Pixels outside
// the image are the nearest edge pixel, so a corner close to the border still gets a window.
std::vector<int> corner_patches(const Image555& image, const std::vector<Corner>& corners, int side, Intensity kind,
                                IntensityScale scale) {
    const int half = side / 2;
    std::vector<int> values;
    values.reserve(corners.size() * static_cast<std::size_t>(side) * side);
    for (const Corner& c : corners)
        for (int dy = -half; dy <= half; ++dy)
            for (int dx = -half; dx <= half; ++dx) {
                const int x = std::clamp(c.x + dx, 0, image.width - 1);
                const int y = std::clamp(c.y + dy, 0, image.height - 1);
                values.push_back(intensity(image.pixels[static_cast<std::size_t>(y) * image.width + x], kind, scale));
            }
    return values;
}

// SSD of the source corner's window (the centre of its patch) against the target's window moved by
// (shift_x, shift_y) inside the target's patch.
long long window_ssd(const int* source_patch, const int* target_patch, int side, int window, int shift_x, int shift_y) {
    const int margin = (side - window) / 2;
    long long ssd = 0;
    for (int y = 0; y < window; ++y) {
        const int* s = source_patch + (y + margin) * side + margin;
        const int* t = target_patch + (y + margin + shift_y) * side + margin + shift_x;
        for (int x = 0; x < window; ++x) {
            const long long d = s[x] - t[x];
            ssd += d * d;
        }
    }
    return ssd;
}

// Window shifts up to `radius` px, smallest first (Chebyshev ring, then raster order), so of equal
// SSDs the least shifted wins.
std::vector<std::pair<int, int>> shifts_by_size(int radius) {
    std::vector<std::pair<int, int>> shifts;
    for (int ring = 0; ring <= radius; ++ring)
        for (int y = -ring; y <= ring; ++y)
            for (int x = -ring; x <= ring; ++x)
                if (std::max(std::abs(x), std::abs(y)) == ring) shifts.emplace_back(x, y);
    return shifts;
}

int chebyshev(int ax, int ay, int bx, int by) { return std::max(std::abs(ax - bx), std::abs(ay - by)); }

// Every candidate label of every left corner in one flat store (labels of corner i are
// [first[i], first[i + 1]), in right-index order), so the relaxation steps walk contiguous arrays.
struct LabelStore {
    std::vector<int> first;
    std::vector<int> right, dx, dy;
    std::vector<double> p;
    std::vector<char> alive;     // 0 once uniqueness or ordering has removed it (p is then 0 too)
    std::vector<double> p_none;  // p(l*) per left corner
    std::vector<char> resolved;
    int begin(int i) const { return first[i]; }
    int end(int i) const { return first[i + 1]; }
};

// For each label, the labels of the neighbours that support it (eq 3.7), in the order the sum adds
// them (neighbour index, then label order). Fixed for the whole relaxation, so it is built once
// instead of being searched for again in every step; the sum itself is unchanged.
struct SupportLists {
    std::vector<int> first;  // label L is supported by labels[first[L] .. first[L + 1])
    std::vector<int> labels;
};

SupportLists support_lists(const LabelStore& store, const std::vector<Corner>& corners, const MatcherParams& params) {
    // Labels binned on a grid of (dx, dy) cells one largest tolerance wide: the labels that can
    // support a label lie in its cell and the 8 around it, whatever corner they belong to. Then the
    // exact test: another corner at Chebyshev distance < R (eq 3.5) and the pair's tolerance.
    const int label_count = static_cast<int>(store.right.size());
    const int corner_count = static_cast<int>(store.first.size()) - 1;
    const int widest = params.label_tolerance +
                       static_cast<int>(std::floor(params.label_tolerance_per_px * (params.neighbour_radius - 1)));
    const int cell = widest + 1;
    std::vector<int> owner(label_count);
    for (int i = 0; i < corner_count; ++i) std::fill(owner.begin() + store.begin(i), owner.begin() + store.end(i), i);
    SupportLists lists;
    lists.first.reserve(static_cast<std::size_t>(label_count) + 1);
    if (label_count == 0) {
        lists.first.push_back(0);
        return lists;
    }
    // Plain variables, not structured bindings: C++17 lets no lambda capture those (clang refuses).
    const auto dx_range = std::minmax_element(store.dx.begin(), store.dx.end());
    const auto dy_range = std::minmax_element(store.dy.begin(), store.dy.end());
    const int dx_min = *dx_range.first, dy_min = *dy_range.first;
    const int columns = (*dx_range.second - dx_min) / cell + 1, rows = (*dy_range.second - dy_min) / cell + 1;
    auto cell_of = [&](int l) { return ((store.dy[l] - dy_min) / cell) * columns + (store.dx[l] - dx_min) / cell; };
    // Cell contents as one array (counting sort), each cell in label order.
    std::vector<int> cell_first(static_cast<std::size_t>(columns) * rows + 1, 0), in_cell(label_count);
    for (int l = 0; l < label_count; ++l) ++cell_first[cell_of(l) + 1];
    std::partial_sum(cell_first.begin(), cell_first.end(), cell_first.begin());
    std::vector<int> fill(cell_first.begin(), cell_first.end() - 1);
    for (int l = 0; l < label_count; ++l) in_cell[fill[cell_of(l)]++] = l;

    std::vector<int> found;
    for (int l = 0; l < label_count; ++l) {
        lists.first.push_back(static_cast<int>(lists.labels.size()));
        const int i = owner[l];
        const int column = (store.dx[l] - dx_min) / cell, row = (store.dy[l] - dy_min) / cell;
        found.clear();
        for (int r = std::max(row - 1, 0); r <= std::min(row + 1, rows - 1); ++r)
            for (int c = std::max(column - 1, 0); c <= std::min(column + 1, columns - 1); ++c)
                for (int k = cell_first[r * columns + c]; k < cell_first[r * columns + c + 1]; ++k) {
                    const int m = in_cell[k], j = owner[m];
                    if (j == i) continue;
                    const int distance = chebyshev(corners[i].x, corners[i].y, corners[j].x, corners[j].y);
                    if (distance >= params.neighbour_radius) continue;
                    const int tolerance =
                        params.label_tolerance + static_cast<int>(std::floor(params.label_tolerance_per_px * distance));
                    if (chebyshev(store.dx[l], store.dy[l], store.dx[m], store.dy[m]) <= tolerance) found.push_back(m);
                }
        // Label order is neighbour order, then each neighbour's label order: the order in which the
        // sum of eq 3.7 adds them.
        std::sort(found.begin(), found.end());
        lists.labels.insert(lists.labels.end(), found.begin(), found.end());
    }
    lists.first.push_back(static_cast<int>(lists.labels.size()));
    return lists;
}

void check_corners(const std::vector<Corner>& corners, const Image555& image, const char* side) {
    for (std::size_t k = 0; k < corners.size(); ++k) {
        const Corner& c = corners[k];
        if (c.x < 0 || c.y < 0 || c.x >= image.width || c.y >= image.height)
            throw InputError(std::string(side) + " corner " + std::to_string(k) + " at (" + std::to_string(c.x) + ", " +
                             std::to_string(c.y) + ") lies outside the " + std::to_string(image.width) + "x" +
                             std::to_string(image.height) + " image");
    }
}

Eigen::Matrix3d essential_matrix(const StereoCalibration& c) {
    Eigen::Matrix3d t_cross;
    t_cross << 0, -c.T.z(), c.T.y(), c.T.z(), 0, -c.T.x(), -c.T.y(), c.T.x(), 0;
    return t_cross * c.R;  // x_r^T E x_l = 0 for X_r = R X_l + T
}

// Distances to a line are compared with this allowance: integer corners of a rectified pair sit
// exactly 1, 2, ... px from each other's lines, and rounding must not decide which side of a 1 px
// band they fall on (the focal length alone moved some across).
constexpr double kBandRoundingPx = 1e-9;

// The epipolar line of a source ray in the target image; distance() in target px.
struct EpipolarLine {
    Eigen::Vector3d line;
    double norm;
    double focal;
    EpipolarLine(const Eigen::Matrix3d& essential, const Eigen::Vector2d& source, double target_focal)
        : line(essential * Eigen::Vector3d(source.x(), source.y(), 1)),
          norm(line.head<2>().norm()),
          focal(target_focal) {}
    double distance(const Eigen::Vector2d& target) const {
        return std::abs(line.dot(Eigen::Vector3d(target.x(), target.y(), 1))) / norm * focal;
    }
};

// The corners of one image as a matching pass reads them.
struct View {
    const std::vector<Corner>* corners = nullptr;
    std::vector<int> patches;           // corner_patches()
    std::vector<Eigen::Vector2d> rays;  // undistorted normalised sub-pixel positions; empty without a calibration
    double focal = 0;                   // fx: normalised units -> this image's px
    Eigen::Vector3d epipole = Eigen::Vector3d::Zero();  // the other camera's centre in this camera's frame
    std::vector<int> by_y;                              // corner indices sorted by y
    // Epipolar search with window shifts: the ray of each corner moved by each shift, corner-major
    // (the band is tested on the point the best-aligned window is centred on).
    std::vector<Eigen::Vector2d> shifted_rays;
};

View make_view(const Image555& image, const std::vector<Corner>& corners, const MatcherParams& params,
               const std::vector<std::pair<int, int>>& shifts, const Camera<double>* camera,
               const Eigen::Vector3d& epipole) {
    View v;
    v.corners = &corners;
    v.patches = corner_patches(image, corners, params.window + 2 * params.window_shift, params.intensity, params.scale);
    if (camera) {
        v.focal = camera->fx;
        v.epipole = epipole;
        for (const Corner& c : corners) v.rays.push_back(undistort_normalised(*camera, c.subpixel_x, c.subpixel_y));
        if (params.search == CandidateSearch::Epipolar && params.window_shift > 0)
            for (std::size_t k = 0; k < corners.size(); ++k) {
                // The undistortion linearised around the corner (central differences over +-1 px):
                // 4 undistortions per corner instead of one per shift. On the OpenCV samples' rig
                // (k1 = -0.28) it stays within 0.05 px of the exact one over +-3 px (worst at the
                // image corners), against a band of 1 px.
                const Corner& c = corners[k];
                const Eigen::Vector2d dx = (undistort_normalised(*camera, c.subpixel_x + 1, c.subpixel_y) -
                                            undistort_normalised(*camera, c.subpixel_x - 1, c.subpixel_y)) /
                                           2.0;
                const Eigen::Vector2d dy = (undistort_normalised(*camera, c.subpixel_x, c.subpixel_y + 1) -
                                            undistort_normalised(*camera, c.subpixel_x, c.subpixel_y - 1)) /
                                           2.0;
                for (const auto& [x, y] : shifts) v.shifted_rays.push_back(v.rays[k] + x * dx + y * dy);
            }
    }
    v.by_y.resize(corners.size());
    std::iota(v.by_y.begin(), v.by_y.end(), 0);
    std::stable_sort(v.by_y.begin(), v.by_y.end(), [&](int a, int b) { return corners[a].y < corners[b].y; });
    return v;
}

// One relaxation pass: the corners of `source` (G1) matched to those of `target` (G2).
struct Pass {
    const View* source;
    const View* target;
    Eigen::Matrix3d essential;  // target_ray^T E source_ray = 0
    int sign;                   // +1: a partner lies left of its corner (left -> right); -1: right -> left
    const std::vector<std::pair<int, int>>* shifts;  // shifts_by_size(window_shift)
};

struct Pairing {
    int source;
    int target;
    int dx;  // source - target
    int dy;
    double p;
    int iteration;
};

struct PassResult {
    std::vector<Pairing> pairings;  // in acceptance order
    MatchStats stats;
};

// Target corners that may be the partner of source corner i, in target-index order.
void find_candidates(const Pass& pass, int i, const MatcherParams& params, std::vector<int>& out) {
    const std::vector<Corner>& sources = *pass.source->corners;
    const std::vector<Corner>& targets = *pass.target->corners;
    const Corner& ci = sources[i];
    auto admissible = [&](int t) {
        const int disparity = pass.sign * (ci.x - targets[t].x);
        if (disparity <= 0) return false;  // the partner lies on the far side: x' < x_i (left -> right)
        return params.max_disparity == 0 || disparity <= params.max_disparity;
    };
    std::optional<EpipolarLine> line;
    if (!pass.source->rays.empty()) line.emplace(pass.essential, pass.source->rays[i], pass.target->focal);
    auto off_line = [&](int t, double limit) { return line->distance(pass.target->rays[t]) > limit + kBandRoundingPx; };
    out.clear();
    if (params.search == CandidateSearch::Epipolar) {
        // With window shifts the band is tested again per shift; here it is widened by what a shift
        // can move a point (a diagonal shift is sqrt(2) x window_shift px, 2 x leaves room for the
        // distortion's local scale).
        const double reach = params.epipolar_half_width + 2.0 * params.window_shift;
        for (int t = 0; t < static_cast<int>(targets.size()); ++t)
            if (admissible(t) && !off_line(t, reach)) out.push_back(t);
        return;
    }
    const int dy_limit = params.vertical_mode == VerticalToleranceMode::PlusMinus ? params.vertical_tolerance
                                                                                  : params.vertical_tolerance / 2;
    const std::vector<int>& by_y = pass.target->by_y;
    auto first =
        std::lower_bound(by_y.begin(), by_y.end(), ci.y - dy_limit, [&](int t, int y) { return targets[t].y < y; });
    for (auto it = first; it != by_y.end() && targets[*it].y <= ci.y + dy_limit; ++it)
        if (admissible(*it) && !(params.epipolar_limit > 0 && off_line(*it, params.epipolar_limit))) out.push_back(*it);
    std::sort(out.begin(), out.end());  // label order = target index order
}

// For each source corner, the others on the same epipolar line of its image (within the band).
std::vector<std::vector<int>> same_epipolar_line(const View& view, double half_width) {
    const int n = static_cast<int>(view.rays.size());
    std::vector<std::vector<int>> out(n);
    for (int i = 0; i < n; ++i) {
        // The line through the corner and the epipole (a point at infinity for a baseline parallel
        // to the image plane); a corner at the epipole itself has no defined line.
        const Eigen::Vector3d line = Eigen::Vector3d(view.rays[i].x(), view.rays[i].y(), 1).cross(view.epipole);
        const double norm = line.head<2>().norm();
        if (!(norm > 0)) continue;
        for (int j = 0; j < n; ++j)
            if (j != i &&
                std::abs(line.dot(Eigen::Vector3d(view.rays[j].x(), view.rays[j].y(), 1))) / norm * view.focal <=
                    half_width + kBandRoundingPx)
                out[i].push_back(j);
    }
    return out;
}

PassResult relax(const Pass& pass, const MatcherParams& params) {
    const std::vector<Corner>& sources = *pass.source->corners;
    const std::vector<Corner>& targets = *pass.target->corners;
    const int side = params.window + 2 * params.window_shift;
    const std::size_t patch_size = static_cast<std::size_t>(side) * side;
    const std::vector<std::pair<int, int>>& shifts = *pass.shifts;
    const bool band_per_shift = params.search == CandidateSearch::Epipolar && params.window_shift > 0;
    PassResult result;
    const int n = static_cast<int>(sources.size());
    LabelStore store;
    store.first.reserve(static_cast<std::size_t>(n) + 1);
    store.p_none.assign(n, 1.0);
    store.resolved.assign(n, 0);

    // Initial probabilities, eqs 3.1-3.4.
    std::vector<int> candidates;
    for (int i = 0; i < n; ++i) {
        const Corner& ci = sources[i];
        find_candidates(pass, i, params, candidates);
        std::optional<EpipolarLine> line;
        if (band_per_shift) line.emplace(pass.essential, pass.source->rays[i], pass.target->focal);
        store.first.push_back(static_cast<int>(store.right.size()));
        double w_sum = 0, w_max = 0;
        for (int t : candidates) {
            const Corner& ct = targets[t];
            long long best_ssd = -1;
            std::pair<int, int> best_shift{0, 0};
            for (std::size_t k = 0; k < shifts.size(); ++k) {
                const auto& shift = shifts[k];
                if (line && line->distance(pass.target->shifted_rays[t * shifts.size() + k]) >
                                params.epipolar_half_width + kBandRoundingPx)
                    continue;
                const long long ssd =
                    window_ssd(&pass.source->patches[i * patch_size], &pass.target->patches[t * patch_size], side,
                               params.window, shift.first, shift.second);
                if (best_ssd < 0 || ssd < best_ssd) best_ssd = ssd, best_shift = shift;
            }
            if (best_ssd < 0) continue;  // no shift of its window lies inside the band
            const double w = 1.0 / (1.0 + params.c * static_cast<double>(best_ssd));
            store.right.push_back(t);
            store.dx.push_back(ci.x - (ct.x + best_shift.first));
            store.dy.push_back(ci.y - (ct.y + best_shift.second));
            store.p.push_back(w);
            w_sum += w;
            w_max = std::max(w_max, w);
        }
        store.p_none[i] = 1.0 - w_max;
        for (std::size_t l = store.first[i]; l < store.p.size(); ++l)
            store.p[l] = store.p[l] / w_sum * (1.0 - store.p_none[i]);
        const int labels = static_cast<int>(store.p.size()) - store.first[i];
        result.stats.candidates += labels;
        if (labels == 0) store.resolved[i] = 1;  // nothing to match: stays "no match"
    }
    store.first.push_back(static_cast<int>(store.right.size()));
    store.alive.assign(store.right.size(), 1);

    const SupportLists supporters = support_lists(store, sources, params);
    const std::vector<std::vector<int>> on_line = params.ordering
                                                      ? same_epipolar_line(*pass.source, params.epipolar_half_width)
                                                      : std::vector<std::vector<int>>{};
    // Whether source i -> target t and source j -> target u cross: opposite order along the line.
    auto crossing = [&](int i, int t, int j, int u) {
        const double source_order = pass.source->rays[i].x() - pass.source->rays[j].x();
        const double target_order = pass.target->rays[t].x() - pass.target->rays[u].x();
        return source_order * target_order < 0;
    };

    std::vector<char> target_taken(targets.size(), 0);
    std::vector<double> support(store.right.size(), 0.0);
    for (int k = 1; k <= params.iterations; ++k) {
        if (std::find(store.resolved.begin(), store.resolved.end(), 0) == store.resolved.end()) break;
        result.stats.iterations_run = k;

        // q_i(l) from the probabilities of step k-1 (all corners updated together), eq 3.7. A label
        // that is no longer alive has p = 0, so adding it changes no sum.
        for (int i = 0; i < n; ++i) {
            if (store.resolved[i]) continue;
            for (int l = store.begin(i); l < store.end(i); ++l) {
                double q = 0;
                if (store.alive[l])
                    for (int s = supporters.first[l]; s < supporters.first[l + 1]; ++s)
                        q += store.p[supporters.labels[s]];
                support[l] = q;
            }
        }
        // Eqs 3.8-3.10, then the acceptance test on the normalised values.
        struct Acceptance {
            int source;
            int label;
            double p;
        };
        std::vector<Acceptance> accepted;
        for (int i = 0; i < n; ++i) {
            if (store.resolved[i]) continue;
            double total = store.p_none[i];
            for (int l = store.begin(i); l < store.end(i); ++l) {
                store.p[l] = store.alive[l] ? store.p[l] * (params.a + params.b * support[l]) : 0.0;
                total += store.p[l];
            }
            if (total > 0) {
                store.p_none[i] /= total;
                for (int l = store.begin(i); l < store.end(i); ++l) store.p[l] /= total;
            }
            for (int l = store.begin(i); l < store.end(i); ++l)
                if (store.alive[l] && store.p[l] > params.accept) accepted.push_back({i, l, store.p[l]});
        }
        // Most probable first, so uniqueness (and ordering) keep the strongest claim.
        std::sort(accepted.begin(), accepted.end(), [](const Acceptance& a, const Acceptance& b) {
            return a.p != b.p ? a.p > b.p : a.source < b.source;
        });
        for (const Acceptance& acc : accepted) {
            const int l = acc.label;
            if (store.resolved[acc.source]) continue;  // accept < 0.5: a second label of a corner just matched
            if (params.uniqueness && target_taken[store.right[l]]) {
                store.alive[l] = 0;
                store.p[l] = 0;
                ++result.stats.rejected_by_uniqueness;
                continue;
            }
            if (!store.alive[l]) {  // crossed a match accepted earlier in this step
                ++result.stats.rejected_by_ordering;
                continue;
            }
            target_taken[store.right[l]] = 1;
            result.pairings.push_back(Pairing{acc.source, store.right[l], store.dx[l], store.dy[l], acc.p, k});
            // Freeze: p = 1 on the accepted label, 0 elsewhere, so neighbours see full support.
            for (int other = store.begin(acc.source); other < store.end(acc.source); ++other) store.p[other] = 0;
            store.p[l] = 1.0;
            store.p_none[acc.source] = 0;
            store.resolved[acc.source] = 1;
            if (params.ordering)
                for (int j : on_line[acc.source]) {
                    if (store.resolved[j]) continue;
                    for (int lj = store.begin(j); lj < store.end(j); ++lj)
                        if (store.alive[lj] && crossing(acc.source, store.right[l], j, store.right[lj])) {
                            store.alive[lj] = 0;
                            store.p[lj] = 0;
                        }
                }
        }
        if (params.uniqueness || params.ordering) {
            // A target corner already matched is no longer a candidate of any open corner; a corner
            // whose candidates are all gone is resolved as "no match".
            for (int i = 0; i < n; ++i) {
                if (store.resolved[i]) continue;
                bool alive_left = false;
                for (int l = store.begin(i); l < store.end(i); ++l) {
                    if (params.uniqueness && store.alive[l] && target_taken[store.right[l]]) {
                        store.alive[l] = 0;
                        store.p[l] = 0;
                    }
                    alive_left = alive_left || store.alive[l];
                }
                if (!alive_left) store.resolved[i] = 1;
            }
        }
    }
    return result;
}

}  // namespace

double epipolar_distance(const StereoCalibration& calibration, double left_x, double left_y, double right_x,
                         double right_y) {
    const Rig<double> rig = make_rig<double>(calibration);
    return EpipolarLine(essential_matrix(calibration), undistort_normalised(rig.left, left_x, left_y),
                        calibration.right.fx)
        .distance(undistort_normalised(rig.right, right_x, right_y));
}

MatcherParams real_camera_params() {
    MatcherParams p;
    p.search = CandidateSearch::Epipolar;
    p.epipolar_half_width = 1.0;
    // 0: the preset expects sub-pixel corners (harris.subpixel = centroid), which sit on the junction in
    // both views; integer Harris corners need window_shift 3 (rtl/stereo/README.md "Real cameras").
    p.window_shift = 0;
    p.label_tolerance_per_px = 0.2;
    p.left_right_check = true;
    p.ordering = true;
    return p;
}

void validate(const MatcherParams& p) {
    auto fail = [](const std::string& what) { throw InputError("stereo matcher: " + what); };
    if (p.vertical_tolerance < 0) fail("vertical_tolerance must be >= 0 px");
    if (p.max_disparity < 0) fail("max_disparity must be >= 0 px (0 = no limit)");
    if (p.window < 1 || p.window % 2 == 0) fail("window must be an odd number >= 1");
    if (p.window_shift < 0) fail("window_shift must be >= 0 px");
    if (!(p.c > 0)) fail("c must be > 0");
    if (p.neighbour_radius < 1) fail("neighbour_radius must be >= 1 px");
    if (p.label_tolerance < 0) fail("label_tolerance must be >= 0 px");
    if (!(p.label_tolerance_per_px >= 0)) fail("label_tolerance_per_px must be >= 0");
    if (!(p.a >= 0) || !(p.b >= 0)) fail("a and b must be >= 0");
    if (!(p.accept > 0 && p.accept < 1)) fail("accept must lie in (0, 1)");
    if (p.iterations < 0) fail("iterations must be >= 0");
    if (!(p.epipolar_limit >= 0)) fail("epipolar_limit must be >= 0 px (0 = off)");
    if (!(p.epipolar_half_width > 0)) fail("epipolar_half_width must be > 0 px");
}

MatchResult match_corners(const Image555& left, const Image555& right, const std::vector<Corner>& left_corners,
                          const std::vector<Corner>& right_corners, const MatcherParams& params,
                          const StereoCalibration* calibration) {
    validate(params);
    if (!calibration) {
        if (params.search == CandidateSearch::Epipolar)
            throw InputError("stereo matcher: the epipolar search needs a calibration");
        if (params.epipolar_limit > 0) throw InputError("stereo matcher: epipolar_limit > 0 needs a calibration");
        if (params.ordering) throw InputError("stereo matcher: the ordering constraint needs a calibration");
    }
    if (left.width != right.width || left.height != right.height)
        throw InputError("stereo matcher: left image is " + std::to_string(left.width) + "x" +
                         std::to_string(left.height) + ", right image " + std::to_string(right.width) + "x" +
                         std::to_string(right.height) + "; they must be the same size");
    check_corners(left_corners, left, "left");
    check_corners(right_corners, right, "right");

    // Undistorted rays only where a test of the epipolar geometry reads them.
    const bool needs_rays = params.search == CandidateSearch::Epipolar || params.epipolar_limit > 0 || params.ordering;
    Rig<double> rig{};
    Eigen::Matrix3d essential = Eigen::Matrix3d::Zero();
    if (needs_rays) {
        rig = make_rig<double>(*calibration);
        essential = essential_matrix(*calibration);
    }
    const std::vector<std::pair<int, int>> shifts = shifts_by_size(params.window_shift);
    const View left_view = make_view(left, left_corners, params, shifts, needs_rays ? &rig.left : nullptr,
                                     needs_rays ? calibration->right_centre_in_left() : Eigen::Vector3d::Zero());
    const View right_view = make_view(right, right_corners, params, shifts, needs_rays ? &rig.right : nullptr,
                                      needs_rays ? calibration->T : Eigen::Vector3d::Zero());

    const PassResult forward = relax(Pass{&left_view, &right_view, essential, +1, &shifts}, params);
    MatchResult result;
    result.stats = forward.stats;
    std::vector<int> confirmed_left;  // right corner -> left corner of the right -> left pass, or -1
    if (params.left_right_check) {
        const PassResult backward = relax(Pass{&right_view, &left_view, essential.transpose(), -1, &shifts}, params);
        confirmed_left.assign(right_corners.size(), -1);
        for (const Pairing& b : backward.pairings) confirmed_left[b.source] = b.target;
    }
    for (const Pairing& f : forward.pairings) {
        if (params.left_right_check && confirmed_left[f.target] != f.source) {
            ++result.stats.rejected_by_left_right;
            continue;
        }
        // The window shift is what the label adds to the corners' own difference.
        const Corner& l = left_corners[f.source];
        const Corner& r = right_corners[f.target];
        const int shift_x = (l.x - r.x) - f.dx, shift_y = (l.y - r.y) - f.dy;
        result.matches.push_back(
            Match{f.source, f.target, f.dx, f.dy, f.p, f.iteration, r.subpixel_x + shift_x, r.subpixel_y + shift_y});
    }
    std::sort(result.matches.begin(), result.matches.end(),
              [](const Match& a, const Match& b) { return a.left < b.left; });
    return result;
}

}  // namespace rvp::stereo
