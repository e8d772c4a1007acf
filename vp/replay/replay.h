// `robot-vp replay`: the reference pipeline (Harris + NMS, Barnard-Thompson matching,
// triangulation, EKF-SLAM) over a frame sequence, without the SoC. The sequence is a scenario's
// rendered world (with ground truth) or a directory of real image pairs with a calibration.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rtl/stereo/ref/calibration.h"
#include "core/config.h"
#include "vp/world/stereo_rig.h"

namespace rvp::replay {

struct Options {
    std::string source;                    // scenario file or image directory
    std::vector<std::string> sets;         // MODEL.KEY=VALUE overrides
    std::vector<std::string> calibration;  // calibration files for a directory source
    std::string out_dir;                   // default out/<name>, with --set out/<name>--<hash>
    bool overlays = true;                  // one PNG per frame
    bool csv = false;                      // also the per-frame tables as CSV files (write_csv_tables)
};

struct Result {
    nlohmann::ordered_json report;  // written to out_dir/report.json (host section included)
    int failed_expectations = 0;
    std::string out_dir;
};

// The reference's calibration of a rendered world's rig (the same cameras the renderer uses).
stereo::StereoCalibration calibration_of(const world::StereoRig& rig);

// Throws rvp::InputError for bad input (the CLI maps them to exit code 2).
Result run(const Options& options, const config::Registry& registry);

// What the terminal shows after a replay: one line of per-frame counts (and errors against ground
// truth when the source has it), each expectation, and how many hold (or that none were asked for).
std::string summary(const Result& result);

// The CSV files --csv writes into `dir`, one row per item of the report's frames (corners,
// matches, points, dropped) and one per frame (frames.csv): the same values as report.json.
void write_csv_tables(const std::string& dir, const nlohmann::ordered_json& frames);

}  // namespace rvp::replay
