#include "vp/cli/new_firmware.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <vector>

#include "core/input_error.h"
#include "core/output_file.h"
#include "vp/cli/commands.h"

#ifndef RVP_DEFAULT_SDK_PREFIX
#define RVP_DEFAULT_SDK_PREFIX ""
#endif
#ifndef RVP_DEFAULT_SOURCE_DIR
#define RVP_DEFAULT_SOURCE_DIR ""
#endif

namespace rvp::cli {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxNameLength = 64;
// Names a build tool already means something by (make and CMake targets).
const std::vector<std::string> kReservedNames = {"all",    "clean",   "install", "test", "help", "package",
                                                 "common", "drivers", "cross",   "sdk",  "main"};

void check_name(const std::string& name) {
    const auto bad = [&](const std::string& why) {
        return InputError("new-firmware '" + name + "': " + why +
                          " (allowed: a C identifier, letters, digits and '_', not starting with a digit, at most " +
                          std::to_string(kMaxNameLength) + " characters)");
    };
    if (name.empty()) throw bad("empty name");
    if (name.size() > kMaxNameLength) throw bad("too long");
    if (name[0] >= '0' && name[0] <= '9') throw bad("starts with a digit");
    for (const char c : name)
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'))
            throw bad(std::string("character '") + c + "' is not allowed");
    for (const std::string& reserved : kReservedNames)
        if (name == reserved) throw bad("'" + name + "' is a name the build already uses");
}

// Every placeholder @NAME@ in `text` replaced.
std::string fill(std::string text, const std::string& name) {
    for (std::size_t at = text.find("@NAME@"); at != std::string::npos; at = text.find("@NAME@", at + name.size()))
        text.replace(at, 6, name);
    return text;
}

// The robot-vp build (or install) folder a skeleton builds against: $ROBOT_VP, else this binary's build.
std::string sdk_prefix() {
    if (const char* dir = std::getenv("ROBOT_VP")) return dir;
    return RVP_DEFAULT_SDK_PREFIX;
}

// The source tree an in-tree program goes to: $ROBOT_VP_SOURCE_DIR, else the one robot-vp was built from.
fs::path source_tree() {
    if (const char* dir = std::getenv("ROBOT_VP_SOURCE_DIR")) return dir;
    return RVP_DEFAULT_SOURCE_DIR;
}

const char* kMain = R"(/* @NAME@: a robot-vp firmware program (made by robot-vp new-firmware). It prints over the
 * console UART, waits on the CLINT timer, records a phase marker and exits with code 0, which its
 * scenario expects. Drivers: firmware/README.md; registers: rvp_<device>_regs.h. */
#include <stdint.h>
#include <stdio.h>

#include "simctl.h"
#include "timer.h"

int main(void) {
    printf("@NAME@: hello\n");
    const uint64_t start = rvp_timer_now();
    rvp_timer_delay_us(100);
    rvp_simctl_mark(1); /* the VP records (phase 1, simulated time) */
    printf("@NAME@: waited %lu mtime ticks\n", (unsigned long)(rvp_timer_now() - start));
    printf("@NAME@: done\n");
    return 0; /* the exit code; the scenario expects it (run.exit_code) */
}
)";

const char* kCMakeOutOfTree = R"(# @NAME@: built with the robot-vp firmware SDK's CMake package:
#   cmake -S . -B build && cmake --build build      -> build/@NAME@.elf
# ROBOT_VP is the robot-vp build folder (or install prefix) holding share/robot-vp/firmware.
cmake_minimum_required(VERSION 3.25)
set(ROBOT_VP "@ROBOT_VP@" CACHE PATH "robot-vp build folder or install prefix")
if(NOT CMAKE_TOOLCHAIN_FILE)
  set(CMAKE_TOOLCHAIN_FILE ${ROBOT_VP}/share/robot-vp/firmware/toolchain-rv32.cmake)
endif()
project(@NAME@ C ASM)
find_package(RobotVpFirmware REQUIRED HINTS ${ROBOT_VP})
robot_vp_firmware(@NAME@ SOURCES main.c)
)";

const char* kMakefile = R"(# @NAME@ with plain make and the robot-vp firmware SDK:  make  -> build/@NAME@.elf
ROBOT_VP ?= @ROBOT_VP@
PROGRAM := @NAME@
SOURCES := main.c
include $(ROBOT_VP)/share/robot-vp/firmware/firmware.mk
)";

// The scenario both skeletons write after their own header comment.
const char* kScenarioBody = R"(name: @NAME@
description: the @NAME@ firmware prints, waits 100 us and exits with code 0
seed: 1
firmware: @NAME@
time_limit: 50ms
expect:
  - metric: uart.tx_text
    contains: "@NAME@: done"
  - metric: run.exit_code
    equals: 0
)";

