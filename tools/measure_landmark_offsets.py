#!/usr/bin/python3
"""Measures where face-api's 68-point net puts the procedural head's landmarks and prints the
updated tables of core/head/procedural/landmark_detector_offsets.h.

Renders frontal and turned views of the given seeds (`gaia-tool render-set`, whose renders.json
carries each render's embedded landmarks, 3D and projected, and its camera), finds face-api's
landmarks on each (`gaia-tool fit-photo`, the C++ nets) and compares:
- kDetectorOffset: on the frontal views, the mean difference, in metres at the head's distance, in
  the head frame (+x the subject's left, +y up);
- kDetectorDepth: on the turned views (yaw ±12° with pitch ∓10°, ±25°, pitch 12°), the depth
  change along the head's +z whose projection best follows the detected point (least squares over
  the renders; frontal views do not see it).
Both are symmetrized over each landmark and its mirror partner. The printed tables are the current
ones plus that residual on the shifted landmarks (the header says which and why); a second run
shows the residual left.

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
DEEPENED = SHIFTED  # the same points: the lid margins, mouth corners and inner lips stay on the skin
TURNED = [(12, -10), (-12, 10), (25, 0), (-25, 0), (0, 12)]  # yaw, pitch in degrees
MIRROR = ([*range(16, -1, -1)] + [*range(26, 16, -1)] + [27, 28, 29, 30] + [35, 34, 33, 32, 31] +
          [45, 44, 43, 42, 47, 46] + [39, 38, 37, 36, 41, 40] +
          [54, 53, 52, 51, 50, 49, 48, 59, 58, 57, 56, 55] + [64, 63, 62, 61, 60, 67, 66, 65])


def current_tables():
    text = HEADER.read_text()
    pairs = re.findall(r"\{([-+0-9.]+), ([-+0-9.]+)\}", text.split("kDetectorOffset =")[1].split("}};")[0])
    assert len(pairs) == 68, f"{HEADER}: expected 68 offsets, found {len(pairs)}"
    depths = re.findall(r"[-+0-9.]+", text.split("kDetectorDepth =")[1].split("}};")[0])
    assert len(depths) == 68, f"{HEADER}: expected 68 depths, found {len(depths)}"
    return np.array([[float(x), float(y)] for x, y in pairs]), np.array([float(d) for d in depths])


def detected_renders(build, seeds, views, work):
    """(renders.json entries, face-api's 68 points on each) for every seed in every view."""
    work.mkdir(parents=True)
    tool = str(pathlib.Path(build) / "tools/gaia-tool")
    renders = [{"name": f"s{s}_y{y}_p{p}", "seed": s, "yaw": np.radians(y), "pitch": np.radians(p), "params": {}}
               for s in seeds for y, p in views]
    (work / "set.json").write_text(json.dumps(renders))
    subprocess.run([tool, "render-set", str(work / "set.json"), "--out", str(work / "out")], check=True,
                   stdout=subprocess.DEVNULL)
    out = []
    for r in json.loads((work / "out/renders.json").read_text())["renders"]:
        fit = work / "out" / f"{r['name']}.fit.json"
        done = subprocess.run([tool, "fit-photo", str(work / "out" / r["image"]), "--out", str(fit)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        if done.returncode == 0:  # a face the detector misses in a turned view is left out
            out.append((r, np.array(json.loads(fit.read_text())["landmarks"])))
    return out


def project(render, points):
    camera = render["camera"]
    m = np.array(camera["world_to_camera"]).reshape(4, 4) @ np.array(render["head_to_world"]).reshape(4, 4)
    c = (m @ np.c_[points, np.ones(len(points))].T).T
    return np.c_[camera["fx"] * c[:, 0] / c[:, 2] + camera["cx"], camera["fy"] * c[:, 1] / c[:, 2] + camera["cy"]]


def frontal_residual(detected):
    offsets = []
    for r, points in detected:
        camera = r["camera"]
        metres_per_px = camera["world_to_camera"][11] / camera["fx"]  # the head's depth / focal length
        offsets.append((points - np.array(r["landmarks_2d"])) * metres_per_px)
    image = np.mean(offsets, axis=0)
    head = np.stack([image[:, 0], -image[:, 1]], axis=1)  # the image's y runs down
    return 0.5 * (head + np.stack([-head[MIRROR, 0], head[MIRROR, 1]], axis=1))


def depth_residual(detected):
    num, den = np.zeros(68), np.zeros(68)
    for r, points in detected:
        landmarks = np.array(r["landmarks"])
        at = project(r, landmarks)
        dz = 1e-3
        along_z = (project(r, landmarks + [0, 0, dz]) - at) / dz  # pixels per metre of depth
        num += (along_z * (points - at)).sum(axis=1)
        den += (along_z * along_z).sum(axis=1)
    depth = num / den
    return 0.5 * (depth + depth[MIRROR])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default="build/release")
    parser.add_argument("--seeds", default="103-118", help="first-last")
    args = parser.parse_args()
    first, last = (int(s) for s in args.seeds.split("-"))
    seeds = range(first, last + 1)
    with tempfile.TemporaryDirectory() as work:
        residual = frontal_residual(detected_renders(args.build, seeds, [(0, 0)], pathlib.Path(work) / "frontal"))
        deeper = depth_residual(detected_renders(args.build, seeds, TURNED, pathlib.Path(work) / "turned"))
    table, depth = current_tables()
    table[SHIFTED] += residual[SHIFTED]
    depth[DEEPENED] += deeper[DEEPENED]
    moved = np.linalg.norm(residual[SHIFTED], axis=1)
    print(f"// residual on the shifted landmarks: mean {1000 * moved.mean():.2f} mm, max {1000 * moved.max():.2f} mm")
    rows = [f"{{{x:+.4f}, {y:+.4f}}}" if i in SHIFTED else "{0, 0}" for i, (x, y) in enumerate(table)]
    print(",\n".join("    " + ", ".join(rows[i:i + 4]) for i in range(0, 68, 4)))
    moved = np.abs(deeper[DEEPENED])
    print(f"// depth residual: mean {1000 * moved.mean():.2f} mm, max {1000 * moved.max():.2f} mm")
    rows = [f"{d:+.4f}" if i in DEEPENED else "0" for i, d in enumerate(depth)]
    print(",\n".join("    " + ", ".join(rows[i:i + 8]) for i in range(0, 68, 8)))


if __name__ == "__main__":
    main()
