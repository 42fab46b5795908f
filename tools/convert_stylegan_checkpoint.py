#!/usr/bin/python3
"""Converts a GGHead/EG3D-style StyleGAN2 generator state_dict (or GAIA's two-branch layout) to
GAIA's neural weight file (safetensors, docs/neural.md).

  /usr/bin/python3 tools/convert_stylegan_checkpoint.py IN.pt OUT.safetensors
      [--layout gghead|two-branch] [--expression none|full|fork] [--fork-resolution 64]
      [--camera-dim 25] [--beta-dim 0] [--conv-clamp none|256] [--scale-init 5]
      [--gghead-quaternion-permutation 1]
  /usr/bin/python3 tools/convert_stylegan_checkpoint.py G.pt OUT.safetensors --layout agora
      [--facial-mask flame_facial_uv_mask.npy]

IN.pt is a torch.save()d state_dict (a dict of tensors). From a GGHead run folder, export it once
in GGHead's own environment (its pickles hold whole nn.Modules):
    G = pickle.load(open('checkpoint.pkl', 'rb'))['G_ema']; torch.save(G.state_dict(), 'G.pt')

What it does:
  * finds the backbone by its keys: the prefix P with P+'mapping.fc0.weight' and
    P+'synthesis.b4.const' (EG3D nests them under 'backbone.', GGHead under its own module
    names); renames P+'mapping.*' → 'mapping.*', P+'synthesis.*' → 'synthesis.*' and any
    '*zero_conv_position.{weight,bias}' → 'zero_conv_position.*';
  * two-branch: 'expression.*' is copied as is (GAIA's layout, tests/reference/stylegan2_reference.py);
  * carries GGHead's buffers '*_uv_grid', '*_flame_vertices', '*_uv_position_map' under
    'gghead.<name>' (the runtime lifts from its own rig and ignores them; kept for provenance);
  * casts every tensor to float32; writes metadata (resolution, channels, conv_clamp, ...).
--layout agora reads AGORA's DGGHEAD state_dict (ramazan793/AGORA dyn_gghead_model.py):
  backbone.mapping.* → mapping.*, backbone.synthesis.* → synthesis.*,
  _zero_conv_position.* → zero_conv_position.*,
  deformation_generator.flame_mlp.{0,2}.* → expression.flame_mlp.*,
  deformation_generator.synthesis.blocks.{i}.* → expression.synthesis.b{F·2^(i+1)}.* (F: fork),
  _deformation_zero_conv_position.* → expression.zero_conv_position.*,
  the facial mask → expression.facial_mask [T, T] (0/1): --facial-mask FILE.npy (any square size,
  resized bilinearly to T and thresholded at 0.5 as AGORA does) or else the state_dict's
  _deform_mask buffer; and writes AGORA's metadata (camera_label agora_frontal, c 12,
  identity_condition uv_displacement with the channel count and style padding read from the
  shapes, expression fork / agora_masked, composition agora, scale_init 3.5, axis-angle cap π,
  no quaternion permutation).
Every other key is listed on stderr as dropped. Verified by tests/generator/neural (TwoBranchMatchesTorch,
ConvertedStateDictMatchesTorch, AgoraMatchesTorch): state_dicts of the clean-room reference under
a foreign prefix, with fp16 tensors and GGHead-style extra buffers, and under AGORA's key names,
convert and run to ≤1e-4 of torch. Not verified: real GGHead/EG3D/AGORA checkpoints (none were
available); GGHead's key prefixes are found by search, AGORA's are read from its source.
"""
import argparse
import json
import math
import re
import struct
import sys

import numpy as np
import torch
import torch.nn.functional as F

GGHEAD_BUFFERS = ('_uv_grid', '_flame_vertices', '_uv_position_map')


def save_safetensors(tensors, path, metadata):
    hdr, blobs, off = {'__metadata__': {str(k): str(v) for k, v in metadata.items()}}, [], 0
    for k in sorted(tensors):
        b = tensors[k].detach().cpu().to(torch.float32).contiguous().numpy().tobytes()
        hdr[k] = {'dtype': 'F32', 'shape': list(tensors[k].shape), 'data_offsets': [off, off + len(b)]}
        blobs.append(b)
        off += len(b)
    h = json.dumps(hdr, separators=(',', ':')).encode()
    h += b' ' * (-len(h) % 8)
    with open(path, 'wb') as f:
        f.write(struct.pack('<Q', len(h)))
        f.write(h)
        for b in blobs:
            f.write(b)


