// `robot-vp new-firmware NAME [--dir DIR]`: a skeleton firmware program that builds and passes.
//   --dir DIR: out of the tree, in DIR: main.c, CMakeLists.txt (find_package(RobotVpFirmware)),
//              Makefile (firmware.mk), NAME.yaml (runs build/NAME.elf, expects its exit code 0).
//   no --dir:  in the robot-vp source tree: firmware/NAME/main.c and CMakeLists.txt (picked up by
//              the build's firmware/*/main.c glob) and scenarios/NAME.yaml.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace rvp::cli {

struct NewFirmwareOptions {
    std::string name;
    std::string dir;  // empty: in the source tree
};

CLI::App* add_new_firmware_command(CLI::App& app, NewFirmwareOptions& options);
// Writes the files and prints what to do next; exit 0, or 2 for a bad name or an existing file.
int new_firmware(const NewFirmwareOptions& options);

}  // namespace rvp::cli
