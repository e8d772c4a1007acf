#!/usr/bin/env python3
"""Checks that two robot-vp reports of the same SLAM scenario hold the same estimates.

  compare_estimates.py A/report.json B/report.json [--same-frames-prefix MIN]

--same-frames-prefix: for runs whose keyframe schedule may part (a faster SoC is idle earlier, so
it may take a later keyframe from an earlier camera frame): compare the keyframes up to the first
one taken from a different camera frame, which must come after at least MIN keyframes; the final
map is not compared.

The RTL cores and their TLM models compute bit for bit alike (tests/ekf_engine, tests/harris), so
every keyframe's pose, every landmark and every association outcome must be equal; only times may
differ. Exits 1 naming the first difference.
"""
import json
import sys


def estimates(path):
    with open(path) as f:
        slam = json.load(f)["metrics"]["slam"]
    frames = [(k["camera_frame"], k["pose"], k["matches"], k["observations"], k["ekf_outcomes"], k["landmarks"])
              for k in slam["timeline"]]
    landmarks = [(m["landmark"], m["xyz_mm"], m["first_keyframe"], m["updates"]) for m in slam["map"]]
    return slam["keyframes"], frames, landmarks


def compare_prefix(a, b, minimum):
    for i, (x, y) in enumerate(zip(a[1], b[1])):
        if x[0] != y[0]:
            if i < minimum:
                sys.exit(f"keyframe {i} comes from camera frame {x[0]} vs {y[0]}: before {minimum} keyframes")
            print(f"same estimates over the first {i} keyframes (keyframe {i}: camera frame {x[0]} vs {y[0]})")
            return
        if x != y:
            sys.exit(f"keyframe {i} differs:\n  {x}\n  {y}")
    n = min(len(a[1]), len(b[1]))
    if n < minimum:
        sys.exit(f"only {n} keyframes in common, fewer than {minimum}")
    print(f"same estimates over all {n} common keyframes")


def main():
    if len(sys.argv) == 5 and sys.argv[3] == "--same-frames-prefix":
        compare_prefix(estimates(sys.argv[1]), estimates(sys.argv[2]), int(sys.argv[4]))
        return
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    a, b = estimates(sys.argv[1]), estimates(sys.argv[2])
    if a[0] != b[0]:
        sys.exit(f"keyframes differ: {a[0]} vs {b[0]}")
    for what, xs, ys in (("keyframe", a[1], b[1]), ("landmark", a[2], b[2])):
        if len(xs) != len(ys):
            sys.exit(f"{what} counts differ: {len(xs)} vs {len(ys)}")
        for i, (x, y) in enumerate(zip(xs, ys)):
            if x != y:
                sys.exit(f"{what} {i} differs:\n  {x}\n  {y}")
    print(f"same estimates: {a[0]} keyframes, {len(a[2])} landmarks")


if __name__ == "__main__":
    main()
