#!/usr/bin/env python3
"""The firmware SDK end to end, under CTest (registered by firmware/CMakeLists.txt).

out of tree: `robot-vp new-firmware NAME --dir D` twice, one built with the CMake package
             (find_package(RobotVpFirmware)), one with the Makefile include (firmware.mk), both a
             real cross compile; each scenario run by robot-vp must pass (exit 0, the firmware's
             exit code 0). The two builds of the same program must give the same loadable bytes.
in tree:     new-firmware into a copy of the tree's firmware sources; the cross project, configured
             as firmware/CMakeLists.txt does (with the programs found by the same glob), must list
             and build the new program.
input:       bad names, an existing file and a missing firmware give exit 2 with the reasons.
"""
import argparse
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile

TIMEOUT_S = 300


def fail(message, output=""):
    print("FAIL: " + message, file=sys.stderr)
    if output:
        print(output, file=sys.stderr)
    sys.exit(1)


def run(command, cwd=None, env=None, expect=0):
    done = subprocess.run(command, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=TIMEOUT_S)
    if expect is not None and done.returncode != expect:
        fail(f"{' '.join(command)} exited with {done.returncode}, expected {expect}", done.stdout)
    return done.stdout


def text_section(args, elf):
    """The loadable bytes of an ELF (no debug info, which names the build folders)."""
    out = elf + ".bin"
    run([args.objcopy, "-O", "binary", elf, out])
    with open(out, "rb") as f:
        return f.read()


def run_scenario(args, folder, name):
    out = os.path.join(folder, "out")
    log = run([args.robot_vp, "run", os.path.join(folder, name + ".yaml"), "--out", out], cwd=folder)
    with open(os.path.join(out, "report.json")) as f:
        report = json.load(f)
    verdict = report.get("verdict")
    verdict = verdict.get("result", verdict) if isinstance(verdict, dict) else verdict
    if report["metrics"]["run"]["exit_code"] != 0 or f"{name}: done" not in log:
        fail(f"{name}: the firmware did not run to its exit code 0", log)
    return verdict


def out_of_tree(args, work):
    elves = {}
    for tool in ("cmake", "make"):
        name = "sdk_demo"  # the same program in both folders: both builds must give the same code
        folder = os.path.join(work, tool)
        run([args.robot_vp, "new-firmware", name, "--dir", folder])
        if tool == "cmake":
            run([args.cmake, "-S", folder, "-B", os.path.join(folder, "build"), "-G", "Ninja"])
            run([args.cmake, "--build", os.path.join(folder, "build")])
        else:
            run([args.make, "-C", folder])
        elf = os.path.join(folder, "build", name + ".elf")
        if not os.path.isfile(elf) or not os.path.isfile(os.path.join(folder, "build", name + ".map")):
            fail(f"{tool} did not make {elf} and its map")
        verdict = run_scenario(args, folder, name)
        elves[tool] = text_section(args, elf)
        print(f"{tool}: {name}.elf built ({len(text_section(args, elf))} loadable bytes), scenario verdict {verdict}")
    # Same sources, flags, runtime and drivers: the same loadable bytes.
    if elves["cmake"] != elves["make"]:
        fail(f"the CMake and the make build differ ({len(elves['cmake'])} vs {len(elves['make'])} loadable bytes)")


