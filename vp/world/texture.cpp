#include "vp/world/texture.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "rtl/common/image555.h"
#include "vp/world/yaml_reader.h"

#ifndef RVP_WORLD_IMAGE_FALLBACK
#define RVP_WORLD_IMAGE_FALLBACK ""
#endif

namespace rvp::world {

namespace {

constexpr double kTau = 6.283185307179586;

std::uint64_t mix64(std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double lattice(std::int64_t x, std::int64_t y, std::uint64_t seed) {
    // One mixing round over odd-constant products: plenty for texture noise, and baking a wall
    // evaluates this tens of millions of times.
    const std::uint64_t h = mix64(seed * 0xD6E8FEB86659FD93ull ^ static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
                                  static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full);
    return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

// Fractal sum of value noise, roughly in [-1, 1].
double fbm(double x, double y, std::uint64_t seed, int octaves) {
    double sum = 0, amplitude = 1, norm = 0;
    for (int o = 0; o < octaves; ++o) {
        sum += amplitude * (2 * value_noise(x, y, seed + static_cast<std::uint64_t>(o) * 7919) - 1);
        norm += amplitude;
        amplitude *= 0.5;
        x *= 2.03;
        y *= 2.03;
    }
    return sum / norm;
}

std::uint8_t to_byte(double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }

Rgb lerp(const Rgb& a, const Rgb& b, double t) {
    return {a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t};
}

Rgb shade(const Rgb& c, double offset) { return {c[0] + offset, c[1] + offset, c[2] + offset}; }

// Colour at the centre of a texel, (u, v) in mm with v up.
Rgb procedural(const TextureSpec& s, double u, double v, double width, double height) {
    if (s.type == "solid") return s.color;
    if (s.type == "paint") {
        // Broad mottling plus fine grain, like a roller-painted wall.
        const double broad = fbm(u / s.scale_mm, v / s.scale_mm, s.seed, 3);
        const double fine = 2 * value_noise(u / 1.5, v / 1.5, s.seed + 101) - 1;
        return shade(s.color, s.noise * (0.7 * broad + 0.3 * fine));
    }
    if (s.type == "wood") {
        // Vertical grain: growth rings along u, bent by low-frequency noise along v.
        const double warp = 3.0 * fbm(u / 60.0, v / 400.0, s.seed, 3);
        const double rings = 0.5 + 0.5 * std::sin(kTau * (u / s.scale_mm + warp));
        const double streak = 0.5 + 0.5 * fbm(u / 1.2, v / 80.0, s.seed + 17, 2);
        const double t = std::clamp(0.55 * std::pow(rings, 3.0) + 0.35 * streak, 0.0, 1.0);
        return shade(lerp(s.color, s.dark, t), s.noise * (2 * value_noise(u, v, s.seed + 5) - 1));
    }
    if (s.type == "brick") {
        const double course_h = s.brick_size[1] + s.mortar_mm;
        const double brick_l = s.brick_size[0] + s.mortar_mm;
        const double course = std::floor(v / course_h);
        const double shifted = u + (static_cast<std::int64_t>(course) % 2 != 0 ? brick_l / 2 : 0);
        const double index = std::floor(shifted / brick_l);
        const double in_u = shifted - index * brick_l, in_v = v - course * course_h;
        if (in_u < s.mortar_mm || in_v < s.mortar_mm)
            return shade(s.mortar, s.noise * 0.5 * (2 * value_noise(u / 2, v / 2, s.seed + 3) - 1));
        const double tone =
            2 * lattice(static_cast<std::int64_t>(index), static_cast<std::int64_t>(course), s.seed) - 1;
        const double grain = fbm(u / 8, v / 8, s.seed + 9, 2);
        return shade(s.color, 18 * tone + s.noise * grain);
    }
    if (s.type == "poster") {
        const int nx = s.cells[0], ny = s.cells[1];
        const int cx = std::clamp(static_cast<int>(u / width * nx), 0, nx - 1);
        const int cy = std::clamp(static_cast<int>((height - v) / height * ny), 0, ny - 1);
        int index = 0;
        if (s.pattern == "checker")
            index = (cx + cy) % 2 + 2 * ((cx / 2 + cy / 2) % 2);
        else if (s.pattern == "quadrants")
            index = (cx * 2 >= nx ? 1 : 0) + (cy * 2 >= ny ? 2 : 0);
        else  // stripes
            index = cx;
        // A poster object without a `texture:` has no colours of its own: the default palette.
        static const std::vector<Rgb> kDefaultColors = {{220, 30, 30}, {30, 60, 200}, {240, 210, 30}, {20, 150, 60}};
        const std::vector<Rgb>& colors = s.colors.empty() ? kDefaultColors : s.colors;
        const Rgb& c = colors[static_cast<std::size_t>(index) % colors.size()];
        return shade(c, s.noise * (2 * value_noise(u / 3, v / 3, s.seed) - 1));
    }
    return s.color;
}

std::string resolve_image(const NodeReader& n, const std::string& name) {
    std::vector<std::filesystem::path> tried;
    std::filesystem::path p(name);
    if (p.is_absolute()) {
        tried.push_back(p);
    } else {
        tried.push_back(std::filesystem::path(n.file()).parent_path() / p);
        if (!std::string(RVP_WORLD_IMAGE_FALLBACK).empty())
            tried.push_back(std::filesystem::path(RVP_WORLD_IMAGE_FALLBACK) / p);
    }
    for (const auto& t : tried) {
        std::error_code ec;  // a symlink loop or an overlong name: refused by the read, with its reason
        if (std::filesystem::exists(t, ec) || ec) return t.string();
    }
    std::string list;
    for (const auto& t : tried) list += (list.empty() ? "" : ", ") + t.string();
    const std::string hint =
        tried.size() > 1 ? "; scripts/setup fetches OpenCV's sample images into " RVP_WORLD_IMAGE_FALLBACK : "";
    n.fail_at(n.node()["file"], n.path() + ".file: image '" + name + "' not found (tried " + list + ")" + hint);
}

}  // namespace

double value_noise(double x, double y, std::uint64_t seed) {
    const double fx = std::floor(x), fy = std::floor(y);
    const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
    double tx = x - fx, ty = y - fy;
    tx = tx * tx * (3 - 2 * tx);
    ty = ty * ty * (3 - 2 * ty);
    const double a = lattice(ix, iy, seed), b = lattice(ix + 1, iy, seed);
    const double c = lattice(ix, iy + 1, seed), d = lattice(ix + 1, iy + 1, seed);
    return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

Texture::Texture(int width, int height, double texel_mm, std::vector<std::uint8_t> rgbx)
    : width_(width),
      height_(height),
      inverse_texel_(static_cast<float>(1.0 / texel_mm)),
      height_mm_(static_cast<float>(height * texel_mm)),
      rgbx_(std::move(rgbx)) {}

std::array<std::uint8_t, 3> Texture::texel(int x, int y) const {
    const std::uint8_t* p = &rgbx_[(static_cast<std::size_t>(y) * width_ + x) * 4];
    return {p[0], p[1], p[2]};
}

std::shared_ptr<const Texture> bake_texture(const TextureSpec& spec, double width_mm, double height_mm) {
    const int w = std::max(1, static_cast<int>(std::ceil(width_mm / spec.texel_mm)));
    const int h = std::max(1, static_cast<int>(std::ceil(height_mm / spec.texel_mm)));
    // The baked grid covers exactly w x h texels; keep the mm scale so sampling stays metric.
    std::vector<std::uint8_t> rgbx(static_cast<std::size_t>(w) * h * 4, 255);
    if (spec.type == "image") {
        const cv::Mat image = read_image_bgr(spec.file, "texture");
        cv::Mat resized;
        cv::resize(image, resized, cv::Size(w, h), 0, 0, cv::INTER_AREA);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const cv::Vec3b bgr = resized.at<cv::Vec3b>(y, x);
                std::uint8_t* p = &rgbx[(static_cast<std::size_t>(y) * w + x) * 4];
                p[0] = bgr[2];
                p[1] = bgr[1];
                p[2] = bgr[0];
            }
    } else {
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const double u = (x + 0.5) * spec.texel_mm;
                const double v = h * spec.texel_mm - (y + 0.5) * spec.texel_mm;
                const Rgb c = procedural(spec, u, v, w * spec.texel_mm, h * spec.texel_mm);
                std::uint8_t* p = &rgbx[(static_cast<std::size_t>(y) * w + x) * 4];
                for (int k = 0; k < 3; ++k) p[k] = to_byte(c[k]);
            }
    }
    return std::make_shared<Texture>(w, h, spec.texel_mm, std::move(rgbx));
}

TextureSpec parse_texture(const NodeReader& n, TextureSpec base) {
    static const std::vector<std::string> types = {"paint", "wood", "brick", "poster", "solid", "image"};
    n.expect_map({"type", "color", "dark", "mortar", "noise", "scale_mm", "brick_size", "mortar_mm", "pattern",
                  "colors", "cells", "file", "texel_mm", "seed"});
    TextureSpec s = base;
    s.type = n.choice("type", base.type, types);
    if (s.type != base.type) {
        // Another kind than the object's default: start from that kind's own colours.
        if (s.type == "brick") s.color = {165, 70, 45};
        if (s.type == "wood") {
            s.color = {175, 115, 60};
            s.dark = {155, 100, 50};
            s.scale_mm = 9;
        }
    }
    s.color = n.color("color", s.color);
    s.dark = n.color("dark", s.dark);
    s.mortar = n.color("mortar", base.mortar);
    s.noise = n.number_in("noise", base.noise, 0, 128);
    s.scale_mm = n.number_in("scale_mm", s.scale_mm, 0, 1e5, true);
    if (n.has("brick_size")) {
        const std::vector<double> b = n.numbers("brick_size", 2);
        if (!(b[0] > 0 && b[1] > 0))
            n.fail_at(n.node()["brick_size"], n.path() + ".brick_size: both sizes must be > 0 mm");
        s.brick_size = {b[0], b[1]};
    }
    s.mortar_mm = n.number_in("mortar_mm", base.mortar_mm, 0, 1e4);
    s.pattern = n.choice("pattern", base.pattern, {"checker", "quadrants", "stripes"});
    if (n.has("colors")) {
        const YAML::Node list = n.node()["colors"];
        if (!list.IsSequence() || list.size() == 0)
            n.fail_at(list, n.path() + ".colors: must be a non-empty list of [r, g, b]");
        s.colors.clear();
        for (std::size_t i = 0; i < list.size(); ++i) {
            YAML::Node holder;
            holder["c"] = list[i];
            // Re-read through a reader so each colour is range-checked at its own location.
            const NodeReader one(holder, n.file(), n.path() + ".colors[" + std::to_string(i) + "]");
            if (!list[i].IsSequence() || list[i].size() != 3)
                n.fail_at(list[i], n.path() + ".colors[" + std::to_string(i) + "]: must be [r, g, b], 0..255");
            s.colors.push_back(one.color("c", {0, 0, 0}));
        }
    }
    if (n.has("cells")) {
        const std::vector<double> c = n.numbers("cells", 2);
        if (c[0] < 1 || c[1] < 1 || c[0] > 64 || c[1] > 64 || c[0] != std::floor(c[0]) || c[1] != std::floor(c[1]))
            n.fail_at(n.node()["cells"], n.path() + ".cells: must be two whole numbers 1..64");
        s.cells = {static_cast<int>(c[0]), static_cast<int>(c[1])};
    }
    s.texel_mm = n.number_in("texel_mm", base.texel_mm, 0.25, 100);
    s.seed = static_cast<std::uint64_t>(n.integer_in("seed", static_cast<int>(base.seed), 0, 1 << 30));
    if (s.type == "image") {
        if (!n.has("file")) n.fail("texture type 'image' needs 'file' (a path to an image)");
        s.file = resolve_image(n, n.string("file"));
        try {
            read_image_bgr(s.file, "texture");
        } catch (const InputError& e) {
            n.fail_at(n.node()["file"], n.path() + ".file: " + e.what());
        }
    } else if (n.has("file")) {
        n.fail_at(n.node()["file"], n.path() + ".file: only allowed with type: image");
    }
    return s;
}

}  // namespace rvp::world
