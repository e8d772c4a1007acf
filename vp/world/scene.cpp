#include "vp/world/scene.h"

#include "vp/config/config.h"

namespace rvp::world {

Scene load_scene(const YAML::Node& root, const std::string& file) {
    if (!root.IsMap()) throw config::Error(config::Origin{file, 0, 0}, "a scenario must be a YAML mapping");
    Scene scene;
    scene.world = std::make_shared<const World>(parse_world(root["world"], file));
    scene.trajectory = parse_trajectory(root["trajectory"], file);
    scene.rig = parse_stereo(root["stereo"], file);
    return scene;
}

Scene load_scene_file(const std::string& path) {
    YAML::Node root;
    try {
        root = YAML::LoadFile(path);
    } catch (const YAML::BadFile&) {
        throw config::Error(config::Origin{path, 0, 0}, "cannot open the scenario file");
    } catch (const YAML::ParserException& e) {
        throw config::Error(config::Origin{path, e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg);
    }
    return load_scene(root, path);
}

}  // namespace rvp::world
