"""Clean-room PyTorch reference of the StyleGAN2 generator as GAIA runs it.

Written from ../../../shared/reference/stylegan2.md §1 (not from NVlabs code), NCHW, fp32, batch 1,
noise_mode 'const'. Parameter names are the EG3D/GGHead state_dict keys, so a state_dict of these
modules is laid out like a real checkpoint. Also: the two-branch generator (identity backbone,
expression branch as a full second StyleGAN or an AGORA-style fork), a safetensors writer/reader
(stylegan2.md §6) and random initialisation with non-zero biases and noise strengths.
"""
import json
import math
import struct

import numpy as np
import torch
import torch.nn.functional as F

SQRT2 = math.sqrt(2.0)


def normalize_2nd_moment(x, eps=1e-8):
    return x * (x.square().mean(dim=1, keepdim=True) + eps).rsqrt()


def bias_act(x, b, act, gain, clamp):
    """add bias → activation → ×gain → clamp (stylegan2.md §1.1)."""
    x = x + b.reshape([1, -1] + [1] * (x.ndim - 2))
    if act == 'lrelu':
        x = F.leaky_relu(x, 0.2)
    x = x * gain
    if clamp is not None:
        x = x.clamp(-clamp, clamp)
    return x


class FC(torch.nn.Module):
    def __init__(self, cin, cout, lr=1.0, act='linear', bias_init=0.0):
        super().__init__()
        self.weight = torch.nn.Parameter(torch.randn(cout, cin) / lr)
        self.bias = torch.nn.Parameter(torch.full([cout], float(bias_init)))
        self.wg, self.bg, self.act = lr / math.sqrt(cin), lr, act

    def forward(self, x):
        y = x.matmul((self.weight * self.wg).t())
        return bias_act(y, self.bias * self.bg, self.act, SQRT2 if self.act == 'lrelu' else 1.0, None)


class Mapping(torch.nn.Module):
    def __init__(self, z_dim, c_dim, w_dim, num_layers):
        super().__init__()
        self.z_dim, self.c_dim = z_dim, c_dim
        if c_dim > 0:
            self.embed = FC(c_dim, w_dim)
        cin = z_dim + (w_dim if c_dim > 0 else 0)
        for k in range(num_layers):
            setattr(self, f'fc{k}', FC(cin if k == 0 else w_dim, w_dim, lr=0.01, act='lrelu'))
        self.num_layers = num_layers
        self.register_buffer('w_avg', torch.zeros(w_dim))

    def forward(self, z, c, psi=1.0):
        x = normalize_2nd_moment(z)
        if self.c_dim > 0:
            x = torch.cat([x, normalize_2nd_moment(self.embed(c))], dim=1)
        for k in range(self.num_layers):
            x = getattr(self, f'fc{k}')(x)
        if psi != 1:
            x = self.w_avg.lerp(x, psi)
        return x


def resample_filter():
    f = torch.tensor([1.0, 3.0, 3.0, 1.0])
    f = f[:, None] * f[None, :]
    return f / f.sum()


def fir(x, pad):
    """Depthwise 2-D FIR with the [1,3,3,1] filter ×4 (up²), zero padding `pad` on each side."""
    c = x.shape[1]
    f = (resample_filter() * 4).to(x.dtype)
    x = F.pad(x, [pad, pad, pad, pad])
    return F.conv2d(x, f[None, None].repeat(c, 1, 1, 1), groups=c)


def upsample2d(x):
    """upfirdn2d up=2, padding [2,1,2,1], gain 4 (stylegan2.md §1.6)."""
    n, c, h, w = x.shape
    z = torch.zeros(n, c, 2 * h, 2 * w, dtype=x.dtype)
    z[:, :, ::2, ::2] = x
    z = F.pad(z, [2, 1, 2, 1])
    f = (resample_filter() * 4).to(x.dtype)
    return F.conv2d(z, f[None, None].repeat(c, 1, 1, 1), groups=c)


