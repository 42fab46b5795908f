"""Writes golden data for tests/generator/neural (run by the gtest under /usr/bin/python3).

  stylegan2_golden.py layers --out DIR    full-channel layer checks: mapping (8 layers, c 25),
                                          conv1 512→512 @16², conv0 512→512 8→16, conv0 128→64
                                          32→64, torgb 512→23, upsample2d
  stylegan2_golden.py e2e --out DIR       two-branch generators at T=32, reduced channels, one
                                          per expression mode (none, full, fork), written in
                                          GAIA's weight format, with inputs and outputs
  stylegan2_golden.py convert --out DIR   torch.save()d state_dicts in checkpoint style (foreign
                                          prefix, fp16 tensors, extra buffers) for the converter
  stylegan2_golden.py agora --out DIR     AGORA's DGGHEAD generator at T=32, reduced channels, as a
                                          state_dict under AGORA's key names (+ a facial-mask .npy),
                                          with a synthetic UV binding and shape basis for the
                                          displacement condition; plus full-channel conditioned
                                          conv layers (512+3 → 512) and AGORA's per-Gaussian
                                          composition on random raw values

Each case writes <name>.safetensors (weights + metadata) and <name>.io.safetensors (inputs and
expected outputs, activations HWC).
"""
import argparse
import os

import numpy as np
import torch
import torch.nn.functional as F

import agora_composition_reference as agora_composition
import stylegan2_reference as ref