def find_prefix(sd):
    for k in sd:
        if k.endswith('mapping.fc0.weight'):
            p = k[:-len('mapping.fc0.weight')]
            if p + 'synthesis.b4.const' in sd and not p.startswith('expression.'):
                return p
    raise SystemExit('no backbone: expected keys <prefix>mapping.fc0.weight and <prefix>synthesis.b4.const')


def convert(sd, a):
    prefix = find_prefix(sd)
    out, used = {}, set()
    for k, v in sd.items():
        if not torch.is_tensor(v):
            continue
        name = None
        if k.startswith(prefix + 'mapping.') or k.startswith(prefix + 'synthesis.'):
            name = k[len(prefix):]
        elif re.search(r'(^|\.)zero_conv_position\.(weight|bias)$', k) and not k.startswith('expression.'):
            name = 'zero_conv_position.' + k.rsplit('.', 1)[1]
        elif k.startswith('expression.') and a.layout == 'two-branch':
            name = k
        elif any(k.endswith(b) for b in GGHEAD_BUFFERS):
            name = 'gghead.' + k.rsplit('.', 1)[-1]
        if name is not None:
            out[name] = v
            used.add(k)
    for k in sorted(set(sd) - used):
        print(f'dropped: {k}', file=sys.stderr)
    blocks = sorted(int(m.group(1)) for k in out for m in [re.match(r'synthesis\.b(\d+)\.conv1\.weight$', k)] if m)
    resolution = blocks[-1]
    channels = out[f'synthesis.b{resolution}.torgb.weight'].shape[0]
    if channels == 23:
        raise SystemExit('23-channel (quaternion) models are not supported by the runtime (22: axis-angle)')
    c_dim = out['mapping.embed.weight'].shape[1] if 'mapping.embed.weight' in out else 0
    if c_dim != a.camera_dim + a.beta_dim:
        raise SystemExit(f'mapping.embed takes c_dim {c_dim}, --camera-dim + --beta-dim is {a.camera_dim + a.beta_dim}')
    meta = {'gaia.format': 'gaia-neural-1', 'architecture': 'skip', 'noise_mode': 'const',
            'img_resolution': resolution, 'img_channels': channels, 'camera_dim': a.camera_dim, 'beta_dim': a.beta_dim,
            'conv_clamp': a.conv_clamp, 'expression': a.expression, 'expression_fork_resolution': a.fork_resolution,
            'expression_expr_dim': a.expr_dim, 'activation.scale_init': a.scale_init,
            'activation.gghead_quaternion_permutation': a.gghead_quaternion_permutation,
            'source': f'convert_stylegan_checkpoint.py layout={a.layout} prefix={prefix!r}'}
    return out, meta


def facial_mask(sd, a, t):
    """AGORA's _deform_mask: the weight map resized to T (bilinear, no antialias), ≥ 0.5."""
    if a.facial_mask:
        m = torch.from_numpy(np.load(a.facial_mask)).to(torch.float64)
        if m.ndim != 2 or m.shape[0] != m.shape[1]:
            raise SystemExit(f'--facial-mask: expected a square 2-D array, got shape {tuple(m.shape)}')
        m = F.interpolate(m[None, None], size=t, mode='bilinear', antialias=False)[0, 0]
        return (m >= 0.5).to(torch.float32)
    if '_deform_mask' not in sd:
        raise SystemExit('no facial mask: the state_dict has no _deform_mask; pass --facial-mask FILE.npy')
    m = sd['_deform_mask'].to(torch.float32).reshape(sd['_deform_mask'].shape[-2:])
    if tuple(m.shape) != (t, t):
        raise SystemExit(f'_deform_mask is {tuple(m.shape)}, the backbone writes {t}x{t}')
    return m


