#!/usr/bin/python3
"""Independent reference for core/avatar/activation: GGHead's attribute activations
(flame-and-uv-gaussians.md §2.5), written with torch as GGHead applies them.

  gaussian_activation_reference.py RAW.npy OUT.npz

RAW is [N, 22] in the layout of attribute_maps.h. OUT holds offset [N,3], scale [N,3],
quat [N,4] (w,x,y,z, normalized), quat_gghead [N,4] (GGHead's (z,w,x,y) permutation, normalized),
opacity [N] (unclamped mip-sigmoid) and color [N,12].
"""

import math
import sys

import numpy as np
import torch
import torch.nn.functional as F


def main():
    torch.set_num_threads(2)
    a = torch.from_numpy(np.load(sys.argv[1]).astype(np.float64))
    offset = 0.25 * torch.tanh(a[:, 0:3])
    max_scale, scale_offset = -3.0, -5.0
    scale = torch.exp(max_scale - F.softplus(-(a[:, 3:6] + scale_offset) + max_scale))
    r = 2 * math.pi * torch.tanh(a[:, 6:9])
    theta = r.norm(dim=1, keepdim=True)
    sinc = torch.where(theta < 1e-6, 0.5 - theta**2 / 48, torch.sin(theta / 2) / theta.clamp_min(1e-30))
    q = torch.cat([torch.cos(theta / 2), r * sinc], dim=1)
    q_gghead = torch.cat([q[:, 3:4], q[:, 0:3]], dim=1)
    color = (torch.tanh(a[:, 9:21]) * 1.002 - 0.001) * (0.5 / 0.28209479177387814)
    opacity = torch.sigmoid(a[:, 21]) * 1.002 - 0.001
    np.savez(sys.argv[2], offset=offset.numpy(), scale=scale.numpy(), quat=F.normalize(q, dim=1).numpy(),
             quat_gghead=F.normalize(q_gghead, dim=1).numpy(), opacity=opacity.numpy(), color=color.numpy())


if __name__ == "__main__":
    main()
