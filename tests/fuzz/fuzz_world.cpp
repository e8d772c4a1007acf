// The world loader: a file with world:, trajectory: and stereo: sections (a shared world file or
// a scenario's), parsed into the scene the renderer draws, textures included.
#include <cstddef>
#include <cstdint>

#include "core/input_error.h"
#include "tests/fuzz/fuzz_input.h"
#include "vp/world/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = rvp::fuzz::input_file(data, size, "world.yaml");
    try {
        const rvp::world::Scene scene = rvp::world::load_scene_file(path);
    } catch (const rvp::InputError&) {
        // The documented answer to a bad world (exit 2).
    }
    return 0;
}