def convert_agora(sd, a):
    out, used = {}, set()
    blocks = sorted({int(m.group(1)) for k in sd for m in [re.match(r'deformation_generator\.synthesis\.blocks\.(\d+)\.', k)] if m})
    if blocks != list(range(len(blocks))) or not blocks:
        raise SystemExit('no deformation_generator.synthesis.blocks.{0..n-1}: not an AGORA DGGHEAD state_dict')
    res = sorted(int(m.group(1)) for k in sd for m in [re.match(r'backbone\.synthesis\.b(\d+)\.conv1\.weight$', k)] if m)
    if not res:
        raise SystemExit('no backbone.synthesis.b{R}.conv1.weight: not an AGORA DGGHEAD state_dict')
    t = res[-1]
    fork = t >> len(blocks)
    renames = [(r'^backbone\.(mapping|synthesis)\.', r'\1.'),
               (r'^_zero_conv_position\.(weight|bias)$', r'zero_conv_position.\1'),
               (r'^deformation_generator\.flame_mlp\.', 'expression.flame_mlp.'),
               (r'^deformation_generator\.synthesis\.blocks\.(\d+)\.',
                lambda m: f'expression.synthesis.b{fork << (int(m.group(1)) + 1)}.'),
               (r'^_deformation_zero_conv_position\.(weight|bias)$', r'expression.zero_conv_position.\1')]
    for k, v in sd.items():
        if not torch.is_tensor(v):
            continue
        for pattern, repl in renames:
            if re.search(pattern, k):
                out[re.sub(pattern, repl, k)] = v
                used.add(k)
                break
    out['expression.facial_mask'] = facial_mask(sd, a, t)
    if '_deform_mask' in sd:
        used.add('_deform_mask')
    for k in sorted(set(sd) - used):
        print(f'dropped: {k}', file=sys.stderr)
    w_dim = out['mapping.w_avg'].shape[0]
    c_dim = out['mapping.embed.weight'].shape[1]
    if c_dim != 12:
        raise SystemExit(f'mapping.embed takes c_dim {c_dim}; AGORA conditions on 12 (rotation 9 + orthographic cam 3)')
    condition = out['synthesis.b4.conv1.weight'].shape[1] - out['synthesis.b4.const'].shape[0]
    padding = out['synthesis.b4.conv1.affine.weight'].shape[1] - w_dim
    channels = out[f'synthesis.b{t}.torgb.weight'].shape[0]
    meta = {'gaia.format': 'gaia-neural-1', 'architecture': 'skip', 'noise_mode': 'const', 'img_resolution': t,
            'img_channels': channels, 'camera_dim': 12, 'camera_label': 'agora_frontal', 'beta_dim': 0,
            'conv_clamp': a.conv_clamp, 'identity_condition': 'uv_displacement', 'condition_channels': condition,
            'identity_style_padding': padding, 'expression': 'fork', 'expression_fork_resolution': fork,
            'expression_expr_dim': out['expression.flame_mlp.0.weight'].shape[1] - 5,
            'expression_output': 'agora_masked', 'composition': 'agora', 'activation.scale_init': 3.5,
            'activation.rotation_range': math.pi,
            'activation.gghead_quaternion_permutation': 0, 'source': 'convert_stylegan_checkpoint.py layout=agora'}
    return out, meta


def main():
    p = argparse.ArgumentParser()
    p.add_argument('input')
    p.add_argument('output')
    p.add_argument('--layout', choices=['gghead', 'two-branch', 'agora'], default='gghead')
    p.add_argument('--facial-mask', help='agora: the facial UV mask .npy (else the _deform_mask buffer)')
    p.add_argument('--expression', choices=['none', 'full', 'fork'], default='none')
    p.add_argument('--fork-resolution', type=int, default=64)
    p.add_argument('--expr-dim', type=int, default=50)
    p.add_argument('--camera-dim', type=int, default=25)
    p.add_argument('--beta-dim', type=int, default=0)
    p.add_argument('--conv-clamp', default='none')
    p.add_argument('--scale-init', type=float, default=5.0)
    p.add_argument('--gghead-quaternion-permutation', type=int, choices=[0, 1], default=1)
    a = p.parse_args()
    if a.layout == 'gghead' and a.expression != 'none':
        raise SystemExit('--layout gghead has no expression branch; use --layout two-branch')
    sd = torch.load(a.input, map_location='cpu')
    if not isinstance(sd, dict):
        raise SystemExit('input must be a state_dict (dict of tensors); see the docstring for exporting one')
    out, meta = convert_agora(sd, a) if a.layout == 'agora' else convert(sd, a)
    save_safetensors(out, a.output, meta)
    print(f'wrote {a.output}: {len(out)} tensors, T={meta["img_resolution"]}, {meta["img_channels"]} channels')


if __name__ == '__main__':
    main()