def modulated_weight(weight, styles, demodulate):
    w = weight * styles.reshape(1, -1, 1, 1)
    if demodulate:
        w = w * (w.square().sum(dim=[1, 2, 3]) + 1e-8).rsqrt().reshape(-1, 1, 1, 1)
    return w


def condition_input(cond, size):
    """AGORA's concatenated condition (flame-and-uv-gaussians.md §3): the map resized bilinearly
    (align_corners False, no antialias) to the layer's input size, divided by its std over C·H·W."""
    c = F.interpolate(cond, size=size, mode='bilinear', align_corners=False)
    return c / ((c - c.mean()).square().mean() + 1e-8).sqrt()


class SynthesisLayer(torch.nn.Module):
    def __init__(self, cin, cout, w_in, res, up, conv_clamp, condition_nc=0):
        super().__init__()
        self.affine = FC(w_in, cin + condition_nc, bias_init=1.0)
        self.weight = torch.nn.Parameter(torch.randn(cout, cin + condition_nc, 3, 3))
        self.bias = torch.nn.Parameter(torch.zeros(cout))
        self.noise_strength = torch.nn.Parameter(torch.zeros([]))
        self.register_buffer('noise_const', torch.randn(res, res))
        self.register_buffer('resample_filter', resample_filter())
        self.up, self.res, self.conv_clamp, self.condition_nc = up, res, conv_clamp, condition_nc
        self.trace = {}

    def forward(self, x, w, cond=None):
        if self.condition_nc > 0:
            x = torch.cat([x, condition_input(cond, x.shape[2:])], dim=1)
        s = self.affine(w)[0]
        wm = modulated_weight(self.weight, s, True)
        if self.up == 1:
            y = F.conv2d(x, wm, padding=1)
        else:
            # §1.5: stride-2 transposed conv, no padding, weight not flipped: y[o,2i+ky,2j+kx] += x[c,i,j]·W[o,c,ky,kx]
            y = F.conv_transpose2d(x, wm.transpose(0, 1), stride=2)
            self.trace['deconv'] = y
            y = fir(y, 1)[:, :, :2 * x.shape[2], :2 * x.shape[3]]
        self.trace['conv'] = y
        y = y + self.noise_const * self.noise_strength
        return bias_act(y, self.bias, 'lrelu', SQRT2, self.conv_clamp)


class ToRGB(torch.nn.Module):
    def __init__(self, cin, cout, w_in, conv_clamp):
        super().__init__()
        self.affine = FC(w_in, cin, bias_init=1.0)
        self.weight = torch.nn.Parameter(torch.randn(cout, cin, 1, 1))
        self.bias = torch.nn.Parameter(torch.zeros(cout))
        self.cin, self.conv_clamp = cin, conv_clamp

    def forward(self, x, w):
        s = self.affine(w)[0] / math.sqrt(self.cin)
        y = F.conv2d(x, modulated_weight(self.weight, s, False))
        return bias_act(y, self.bias, 'linear', 1.0, self.conv_clamp)


class Block(torch.nn.Module):
    def __init__(self, cin, cout, w_in, res, img_channels, conv_clamp, condition_nc=0):
        super().__init__()
        self.res = res
        if res == 4:
            self.const = torch.nn.Parameter(torch.randn(cout, 4, 4))
        else:
            self.conv0 = SynthesisLayer(cin, cout, w_in, res, 2, conv_clamp, condition_nc)
        self.conv1 = SynthesisLayer(cout, cout, w_in, res, 1, conv_clamp, condition_nc)
        self.torgb = ToRGB(cout, img_channels, w_in, conv_clamp)

    def forward(self, x, img, w, cond=None):
        x = self.const[None] if self.res == 4 else self.conv0(x, w, cond)
        x = self.conv1(x, w, cond)
        y = self.torgb(x, w)
        img = y if img is None else upsample2d(img) + y
        return x, img