def in_tree(args, work):
    tree = os.path.join(work, "tree")
    # What the cross project and the header generator read: firmware/, cmake/, the platform's tables.
    shutil.copytree(os.path.join(args.source, "firmware"), os.path.join(tree, "firmware"),
                    ignore=shutil.ignore_patterns("build*"))
    shutil.copytree(os.path.join(args.source, "cmake"), os.path.join(tree, "cmake"))
    os.makedirs(os.path.join(tree, "vp"))
    shutil.copy(os.path.join(args.source, "vp", "address_map.def"), os.path.join(tree, "vp"))
    env = dict(os.environ, ROBOT_VP_SOURCE_DIR=tree)
    run([args.robot_vp, "new-firmware", "sdk_tree_demo"], env=env)
    for path in ("firmware/sdk_tree_demo/main.c", "firmware/sdk_tree_demo/CMakeLists.txt", "scenarios/sdk_tree_demo.yaml"):
        if not os.path.isfile(os.path.join(tree, path)):
            fail(f"in-tree new-firmware did not write {path}")
    again = run([args.robot_vp, "new-firmware", "sdk_tree_demo"], env=env, expect=2)
    if "exists; not overwritten" not in again:
        fail("a second in-tree new-firmware of the same name was not refused", again)
    generated = os.path.join(work, "generated")
    tables = sorted(glob.glob(os.path.join(args.source, "models", "*", "*_regs.def")))
    run([args.cmake, f"-DOUT={generated}", f"-DMAP={os.path.join(tree, 'vp', 'address_map.def')}",
         "-DREGS=" + ";".join(tables), "-P", os.path.join(tree, "cmake", "gen_firmware_headers.cmake")])
    # The program list as firmware/CMakeLists.txt makes it: every firmware/<name>/main.c, sorted.
    programs = sorted(os.path.basename(os.path.dirname(p)) for p in glob.glob(os.path.join(tree, "firmware", "*", "main.c")))
    if "sdk_tree_demo" not in programs:
        fail(f"the glob does not find the new program: {programs}")
    build = os.path.join(work, "cross")
    bin_dir = os.path.join(work, "bin")
    run([args.cmake, "-S", os.path.join(tree, "firmware", "cross"), "-B", build, "-G", "Ninja",
         f"-DCMAKE_TOOLCHAIN_FILE={os.path.join(tree, 'firmware', 'toolchain-rv32.cmake')}",
         f"-DRVP_GENERATED_DIR={generated}", f"-DRVP_FIRMWARE_DIR={bin_dir}", "-DRVP_CLINT_HZ=10000000",
         "-DRVP_WERROR=ON", "-DRVP_EXPECTED_PROGRAMS=" + ";".join(programs)])
    run([args.cmake, "--build", build, "--target", "sdk_tree_demo"])
    if not os.path.isfile(os.path.join(bin_dir, "sdk_tree_demo.elf")):
        fail("the cross project did not build sdk_tree_demo.elf")
    print(f"in tree: {len(programs)} programs configured, sdk_tree_demo.elf built")


def bad_input(args, work):
    for name, why in (("9lives", "starts with a digit"), ("my-prog", "character '-'"), ("all", "the build already uses"),
                      ("x" * 65, "too long")):
        out = run([args.robot_vp, "new-firmware", name, "--dir", os.path.join(work, "bad")], expect=2)
        if why not in out or "allowed:" not in out:
            fail(f"new-firmware {name!r}: message lacks {why!r}", out)
    if os.path.exists(os.path.join(work, "bad")):
        fail("a refused name still wrote files")
    out = run([args.robot_vp, "new-firmware", "sdk_demo", "--dir", os.path.join(work, "cmake")], expect=2)
    if "exists; not overwritten" not in out:
        fail("new-firmware over an existing skeleton was not refused", out)
    # A scenario naming a program that is nowhere: the message lists the search order.
    folder = os.path.join(work, "missing")
    os.makedirs(folder)
    scenario = os.path.join(folder, "s.yaml")
    with open(scenario, "w") as f:
        f.write("name: s\nfirmware: no_such_program\ntime_limit: 1ms\n")
    out = run([args.robot_vp, "check", scenario], expect=2)
    for place in (os.path.join(folder, "no_such_program.elf"), os.path.join(folder, "build", "no_such_program.elf")):
        if place not in out:
            fail(f"the not-found message does not name {place}", out)
    print("bad input: refused with reasons")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    for name in ("robot-vp", "cmake", "make", "objcopy", "source"):
        parser.add_argument("--" + name, required=True)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="rvp-sdk-") as work:
        out_of_tree(args, work)
        in_tree(args, work)
        bad_input(args, work)
    print("PASS")


if __name__ == "__main__":
    main()
