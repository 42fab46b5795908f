"""Clean-room torch reference of AGORA's per-Gaussian composition (DGGHEAD
_apply_gaussian_attribute_activation, flame-and-uv-gaussians.md §3), written from its formulas and
DGGHEAD-158's constants: a, d are [N, 22] raw channels of the main and deformation maps sampled
at the Gaussians (pos 3 | log-scale 3 | axis-angle 3 | SH 12 | opacity 1).
"""
import math

import torch
import torch.nn.functional as F

C0 = 0.28209479177387814
POSITION_RANGE, DEFORM_POSITION_SCALE = 0.25, 0.1
MAX_SCALE, SCALE_OFFSET = -3.0, -3.5          # center_scale_activation: max − softplus(−(x + off) + max)
ROTATION_CAP = math.pi                        # tanh(x)·π before axis_angle_to_quaternion
OVERSHOOT = 0.001                             # opacity and colour mip functions


def axis_angle_to_quaternion(r):
    """(w, x, y, z) = (cos θ/2, r·sin(θ/2)/θ), θ = ‖r‖, sin(θ/2)/θ ≈ ½ − θ²/48 below 1e-6."""
    theta = r.norm(dim=-1, keepdim=True)
    small = theta < 1e-6
    k = torch.where(small, 0.5 - theta * theta / 48, torch.sin(0.5 * theta) / torch.where(small, 1.0, theta))
    return torch.cat([torch.cos(0.5 * theta), r * k], dim=-1)


def hamilton(p, q):
    """p ⊗ q for (w, x, y, z); AGORA's quat_mult(q1, q2) is hamilton(q2, q1), normalised."""
    pw, px, py, pz = p.unbind(-1)
    qw, qx, qy, qz = q.unbind(-1)
    return torch.stack([pw * qw - px * qx - py * qy - pz * qz, pw * qx + px * qw + py * qz - pz * qy,
                        pw * qy - px * qz + py * qw + pz * qx, pw * qz + px * qy - py * qx + pz * qw], dim=-1)


def compose(a, d):
    a, d = a.double(), d.double()
    log_scale = lambda x: MAX_SCALE - F.softplus(-(x + SCALE_OFFSET) + MAX_SCALE)
    offset = POSITION_RANGE * torch.tanh(a[:, 0:3]) + DEFORM_POSITION_SCALE * POSITION_RANGE * torch.tanh(d[:, 0:3])
    scale = torch.exp(log_scale(a[:, 3:6]) + log_scale(d[:, 3:6]))   # 3DGS scaling activation exp
    q_main = axis_angle_to_quaternion(ROTATION_CAP * torch.tanh(a[:, 6:9]))
    q_deform = axis_angle_to_quaternion(ROTATION_CAP * torch.tanh(d[:, 6:9]))
    q = hamilton(q_main, q_deform)                                    # = AGORA quat_mult(q_deform, q_main)
    q = q / q.norm(dim=-1, keepdim=True)
    opacity = torch.sigmoid(a[:, 21] + d[:, 21]) * (1 + 2 * OVERSHOOT) - OVERSHOOT
    sh = (torch.tanh(a[:, 9:21]) * (1 + 2 * OVERSHOOT) - OVERSHOOT) * (0.5 / C0)
    return {'offset': offset, 'scale': scale, 'rotation': q, 'opacity': opacity.clamp(0, 1), 'sh': sh}