def channels(res, channel_base, channel_max):
    return min(channel_base // res, channel_max)


class Synthesis(torch.nn.Module):
    """Blocks first_res..resolution (first_res 4: a whole network; larger: a fork tail)."""

    def __init__(self, w_in, resolution, img_channels, channel_base, channel_max, conv_clamp, first_res=4,
                 condition_nc=0):
        super().__init__()
        self.resolutions = [2 ** k for k in range(int(math.log2(first_res)), int(math.log2(resolution)) + 1)]
        for res in self.resolutions:
            cin = 0 if res == 4 else channels(res // 2, channel_base, channel_max)
            setattr(self, f'b{res}', Block(cin, channels(res, channel_base, channel_max), w_in, res, img_channels,
                                           conv_clamp, condition_nc))

    def forward(self, w, x=None, img=None, stop_res=None, cond=None):
        for res in self.resolutions:
            if stop_res is not None and res > stop_res:
                break
            x, img = getattr(self, f'b{res}')(x, img, w, cond)
        return x, img


class ZeroConv(torch.nn.Module):
    """1×1 conv with bias (zero-initialised in training, GAIA Sec. 3.5.2; random here for tests)."""

    def __init__(self, c):
        super().__init__()
        self.weight = torch.nn.Parameter(torch.zeros(c, c, 1, 1))
        self.bias = torch.nn.Parameter(torch.zeros(c))

    def forward(self, x):
        return F.conv2d(x, self.weight, self.bias)


class TwoBranchGenerator(torch.nn.Module):
    """GAIA's generator: identity branch M(z, [π, β]) → B_s, expression branch B_e(w_s, ψ)."""

    def __init__(self, cfg):
        super().__init__()
        self.cfg = cfg
        c_dim = cfg['camera_dim'] + cfg['beta_dim']
        self.mapping = Mapping(cfg['z_dim'], c_dim, cfg['w_dim'], cfg['map_layers'])
        self.synthesis = Synthesis(cfg['w_dim'], cfg['resolution'], cfg['img_channels'], cfg['channel_base'],
                                   cfg['channel_max'], cfg['conv_clamp'])
        self.zero_conv_position = torch.nn.Conv2d(3, 3, 1)
        mode = cfg['expression']
        cond = cfg['expr_dim'] + 5
        if mode == 'full':
            self.expression = torch.nn.Module()
            self.expression.mapping = Mapping(cfg['w_dim'], cond, cfg['w_dim'], cfg['map_layers'])
            self.expression.synthesis = Synthesis(cfg['w_dim'], cfg['resolution'], cfg['img_channels'],
                                                  cfg['channel_base'], cfg['channel_max'], cfg['conv_clamp'])
            self.expression.zero_conv = ZeroConv(cfg['img_channels'])
        elif mode == 'fork':
            self.expression = torch.nn.Module()
            self.expression.flame_mlp = torch.nn.Sequential(torch.nn.Linear(cond, cfg['w_dim']), torch.nn.LeakyReLU(0.2),
                                                            torch.nn.Linear(cfg['w_dim'], cfg['w_dim']))
            self.expression.synthesis = Synthesis(2 * cfg['w_dim'], cfg['resolution'], cfg['img_channels'],
                                                  cfg['channel_base'], cfg['channel_max'], cfg['conv_clamp'],
                                                  first_res=2 * cfg['fork_resolution'])
            self.expression.zero_conv = ZeroConv(cfg['img_channels'])

    def identity(self, z, c, psi):
        w = self.mapping(z, c, psi)
        _, img = self.synthesis(w)
        pos = self.zero_conv_position(img[:, 0:3])
        return w, torch.cat([pos, img[:, 3:]], dim=1)

    def expression_offsets(self, w, cond):
        mode = self.cfg['expression']
        if mode == 'full':
            we = self.expression.mapping(w, cond, 1.0)
            _, img = self.expression.synthesis(we)
        else:
            x, img = self.synthesis(w, stop_res=self.cfg['fork_resolution'])
            style = torch.cat([w, self.expression.flame_mlp(cond)], dim=1)
            _, img = self.expression.synthesis(style, x, img)
        return self.expression.zero_conv(img)


AGORA_STYLE_PADDING = 55  # AGORA pads the backbone's styles with 55 zeros (c2_dim = 50 + 3 + 2)


def agora_camera_label():
    """AGORA's 12-d label at the frontal pose: [R(global pose = 0) row-major | orthographic cam zeroed]."""
    return torch.cat([torch.eye(3).reshape(1, 9), torch.zeros(1, 3)], dim=1)


def uv_position_map(vertices, texel, tri, bary, t):
    """P(V): Σ_k bary_k·V[tri_k] at each bound texel, 0 elsewhere; [1, 3, T, T]."""
    p = torch.zeros(t * t, 3, dtype=vertices.dtype)
    p[texel] = sum(bary[:, k:k + 1] * vertices[tri[:, k]] for k in range(3))
    return p.reshape(t, t, 3).permute(2, 0, 1)[None]


def uv_displacement(v_template, shape_basis, beta, texel, tri, bary, t):
    """AGORA's identity condition: P(shaped, expression-free head) − P(template), in float32 as AGORA."""
    shaped = v_template + (beta @ shape_basis).reshape(-1, 3)
    return uv_position_map(shaped, texel, tri, bary, t) - uv_position_map(v_template, texel, tri, bary, t)


class AgoraGenerator(torch.nn.Module):
    """AGORA's DGGHEAD generator as flame-and-uv-gaussians.md §3 and its source describe it, under its
    state_dict names: backbone (mapping on the 12-d label, synthesis with the 3-channel UV
    displacement concatenated to every conv input, styles [w | 0₅₅]), deformation_generator
    (flame_mlp, blocks above the fork styled by [w | flame_mlp(ψ55)]), _zero_conv_position and
    _deformation_zero_conv_position (3→3 on the position channels), _deform_mask [1, 1, T, T]."""

    def __init__(self, cfg):
        super().__init__()
        self.cfg = cfg
        w, t, cc = cfg['w_dim'], cfg['resolution'], cfg['condition_nc']
        self.backbone = torch.nn.Module()
        self.backbone.mapping = Mapping(cfg['z_dim'], 12, w, cfg['map_layers'])
        self.backbone.synthesis = Synthesis(w + AGORA_STYLE_PADDING, t, 22, cfg['channel_base'], cfg['channel_max'],
                                            cfg['conv_clamp'], condition_nc=cc)
        self.deformation_generator = torch.nn.Module()
        cond = cfg['expr_dim'] + 5
        self.deformation_generator.flame_mlp = torch.nn.Sequential(torch.nn.Linear(cond, w), torch.nn.LeakyReLU(0.2),
                                                                   torch.nn.Linear(w, w))
        self.deformation_generator.synthesis = torch.nn.Module()
        res = [2 ** k for k in range(int(math.log2(cfg['fork_resolution'])) + 1, int(math.log2(t)) + 1)]
        self.deformation_generator.synthesis.blocks = torch.nn.ModuleList(
            [Block(channels(r // 2, cfg['channel_base'], cfg['channel_max']),
                   channels(r, cfg['channel_base'], cfg['channel_max']), 2 * w, r, 22, cfg['conv_clamp']) for r in res])
        self._zero_conv_position = torch.nn.Conv2d(3, 3, 1)
        self._deformation_zero_conv_position = torch.nn.Conv2d(3, 3, 1)
        self.register_buffer('_deform_mask', torch.zeros(1, 1, t, t))

    def identity(self, z, psi, displacement):
        """w_s and Ā (the backbone planes with _zero_conv_position on channels 0–2); also the fork features."""
        w = self.backbone.mapping(z, agora_camera_label(), psi)
        styles = torch.cat([w, torch.zeros(1, AGORA_STYLE_PADDING)], dim=1)
        x_fork, img_fork = self.backbone.synthesis(styles, stop_res=self.cfg['fork_resolution'], cond=displacement)
        _, img = self.backbone.synthesis(styles, cond=displacement)
        pos = self._zero_conv_position(img[:, 0:3])
        return w, torch.cat([pos, img[:, 3:]], dim=1), (x_fork, img_fork)

    def expression_offsets(self, w, cond, fork):
        """δA as AGORA composes it: deformation planes, colour residual zeroed, ×(mask ≥ 0.5) on every
        channel, then _deformation_zero_conv_position on channels 0–2 (so masked-out texels keep its bias)."""
        style = torch.cat([w, self.deformation_generator.flame_mlp(cond)], dim=1)
        x, img = fork
        for block in self.deformation_generator.synthesis.blocks:
            x, img = block(x, img, style)
        d = img.clone()
        d[:, 9:21] = 0
        d = d * self._deform_mask
        return torch.cat([self._deformation_zero_conv_position(d[:, 0:3]), d[:, 3:]], dim=1)


def randomize(module, seed):
    """Random non-degenerate weights: biases, noise strengths, w_avg, zero convs all non-zero."""
    g = torch.Generator().manual_seed(seed)
    with torch.no_grad():
        for name, p in module.named_parameters():
            if name.endswith('noise_strength'):
                p.copy_(0.3 + 0.4 * torch.rand([], generator=g))
            elif name.endswith('affine.bias'):
                p.copy_(1.0 + 0.2 * torch.randn(p.shape, generator=g))
            elif name.endswith('bias'):
                p.copy_(0.2 * torch.randn(p.shape, generator=g))
            elif 'zero_conv' in name or 'flame_mlp' in name:
                p.copy_(0.3 * torch.randn(p.shape, generator=g))
            else:
                p.copy_(torch.randn(p.shape, generator=g))
        for name, b in module.named_buffers():
            if name.endswith('w_avg'):
                b.copy_(0.5 * torch.randn(b.shape, generator=g))
            elif name.endswith('noise_const'):
                b.copy_(torch.randn(b.shape, generator=g))


DTYPES = {torch.float32: 'F32', torch.float16: 'F16', torch.bfloat16: 'BF16', torch.int64: 'I64'}


def save_safetensors(tensors, path, metadata=None):
    """The ~15-line writer of stylegan2.md §6 (sorted names, header padded to 8)."""
    hdr, blobs, off = {}, [], 0
    if metadata:
        hdr['__metadata__'] = {str(k): str(v) for k, v in metadata.items()}
    for k in sorted(tensors):
        t = tensors[k].detach().cpu().contiguous()
        b = t.view(torch.int16).numpy().tobytes() if t.dtype == torch.bfloat16 else t.numpy().tobytes()
        hdr[k] = {'dtype': DTYPES[t.dtype], 'shape': list(t.shape), 'data_offsets': [off, off + len(b)]}
        blobs.append(b)
        off += len(b)
    h = json.dumps(hdr, separators=(',', ':')).encode()
    h += b' ' * (-len(h) % 8)
    with open(path, 'wb') as f:
        f.write(struct.pack('<Q', len(h)))
        f.write(h)
        for b in blobs:
            f.write(b)


def load_safetensors(path):
    with open(path, 'rb') as f:
        data = f.read()
    (n,) = struct.unpack('<Q', data[:8])
    hdr = json.loads(data[8:8 + n])
    meta = hdr.pop('__metadata__', {})
    out = {}
    for k, v in hdr.items():
        assert v['dtype'] == 'F32', k
        b, e = v['data_offsets']
        out[k] = torch.from_numpy(np.frombuffer(data[8 + n + b:8 + n + e], dtype='<f4').copy()).reshape(v['shape'])
    return out, meta


def hwc(x):
    """[1, C, H, W] → [H, W, C], the runtime's layout."""
    return x[0].permute(1, 2, 0).contiguous()


def gaia_metadata(cfg):
    return {'gaia.format': 'gaia-neural-1', 'architecture': 'skip', 'img_resolution': cfg['resolution'],
            'img_channels': cfg['img_channels'], 'camera_dim': cfg['camera_dim'], 'beta_dim': cfg['beta_dim'],
            'conv_clamp': 'none' if cfg['conv_clamp'] is None else cfg['conv_clamp'], 'expression': cfg['expression'],
            'expression_fork_resolution': cfg.get('fork_resolution', 0), 'expression_expr_dim': cfg['expr_dim'],
            'noise_mode': 'const'}