const char* kScenarioOutOfTree = R"(# @NAME@ on the VP: robot-vp run @NAME@.yaml (after building it: make, or cmake).
# `firmware: @NAME@` is found as @NAME@.elf or build/@NAME@.elf next to this file.
)";

const char* kCMakeInTree =
    R"(# @NAME@ in the robot-vp tree: firmware/cross/CMakeLists.txt adds this folder because it has a
# main.c. More sources: rvp_add_program(@NAME@ SOURCES ${firmware_root}/@NAME@/other.c); -Og for
# debugging: OPT -Og.
rvp_add_program(@NAME@)
)";

const char* kScenarioInTree = R"(# @NAME@ on the VP: ninja -C build firmware, then robot-vp run scenarios/@NAME@.yaml.
)";

struct File {
    fs::path path;
    std::string text;
};

void write_all(const std::vector<File>& files) {
    for (const File& f : files) {
        std::error_code ec;
        if (fs::exists(fs::symlink_status(f.path, ec)))
            throw InputError("new-firmware: " + f.path.string() +
                             " exists; not overwritten (choose another NAME or --dir)");
    }
    for (const File& f : files) {
        if (const std::string problem = output_directory_problem(f.path.parent_path().string()); !problem.empty())
            throw OutputError("new-firmware: " + problem);
        write_output_file(f.path.string(), f.text, "skeleton file");
    }
}

std::string replace_prefix(std::string text) {
    const std::string prefix = sdk_prefix();
    for (std::size_t at = text.find("@ROBOT_VP@"); at != std::string::npos;
         at = text.find("@ROBOT_VP@", at + prefix.size()))
        text.replace(at, 10, prefix);
    return text;
}

}  // namespace

CLI::App* add_new_firmware_command(CLI::App& app, NewFirmwareOptions& options) {
    auto* cmd = app.add_subcommand(
        "new-firmware",
        "Write a skeleton firmware program (main.c, its build, a scenario that runs it and expects its exit code)");
    cmd->add_option("name", options.name, "Program name: a C identifier (letters, digits, '_'), at most 64 characters")
        ->required();
    cmd->add_option("--dir", options.dir,
                    "Out of the tree: write main.c, CMakeLists.txt, Makefile and NAME.yaml into DIR (made if missing). "
                    "Without it: firmware/NAME and scenarios/NAME.yaml of the source tree ($ROBOT_VP_SOURCE_DIR, "
                    "else the tree robot-vp was built from). The build files use $ROBOT_VP, else this build folder");
    cmd->footer(
        "Exit codes:\n  0  files written\n  2  bad NAME, an existing file (never overwritten), or no source tree\n");
    return cmd;
}

int new_firmware(const NewFirmwareOptions& options) {
    try {
        check_name(options.name);
        std::vector<File> files;
        if (!options.dir.empty()) {
            const fs::path dir(options.dir);
            files = {
                {dir / "main.c", fill(kMain, options.name)},
                {dir / "CMakeLists.txt", replace_prefix(fill(kCMakeOutOfTree, options.name))},
                {dir / "Makefile", replace_prefix(fill(kMakefile, options.name))},
                {dir / (options.name + ".yaml"), fill(std::string(kScenarioOutOfTree) + kScenarioBody, options.name)}};
        } else {
            const fs::path tree = source_tree();
            std::error_code ec;
            if (tree.empty() || !fs::is_regular_file(tree / "firmware" / "cross" / "CMakeLists.txt", ec))
                throw InputError("new-firmware: no robot-vp source tree at '" + tree.string() +
                                 "' (set ROBOT_VP_SOURCE_DIR, or give --dir DIR for a program outside the tree)");
            const fs::path program = tree / "firmware" / options.name;
            if (fs::exists(program, ec))
                throw InputError("new-firmware: " + program.string() +
                                 " exists; not overwritten (choose another NAME)");
            files = {{program / "main.c", fill(kMain, options.name)},
                     {program / "CMakeLists.txt", fill(kCMakeInTree, options.name)},
                     {tree / "scenarios" / (options.name + ".yaml"),
                      fill(std::string(kScenarioInTree) + kScenarioBody, options.name)}};
        }
        write_all(files);
        for (const File& f : files) std::printf("wrote %s\n", f.path.string().c_str());
        if (!options.dir.empty())
            std::printf(
                "next: cd %s && make (or: cmake -S . -B build && cmake --build build), then robot-vp run %s.yaml\n",
                options.dir.c_str(), options.name.c_str());
        else
            std::printf(
                "next: ninja -C <build> firmware (the build finds firmware/%s), then robot-vp run "
                "scenarios/%s.yaml\n",
                options.name.c_str(), options.name.c_str());
        return Pass;
    } catch (const InputError& e) {
        std::fprintf(stderr, "robot-vp: error: %s\n", e.what());
        return BadInput;
    } catch (const OutputError& e) {
        std::fprintf(stderr, "robot-vp: error: %s\n", e.what());
        return SimulationError;
    }
}

}  // namespace rvp::cli
