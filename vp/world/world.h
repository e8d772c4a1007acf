// The 3-D world of a scenario: textured planar surfaces (walls, floor, boxes, posters, panels, a
// door with its frame, panels and handle) in the world frame (x, y on the floor, z up, mm), and
// the designed corners whose true 3-D positions are the ground truth for corner, matching and
// triangulation tests.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <yaml-cpp/yaml.h>

#include "vp/world/texture.h"

namespace rvp::world {

// A planar region: local coordinates (u, v) in mm, u along u_axis, v along v_axis, both
// orthonormal; the region is [0, width] x [0, height], cut to `polygon` when it is not empty.
// Surfaces are seen from both sides.
struct Surface {
    std::string name;
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    Eigen::Vector3d u_axis = Eigen::Vector3d::UnitX();
    Eigen::Vector3d v_axis = Eigen::Vector3d::UnitY();
    double width = 0;
    double height = 0;
    std::vector<Eigen::Vector2d> polygon;
    std::shared_ptr<const Texture> texture;

    Eigen::Vector3d normal() const { return u_axis.cross(v_axis); }
    Eigen::Vector3d point(double u, double v) const { return origin + u * u_axis + v * v_axis; }
    // Inline: the renderer calls it per sample for polygon surfaces.
    bool contains(double u, double v) const {
        if (u < 0 || v < 0 || u > width || v > height) return false;
        if (polygon.empty()) return true;
        // Crossing number: count polygon edges crossed by the ray from (u, v) towards +u.
        bool inside = false;
        for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
            const Eigen::Vector2d& a = polygon[i];
            const Eigen::Vector2d& b = polygon[j];
            if ((a.y() > v) != (b.y() > v) && u < (b.x() - a.x()) * (v - a.y()) / (b.y() - a.y()) + a.x())
                inside = !inside;
        }
        return inside;
    }
    // The region's outline in world coordinates (rectangle corners or polygon vertices).
    std::vector<Eigen::Vector3d> outline() const;
};

// A corner placed on purpose (frame, panel, handle, ...); `surface` indexes World::surfaces().
struct DesignedCorner {
    std::string name;
    Eigen::Vector3d position;
    std::size_t surface = 0;
};

struct Hit {
    std::size_t surface = 0;
    double distance = 0;  // along the unit ray direction, mm
};

class World {
public:
    // Surfaces later in the list win over earlier ones lying within this depth (decals).
    static constexpr double kCoplanarTolerance = 0.5;

    std::size_t add_surface(Surface surface);
    void add_corner(DesignedCorner corner) { corners_.push_back(std::move(corner)); }
    void set_background(const Rgb& rgb) { background_ = rgb; }

    const std::vector<Surface>& surfaces() const { return surfaces_; }
    const std::vector<DesignedCorner>& designed_corners() const { return corners_; }
    const Rgb& background() const { return background_; }

    // Nearest surface along origin + t * direction (direction need not be unit), t > 0.
    std::optional<Hit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;
    // True when nothing else lies between `eye` and the corner (its own surface excepted).
    bool unoccluded(const Eigen::Vector3d& eye, const DesignedCorner& corner) const;

private:
    std::vector<Surface> surfaces_;
    std::vector<DesignedCorner> corners_;
    Rgb background_{60, 60, 60};
};

// Parses a scenario's `world:` section; `file` is the scenario file (error locations, texture
// paths relative to its folder).
World parse_world(const YAML::Node& section, const std::string& file);

}  // namespace rvp::world
