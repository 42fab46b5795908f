#!/usr/bin/python3
"""Runs the GAUSSIANS_Q decoder of docs/clients.md (the python block after the
`<!-- gaussians-q-decoder -->` marker), or with `rig` the RIG animator after `<!-- rig-animator -->`
(which uses the decoder's helpers), on a static part and one frame, and writes the decoded
positions, rotations, scales, opacities and SH as float32, in that order, and the sequence.

  run_clients_snippet.py docs/clients.md [rig] STATIC FRAME OUT.f32
"""

import sys

import numpy as np

doc = open(sys.argv[1], encoding="utf-8").read()
rig = sys.argv[2] == "rig"
static_path, frame_path, out_path = sys.argv[3:6] if rig else sys.argv[2:5]


def block(marker):
    return doc.split(marker, 1)[1].split("```python", 1)[1].split("```", 1)[0]


namespace = {}
exec(block("<!-- gaussians-q-decoder -->"), namespace)
if rig:
    exec(block("<!-- rig-animator -->"), namespace)
    static = namespace["read_rig_static"](open(static_path, "rb").read())
    cloud = namespace["animate_rig"](static, open(frame_path, "rb").read())
else:
    static = namespace["read_gaussians_q_static"](open(static_path, "rb").read())
    cloud = namespace["decode_gaussians_q"](static, open(frame_path, "rb").read())
np.concatenate([np.asarray(cloud[k], np.float32).ravel()
                for k in ("positions", "rotations", "scales", "opacities", "sh")]).astype("<f4").tofile(out_path)
print("sequence", cloud["sequence"])
