#!/usr/bin/python3
"""Measures where face-api's 68-point net puts the procedural head's landmarks and prints the
updated table of core/head/procedural/landmark_detector_offsets.h.

Renders frontal views of the given seeds (`gaia-tool render-set`, whose renders.json carries each
render's embedded landmarks, projected), finds face-api's landmarks on each (`gaia-tool fit-photo`,
the C++ nets), and takes the mean difference, in metres at the head's distance, in the head frame
(+x the subject's left, +y up), symmetrized over each landmark and its mirror partner. The printed
table is the current one plus that residual on the shifted landmarks (the header says which and
why); a second run shows the residual left.

  /usr/bin/python3 tools/measure_landmark_offsets.py --build build/release [--seeds 103-118]
"""
import argparse
import json
import pathlib
import re
import subprocess
import tempfile

import numpy as np

HEADER = pathlib.Path(__file__).resolve().parent.parent / "core/head/procedural/landmark_detector_offsets.h"
SHIFTED = [*range(17, 37), 39, 42, 45, *range(49, 54), *range(55, 60)]
MIRROR = ([*range(16, -1, -1)] + [*range(26, 16, -1)] + [27, 28, 29, 30] + [35, 34, 33, 32, 31] +
          [45, 44, 43, 42, 47, 46] + [39, 38, 37, 36, 41, 40] +
          [54, 53, 52, 51, 50, 49, 48, 59, 58, 57, 56, 55] + [64, 63, 62, 61, 60, 67, 66, 65])


def current_table():
    pairs = re.findall(r"\{([-+0-9.]+), ([-+0-9.]+)\}", HEADER.read_text().split("kDetectorOffset =")[1])
    assert len(pairs) == 68, f"{HEADER}: expected 68 offsets, found {len(pairs)}"
    return np.array([[float(x), float(y)] for x, y in pairs])


def measured_residual(build, seeds, work):
    tool = str(pathlib.Path(build) / "tools/gaia-tool")
    renders = [{"name": f"s{s}", "seed": s, "yaw": 0.0, "pitch": 0.0, "params": {}} for s in seeds]
    (work / "set.json").write_text(json.dumps(renders))
    subprocess.run([tool, "render-set", str(work / "set.json"), "--out", str(work / "out")], check=True,
                   stdout=subprocess.DEVNULL)
    offsets = []
    for r in json.loads((work / "out/renders.json").read_text())["renders"]:
        fit = work / "out" / f"{r['name']}.fit.json"
        subprocess.run([tool, "fit-photo", str(work / "out" / r["image"]), "--out", str(fit)], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        detected = np.array(json.loads(fit.read_text())["landmarks"])
        camera = r["camera"]
        metres_per_px = camera["world_to_camera"][11] / camera["fx"]  # the head's depth / focal length
        offsets.append((detected - np.array(r["landmarks_2d"])) * metres_per_px)
    image = np.mean(offsets, axis=0)
    head = np.stack([image[:, 0], -image[:, 1]], axis=1)  # the image's y runs down
    return 0.5 * (head + np.stack([-head[MIRROR, 0], head[MIRROR, 1]], axis=1))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default="build/release")
    parser.add_argument("--seeds", default="103-118", help="first-last")
    args = parser.parse_args()
    first, last = (int(s) for s in args.seeds.split("-"))
    with tempfile.TemporaryDirectory() as work:
        residual = measured_residual(args.build, range(first, last + 1), pathlib.Path(work))
    table = current_table()
    for i in SHIFTED:
        table[i] += residual[i]
    moved = np.linalg.norm(residual[SHIFTED], axis=1)
    print(f"// residual on the shifted landmarks: mean {1000 * moved.mean():.2f} mm, max {1000 * moved.max():.2f} mm")
    rows = [f"{{{x:+.4f}, {y:+.4f}}}" if i in SHIFTED else "{0, 0}" for i, (x, y) in enumerate(table)]
    print(",\n".join("    " + ", ".join(rows[i:i + 4]) for i in range(0, 68, 4)))


if __name__ == "__main__":
    main()
