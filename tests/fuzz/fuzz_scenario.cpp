// The scenario loader as `robot-vp check` runs it before the SoC is built: YAML -> every model's
// settings (the platform's whole key registry), --set-free, the world, trajectory and stereo rig.
// SystemC is not elaborated (one elaboration per process); the firmware name is not resolved.
#include <cstddef>
#include <cstdint>

#include "core/config.h"
#include "core/input_error.h"
#include "rtl/stereo/ref/stereo_keys.h"
#include "tests/fuzz/fuzz_input.h"
#include "vp/platform/soc.h"
#include "vp/scenario/scenario.h"
#include "vp/slam/slam_link.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const rvp::config::Registry registry = [] {
        rvp::config::Registry r;
        rvp::Soc::declare(r);
        r.add(rvp::stereo::stereo_config_spec());
        r.add(rvp::slam::slam_config_spec());
        return r;
    }();
    const std::string path = rvp::fuzz::input_file(data, size, "scenario.yaml");
    rvp::config::Settings settings(registry);
    try {
        const rvp::Scenario scenario = rvp::load_scenario(path, settings, {}, "");
        (void)rvp::settings_json(settings);  // every value formatted, as the report does
    } catch (const rvp::InputError&) {
        // The documented answer to a bad scenario (exit 2).
    }
    return 0;
}