def layers(out):
    torch.manual_seed(1)
    weights, io = {}, {}
    m = ref.Mapping(512, 25, 512, 8)
    ref.randomize(m, 11)
    z, c = torch.randn(1, 512), torch.randn(1, 25)
    with torch.no_grad():
        w = m(z, c, 0.7)
    weights.update({f'mapping.{k}': v for k, v in m.state_dict().items()})
    io.update({'mapping.z': z[0], 'mapping.c': c[0], 'mapping.w': w[0]})
    cases = [('conv1_512', 512, 512, 16, 1, None), ('conv0_512', 512, 512, 16, 2, None),
             ('conv0_128', 128, 64, 64, 2, None), ('conv1_clamp', 64, 64, 32, 1, 0.5)]
    for index, (name, cin, cout, res, up, clamp) in enumerate(cases):
        layer = ref.SynthesisLayer(cin, cout, 512, res, up, clamp)
        ref.randomize(layer, 20 + index)
        x = torch.randn(1, cin, res // up, res // up)
        ws = torch.randn(1, 512)
        with torch.no_grad():
            y = layer(x, ws)
        weights.update({f'{name}.{k}': v for k, v in layer.state_dict().items()})
        io.update({f'{name}.w': ws[0], f'{name}.x': ref.hwc(x), f'{name}.y': ref.hwc(y),
                   f'{name}.conv': ref.hwc(layer.trace['conv'])})
        if up == 2:
            io[f'{name}.deconv'] = ref.hwc(layer.trace['deconv'])
    rgb = ref.ToRGB(512, 23, 512, None)
    ref.randomize(rgb, 5)
    x, ws = torch.randn(1, 512, 8, 8), torch.randn(1, 512)
    with torch.no_grad():
        y = rgb(x, ws)
    weights.update({f'torgb.{k}': v for k, v in rgb.state_dict().items()})
    io.update({'torgb.w': ws[0], 'torgb.x': ref.hwc(x), 'torgb.y': ref.hwc(y)})
    img = torch.randn(1, 23, 8, 8)
    io.update({'upsample.x': ref.hwc(img), 'upsample.y': ref.hwc(ref.upsample2d(img))})
    ref.save_safetensors(weights, os.path.join(out, 'layers.safetensors'))
    ref.save_safetensors(io, os.path.join(out, 'layers.io.safetensors'))


E2E = {
    'none': dict(expression='none'),
    'full': dict(expression='full'),
    'fork': dict(expression='fork', fork_resolution=8, conv_clamp=2.0),
}


def e2e_config(mode):
    cfg = dict(z_dim=64, w_dim=64, map_layers=2, resolution=32, img_channels=22, channel_base=256, channel_max=32,
               camera_dim=25, beta_dim=10, expr_dim=50, conv_clamp=None)
    cfg.update(E2E[mode])
    return cfg


def run_case(g, cfg):
    """Inputs and expected outputs of one two-branch generator."""
    gen = torch.Generator().manual_seed(7)
    z = torch.randn(1, cfg['z_dim'], generator=gen)
    camera = torch.randn(1, 25, generator=gen)
    beta = torch.randn(1, cfg['beta_dim'], generator=gen)
    psi = 0.7
    io = {'z': z[0], 'camera': camera[0], 'beta': beta[0], 'psi': torch.tensor([psi])}
    with torch.no_grad():
        w, maps = g.identity(z, torch.cat([camera, beta], dim=1), psi)
        io.update({'w': w[0], 'maps': ref.hwc(maps)})
        if cfg['expression'] != 'none':
            cond = torch.randn(1, cfg['expr_dim'] + 5, generator=gen)
            io.update({'cond': cond[0], 'delta': ref.hwc(g.expression_offsets(w, cond))})
    return io


def e2e(out):
    for mode in E2E:
        cfg = e2e_config(mode)
        g = ref.TwoBranchGenerator(cfg)
        ref.randomize(g, 100 + len(mode))
        ref.save_safetensors(g.state_dict(), os.path.join(out, f'e2e_{mode}.safetensors'), ref.gaia_metadata(cfg))
        ref.save_safetensors(run_case(g, cfg), os.path.join(out, f'e2e_{mode}.io.safetensors'))


def convert(out):
    """State_dicts as a checkpoint would hold them, for tools/convert_stylegan_checkpoint.py: the
    backbone under a foreign prefix, fp16 conv1 weights, GGHead-style buffers and an unrelated key."""
    for mode in ('none', 'fork'):
        cfg = e2e_config(mode)
        g = ref.TwoBranchGenerator(cfg)
        ref.randomize(g, 300 + len(mode))
        with torch.no_grad():
            for name, p in g.named_parameters():
                if name.endswith('conv1.weight'):
                    p.copy_(p.half().float())
        sd = {}
        for k, v in g.state_dict().items():
            if k.startswith('mapping.') or k.startswith('synthesis.'):
                k = '_backbone.' + k
            elif k.startswith('zero_conv_position.'):
                k = 'model.' + k
            sd[k] = v.half() if k.endswith('conv1.weight') else v
        sd['_uv_grid'] = torch.rand(1, 100, 1, 2)
        sd['_flame_vertices'] = torch.rand(1, 100, 3)
        sd['discriminator_ema.step'] = torch.zeros(1)
        torch.save(sd, os.path.join(out, f'convert_{mode}.pt'))
        ref.save_safetensors(run_case(g, cfg), os.path.join(out, f'convert_{mode}.io.safetensors'))


def agora_layers(weights, io):
    """Conditioned conv layers at full channels: the displacement map at 32², resized to 8² / 16²."""
    cond = 0.01 * torch.randn(1, 3, 32, 32)
    io['cond_layers.map'] = ref.hwc(cond)
    for index, (name, res, up) in enumerate([('conv0_cond', 16, 2), ('conv1_cond', 16, 1)]):
        layer = ref.SynthesisLayer(512, 512, 512 + ref.AGORA_STYLE_PADDING, res, up, None, condition_nc=3)
        ref.randomize(layer, 40 + index)
        x = torch.randn(1, 512, res // up, res // up)
        ws = torch.cat([torch.randn(1, 512), torch.zeros(1, ref.AGORA_STYLE_PADDING)], dim=1)
        with torch.no_grad():
            y = layer(x, ws, cond)
        weights.update({f'{name}.{k}': v for k, v in layer.state_dict().items()})
        io.update({f'{name}.w': ws[0], f'{name}.x': ref.hwc(x), f'{name}.y': ref.hwc(y),
                   f'{name}.cond': ref.hwc(ref.condition_input(cond, (res // up, res // up)))})


def agora_config():
    return dict(z_dim=64, w_dim=64, map_layers=2, resolution=32, channel_base=256, channel_max=32, conv_clamp=None,
                expr_dim=50, fork_resolution=8, condition_nc=3)


def agora(out):
    weights, io = {}, {}
    torch.manual_seed(3)
    agora_layers(weights, io)
    ref.save_safetensors(weights, os.path.join(out, 'agora_layers.safetensors'))
    ref.save_safetensors(io, os.path.join(out, 'agora_layers.io.safetensors'))

    cfg = agora_config()
    t = cfg['resolution']
    g = ref.AgoraGenerator(cfg)
    ref.randomize(g, 500)
    gen = torch.Generator().manual_seed(9)
    # The facial mask as a user supplies it: a weight map at 2T, resized to T and thresholded (≥ 0.5).
    mask_weights = torch.rand(1, 1, 2 * t, 2 * t, generator=gen, dtype=torch.float64)
    np.save(os.path.join(out, 'agora_mask.npy'), mask_weights[0, 0].numpy())
    with torch.no_grad():
        g._deform_mask.copy_((F.interpolate(mask_weights, size=t, mode='bilinear', antialias=False) >= 0.5).float())
    # A synthetic UV binding (texel → triangle, barycentrics) and head: V vertices, 6 shape components.
    n_vertices, n_shape = 40, 6
    texel = torch.randperm(t * t, generator=gen)[: (t * t * 3) // 5].sort().values
    tri = torch.randint(0, n_vertices, (len(texel), 3), generator=gen)
    bary = torch.rand(len(texel), 3, generator=gen)
    bary = bary / bary.sum(dim=1, keepdim=True)
    v_template = 0.1 * torch.randn(n_vertices, 3, generator=gen)
    shape_basis = 0.01 * torch.randn(n_shape, n_vertices * 3, generator=gen)
    beta = torch.randn(1, n_shape, generator=gen)
    displacement = ref.uv_displacement(v_template, shape_basis, beta, texel, tri, bary, t)
    z = torch.randn(1, cfg['z_dim'], generator=gen)
    cond = torch.randn(1, cfg['expr_dim'] + 5, generator=gen)
    psi = 0.7
    with torch.no_grad():
        w, maps, fork = g.identity(z, psi, displacement)
        delta = g.expression_offsets(w, cond, fork)
    sd = dict(g.state_dict())
    sd['_uv_grid'] = torch.rand(1, 100, 1, 2)           # AGORA buffers the runtime does not read
    sd['_template_uv_positions_map'] = torch.rand(1, 3, t, t)
    sd['flame_lbs_model.v_template'] = torch.rand(n_vertices, 3)
    torch.save(sd, os.path.join(out, 'agora.pt'))
    io = {'z': z[0], 'psi': torch.tensor([psi]), 'beta': beta[0], 'texel': texel.float(), 'tri': tri.float(),
          'bary': bary, 'v_template': v_template, 'shape_basis': shape_basis, 'displacement': ref.hwc(displacement),
          'w': w[0], 'maps': ref.hwc(maps), 'cond': cond[0], 'delta': ref.hwc(delta),
          'mask': g._deform_mask[0, 0]}
    ref.save_safetensors(io, os.path.join(out, 'agora.io.safetensors'))

    # The per-Gaussian composition on raw values spanning the activations' ranges.
    a = 2.0 * torch.randn(1000, 22, generator=gen)
    d = 2.0 * torch.randn(1000, 22, generator=gen)
    d[:10] = 0.0                                          # untouched by the branch (outside the mask)
    expected = agora_composition.compose(a, d)
    io = {'a': a, 'd': d}
    io.update({k: v.float() for k, v in expected.items()})
    ref.save_safetensors(io, os.path.join(out, 'agora_composition.io.safetensors'))


if __name__ == '__main__':
    torch.set_num_threads(int(os.environ.get('OMP_NUM_THREADS', '2')))
    p = argparse.ArgumentParser()
    p.add_argument('what', choices=['layers', 'e2e', 'convert', 'agora'])
    p.add_argument('--out', required=True)
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    {'layers': layers, 'e2e': e2e, 'convert': convert, 'agora': agora}[a.what](a.out)
