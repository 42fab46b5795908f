#!/usr/bin/python3
"""Runs the GAUSSIANS_Q decoder of docs/clients.md (the python block after the
`<!-- gaussians-q-decoder -->` marker) on a static part and one frame, and writes the decoded
positions, rotations, scales, opacities and SH as float32, in that order, and the sequence.

  run_clients_snippet.py docs/clients.md STATIC FRAME OUT.f32
"""

import sys

import numpy as np

doc = open(sys.argv[1], encoding="utf-8").read()
code = doc.split("<!-- gaussians-q-decoder -->", 1)[1].split("```python", 1)[1].split("```", 1)[0]
namespace = {}
exec(code, namespace)
static = namespace["read_gaussians_q_static"](open(sys.argv[2], "rb").read())
cloud = namespace["decode_gaussians_q"](static, open(sys.argv[3], "rb").read())
np.concatenate([np.asarray(cloud[k], np.float32).ravel()
                for k in ("positions", "rotations", "scales", "opacities", "sh")]).astype("<f4").tofile(sys.argv[4])
print("sequence", cloud["sequence"])
