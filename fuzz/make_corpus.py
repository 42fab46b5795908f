#!/usr/bin/python3
"""Writes the seed corpus of the fuzz targets (fuzz/corpus/TARGET/*): small valid inputs of
each format, so libFuzzer starts from the parsers' accepting paths. Standard library only
(npy/npz are written by hand); requests are encoded with protoc --encode.

  fuzz/make_corpus.py   (from the repository root; the output is committed)
"""

import base64
import ctypes
import io
import json
import math
import pathlib
import struct
import subprocess
import zipfile
import zlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
CORPUS = ROOT / "fuzz" / "corpus"


def npy(shape, values, descr="<f4"):
    header = "{'descr': '%s', 'fortran_order': False, 'shape': (%s), }" % (
        descr, f"{shape[0]}," if len(shape) == 1 else ", ".join(map(str, shape)))
    header += " " * (63 - (10 + len(header)) % 64) + "\n"
    fmt = {"<f4": "f", "<f8": "d", "<i4": "i", "<i8": "q"}[descr]
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode() + struct.pack(
        "<%d%s" % (len(values), fmt), *values)


def npz(members, compression=zipfile.ZIP_STORED):
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", compression) as z:
        for name, data in members.items():
            z.writestr(zipfile.ZipInfo(name + ".npy", date_time=(2024, 1, 1, 0, 0, 0)), data, compression)
    return out.getvalue()


def track_npz(frames, compression=zipfile.ZIP_STORED):
    return npz({
        "expr": npy((frames, 2), [0.1 * i for i in range(frames * 2)]),
        "jaw_pose": npy((frames, 3), [0.05 * (i % 3 == 0) for i in range(frames * 3)]),
        "eyelids": npy((frames, 2), [0.0] * (frames * 2)),
        "shape": npy((3,), [0.5, -0.25, 0.0]),
    }, compression)


def ply(n, binary):
    names = ["x", "y", "z", "f_dc_0", "f_dc_1", "f_dc_2", "opacity", "scale_0", "scale_1", "scale_2",
             "rot_0", "rot_1", "rot_2", "rot_3"]
    rows = [[0.01 * i, 0.02, 0.03, 0.5, 0.1, -0.2, 1.5, -4.0, -4.5, -5.0, 1.0, 0.0, 0.0, 0.0] for i in range(n)]
    kind = "binary_little_endian" if binary else "ascii"
    head = f"ply\nformat {kind} 1.0\nelement vertex {n}\n" + "".join(f"property float {p}\n" for p in names)
    head += "end_header\n"
    if binary:
        return head.encode() + b"".join(struct.pack("<14f", *r) for r in rows)
    return (head + "".join(" ".join(f"{v:g}" for v in r) + "\n" for r in rows)).encode()


def splat(n):
    return b"".join(struct.pack("<3f3f4B4B", 0.01 * i, 0.0, 0.1, 0.01, 0.01, 0.02, 200, 120, 90, 255,
                                255, 128, 128, 128) for i in range(n))


def safetensors(tensors, metadata=None):
    """tensors: name → (dtype, shape, raw bytes), laid out in order."""
    import json
    header, data = {}, b""
    for name, (dtype, shape, raw) in tensors.items():
        header[name] = {"dtype": dtype, "shape": list(shape), "data_offsets": [len(data), len(data) + len(raw)]}
        data += raw
    if metadata:
        header["__metadata__"] = metadata
    text = json.dumps(header, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 8)
    return struct.pack("<Q", len(text)) + text + data


def zstd(data):
    lib = ctypes.CDLL("libzstd.so.1")
    lib.ZSTD_compressBound.restype = ctypes.c_size_t
    lib.ZSTD_compress.restype = ctypes.c_size_t
    out = ctypes.create_string_buffer(lib.ZSTD_compressBound(ctypes.c_size_t(len(data))))
    n = lib.ZSTD_compress(out, ctypes.c_size_t(len(out)), data, ctypes.c_size_t(len(data)), 1)
    return out.raw[:n]


def gaussians_static(n, d, dtype):  # GAIAGS01, docs/gaussian-buffers.md
    fmt = "f" if dtype == 1 else "e"
    return (b"GAIAGS01" + struct.pack("<5I", 1, dtype, n, 1, len(d)) +
            struct.pack("<%d%s" % (n * 16, fmt), *([0.01] * 3 * n + [0.5] * n + [0.1] * 12 * n)) +
            struct.pack("<%dI" % len(d), *d))


def gaussians_dynamic(n, d, dtype):  # GAIAGD01 version 2
    fmt = "f" if dtype == 1 else "e"
    values = [0.1] * 3 * n + [1, 0, 0, 0] * n + [0.02] * 3 * d + [0.7] * d + [0.2] * 12 * n
    return b"GAIAGD01" + struct.pack("<4IQ", 2, dtype, n, d, 5) + struct.pack("<%d%s" % (len(values), fmt), *values)


def gaussians_q_static(n, d, resolution, texel):  # GAIAQS01 version 3
    return (b"GAIAQS01" + struct.pack("<5I", 3, n, 1, len(d), resolution) +
            struct.pack("<%df" % (n * 20), *([1, 0, 0, 0] * n + [0.01] * 3 * n + [0.5] * n + [0.1] * 12 * n)) +
            struct.pack("<%dI" % len(d), *d) + struct.pack("<%dI" % n, *texel))


def gaussians_q_frame(n, d):  # GAIAQD01 version 3: escaped residual planes, 8-bit channel changes
    # Channels 0, 3 and 4 coded (a step), the rest the identity's; two position residuals escaped.
    steps = [0.01, 0, 0, 0.002, 0.004] + [0] * 11
    planes = (bytes([255, 255] + list(range(2, 3 * n))) + bytes(i % 4 for i in range(n)) +
              bytes(5 * i % 255 for i in range(3 * n)) + bytes(7 * i % 256 for i in range(3 * d)))
    body = planes + struct.pack("<2H", 3, 700)
    return (b"GAIAQD01" + struct.pack("<3IQ", 3, n, d, 9) + struct.pack("<6f", -0.1, -0.1, -0.1, 0.1, 0.1, 0.1) +
            struct.pack("<16f", *steps) + bytes([127, 0, 0, 100, 200] + [0] * 11) + struct.pack("<I", len(body)) +
            zstd(body))


def rig_frame(n, d, e, body_channels):  # GAIARD01 version 1 (docs/gaussian-buffers.md, "RIG")
    # The parameters, then channels `body_channels` coded (a step) over the D dynamic Gaussians.
    params = [0.1 * (i + 1) for i in range(e)] + [0.2, 0.1] + [0.05, -0.1, 0.02] * 2 + [0.1, 0, 0] + [0] * 6 + [0.01] * 3
    steps = [0.01 if k in body_channels else 0 for k in range(23)]
    body = bytes((3 * i + 1) % 256 for i in range(len(body_channels) * d))
    return (b"GAIARD01" + struct.pack("<4IQ", 1, n, d, e, 4) + struct.pack("<%df" % len(params), *params) +
            struct.pack("<23f", *steps) + bytes([100] * 23) + struct.pack("<I", len(body)) + (zstd(body) if body else b""))


def rig_static():  # GAIARS01 version 1: one triangle, N = 4 Gaussians on a 4 × 4 grid, D = 2, E = 2
    n, d, t, v, e = 4, [1, 3], 4, 3, 2
    header = (b"GAIARS01" + struct.pack("<8I", 1, n, len(d), t, v, e, 1, 1) + struct.pack("<2I", 16, 16) +
              struct.pack("<4d", 20, 20, 8, 8) + struct.pack("<16d", 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 1) +
              struct.pack("<3f", 1, 1, 1))
    floats = ([0, 0, 0, 0.1, 0, 0, 0, 0.1, 0] + [0.01] * e * 3 * v + [0] * 36 * 3 * v + [1 / 3] * 5 * v +
              [1, 0, 0, 0, 0] * v)
    body = struct.pack("<%df" % len(floats), *floats) + struct.pack("<5i", -1, 0, 1, 1, 1)
    body += struct.pack("<%df" % (6 * v), *([0.001] * 3 * v + [-0.001] * 3 * v))
    body += struct.pack("<4I", 0, 1, 4, 5) + struct.pack("<12I", *([0, 1, 2] * n))
    body += struct.pack("<12f", 1, 0, 0, 0.5, 0.5, 0, 0.2, 0.3, 0.5, 0, 0, 1)
    lift = [0] * 3 * n + [0.01] * 3 * n + [1, 0, 0, 0] * n + [0.5] * n + [0.1] * 12 * n
    body += struct.pack("<%df" % len(lift), *lift) + struct.pack("<2I", *d)
    return header + zstd(body)


def tfjs_weights(groups):
    """groups: [(paths, [(name, shape, dtype, quantization or None)], shard bytes)] → manifest NUL shard
    (the fuzz target hands the bytes after the NUL to every shard path)."""
    manifest = [{"paths": paths, "weights": [dict(name=n, shape=list(shape), dtype=d, **({"quantization": q} if q else {}))
                                             for n, shape, d, q in weights]} for paths, weights, _ in groups]
    return json.dumps(manifest).encode() + b"\0" + b"".join(shard for _, _, shard in groups)


def png(width, height, channels, bit_depth, samples):
    """A PNG (filter 0 rows, one IDAT) of the given samples, row-major."""
    colour = {1: 0, 2: 4, 3: 2, 4: 6}[channels]
    fmt = ">%dH" if bit_depth == 16 else ">%dB"
    row = width * channels
    raw = b"".join(b"\0" + struct.pack(fmt % row, *samples[y * row:(y + 1) * row]) for y in range(height))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, bit_depth, colour, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


# An 8×6 gradient JPEG (quality 75) with EXIF Orientation 6, made once with Pillow 9.4:
#   im = Image.new("RGB", (8, 6)); im.putpixel((x, y), (30x, 40y, 128)); exif[0x0112] = 6; im.save(b, "JPEG", ...)
JPEG_ORIENTED = base64.b64decode(
    "/9j/4AAQSkZJRgABAQAAAQABAAD/4QAiRXhpZgAATU0AKgAAAAgAAQESAAMAAAABAAYAAAAAAAD/2wBDAAgGBgcGBQgHBwcJCQgKDBQNDAsLDBkS"
    "Ew8UHRofHh0aHBwgJC4nICIsIxwcKDcpLDAxNDQ0Hyc5PTgyPC4zNDL/2wBDAQkJCQwLDBgNDRgyIRwhMjIyMjIyMjIyMjIyMjIyMjIyMjIyMjIy"
    "MjIyMjIyMjIyMjIyMjIyMjIyMjIyMjIyMjL/wAARCAAGAAgDASIAAhEBAxEB/8QAHwAAAQUBAQEBAQEAAAAAAAAAAAECAwQFBgcICQoL/8QAtRAA"
    "AgEDAwIEAwUFBAQAAAF9AQIDAAQRBRIhMUEGE1FhByJxFDKBkaEII0KxwRVS0fAkM2JyggkKFhcYGRolJicoKSo0NTY3ODk6Q0RFRkdISUpTVFVW"
    "V1hZWmNkZWZnaGlqc3R1dnd4eXqDhIWGh4iJipKTlJWWl5iZmqKjpKWmp6ipqrKztLW2t7i5usLDxMXGx8jJytLT1NXW19jZ2uHi4+Tl5ufo6erx"
    "8vP09fb3+Pn6/8QAHwEAAwEBAQEBAQEBAQAAAAAAAAECAwQFBgcICQoL/8QAtREAAgECBAQDBAcFBAQAAQJ3AAECAxEEBSExBhJBUQdhcRMiMoEI"
    "FEKRobHBCSMzUvAVYnLRChYkNOEl8RcYGRomJygpKjU2Nzg5OkNERUZHSElKU1RVVldYWVpjZGVmZ2hpanN0dXZ3eHl6goOEhYaHiImKkpOUlZaX"
    "mJmaoqOkpaanqKmqsrO0tba3uLm6wsPExcbHyMnK0tPU1dbX2Nna4uPk5ebn6Onq8vP09fb3+Pn6/9oADAMBAAIRAxEAPwCtonge0+XlPyooorkx"
    "OMr+0fvM1yTH4n6pH32f/9k=")


def encode(message, text):
    return subprocess.run(["protoc", "--proto_path=" + str(ROOT / "proto"), "--encode=gaia.v1." + message,
                           "gaia/v1/avatar.proto"], input=text.encode(), capture_output=True, check=True).stdout


REQUESTS = {
    "animate_config": (0, "AnimateRequest", 'config { identity_id: "ab" output { format: PNG width: 256 '
                                            'jpeg_quality: 80 background: [0, 0.5, 1] } policy: LOSSLESS expr_dim: 10 '
                                            'camera { orbit { yaw: 0.3 pitch: -0.1 radius: 1.5 } } }'),
    "animate_frame": (0, "AnimateRequest", "frame { sequence: 7 time_code: 0.28 expr: [0.1, -0.2] eyelids: [0, 1] "
                                           "rotation: [0, 0.1, 0] neck_pose: [0, 0, 0] jaw_pose: [0.2, 0, 0] "
                                           "eyes_pose: [0, 0, 0, 0, 0, 0] translation: [0, 0, 0.01] }"),
    "animate_pinhole": (0, "AnimateRequest", "frame { camera { pinhole { fx: 900 fy: 900 cx: 256 cy: 256 "
                                             "world_to_camera: [1,0,0,0, 0,1,0,0, 0,0,1,1, 0,0,0,1] } } }"),
    "create": (1, "CreateIdentityRequest", 'spec { generator: "procedural" seed: 3 shape: [0.5, 0, -1] '
                                           'truncation: 0.7 }'),
    "create_z": (1, "CreateIdentityRequest", "spec { z: [" + ", ".join(["0.1"] * 512) + "] }"),
    "create_photo": (1, "CreateIdentityRequest", 'spec { seed: 3 photo: "\\211PNG\\r\\n\\032\\n\\000\\000\\000\\rIHDR" }'),
    "render": (2, "RenderRequest", 'identity_id: "ab" output { format: GAUSSIANS_F16 width: 64 height: 32 } '
                                   "frame { expr: [1] camera { orbit { yaw: 1 } } }"),
}


def seeds():
    yield "npy", "f32_2x3", npy((2, 3), [1, 2, 3, 4, 5, 6])
    yield "npy", "f64_vector", npy((3,), [0.5, 1.5, -2], "<f8")
    yield "npy", "i32_matrix", npy((2, 2), [1, 2, 3, 4], "<i4")
    yield "npz", "stored", npz({"a": npy((2,), [1, 2]), "b": npy((1, 2), [3, 4], "<i8")})
    yield "npz", "deflated", npz({"a": npy((4,), [1, 2, 3, 4])}, zipfile.ZIP_DEFLATED)
    yield "track_npz", "three_frames", track_npz(3)
    yield "track_npz", "deflated", track_npz(2, zipfile.ZIP_DEFLATED)
    yield "ply", "binary", ply(2, True)
    yield "ply", "ascii", ply(2, False)
    yield "splat", "two", splat(2)
    yield "flame_params_json", "full", (b'{"expr": [0.5, -1], "shape": [0.2], "jaw_pose": [0.25, 0, 0], '
                                        b'"eyelids": [0.3, 0.3], "rotation": [0, 0.1, 0], "neck_pose": [0, 0, 0], '
                                        b'"eyes_pose": [0, 0, 0, 0, 0, 0], "translation": [0, 0, 0]}')
    yield "render_set", "views", (b'[{"name": "s100_neutral", "seed": 100}, {"name": "s100_smile", "seed": 100, '
                                  b'"params": {"expr": [0, 1.1], "jaw_pose": [0.28, 0, 0]}, "yaw": 0.26, "pitch": -0.1}]')
    yield "track_jsonl", "frames", (b'{"expr": [0.5, 1], "jaw_pose": [0.2, 0, 0], "time_code": 0, "shape": [1]}\n'
                                    b'{"expr": [0.25], "eyelids": [0, 1], "time_code": 0.04}\n')
    yield "track_csv", "frames", (b"time_code,expr_0,expr_1,jaw_pose_0,jaw_pose_1,jaw_pose_2,eyelids_0,eyelids_1\n"
                                  b"0,0.5,0.25,0.2,0,0,1,0\n0.04,0.1,0,0,0,0,0,0\n")
    yield "safetensors", "f32_f16_bf16", safetensors({
        "mapping.fc0.weight": ("F32", (2, 3), struct.pack("<6f", 1, -2, 0.5, 0, 3, -1)),
        "mapping.fc0.bias": ("F16", (2,), struct.pack("<2e", 0.5, -1)),
        "synthesis.b4.const": ("BF16", (1, 2), bytes([0x80, 0x3F, 0x00, 0xC0]))}, {"format": "gaia"})
    yield "safetensors", "empty", safetensors({})
    # N = 8, D = 3: the fixed static part of fuzz/gaussian_buffers_fuzz.cc.
    yield "gaussian_buffers", "f32_static", gaussians_static(8, [1, 4, 6], 1)
    yield "gaussian_buffers", "f16_dynamic", gaussians_dynamic(8, 3, 2)
    yield "gaussian_buffers", "q_static", gaussians_q_static(8, [1, 4, 6], 4, [0, 1, 2, 4, 5, 6, 8, 9])
    yield "gaussian_buffers", "q_frame", gaussians_q_frame(8, 3)
    # N = 4, D = 2, E = 2: the fixed static part of fuzz/rig_fuzz.cc.
    yield "rig", "static", rig_static()
    yield "rig", "frame_parameters_only", rig_frame(4, 2, 2, [])
    yield "rig", "frame_dc_and_offset", rig_frame(4, 2, 2, [0, 11, 12])
    yield "tfjs_weights", "quantized_and_float", tfjs_weights([
        (["m.bin"], [("dense0/conv0/filters", (1, 1, 2, 2), "float32",
                      {"dtype": "uint8", "scale": 0.0048, "min": -0.58}),
                     ("fc/bias", (2,), "float32", None),
                     ("Postprocessor/stack/1", (), "int32", {"dtype": "uint8", "scale": 1, "min": 5118})],
         bytes([0, 7, 128, 255]) + struct.pack("<2f", 0.5, -1) + bytes([0]))])
    yield "tfjs_weights", "two_groups_f16_u16_bool", tfjs_weights([
        (["a.bin"], [("h", (2,), "float32", {"dtype": "float16"}), ("b", (2,), "bool", None)],
         struct.pack("<2e", 1, -2.5) + bytes([0, 1])),
        (["b.bin"], [("q", (1,), "int32", {"dtype": "uint16", "scale": 0.5, "min": -3})], struct.pack("<H", 9))])
    yield "image_decode", "png_rgb_4x3", png(4, 3, 3, 8, [(i * 23) % 256 for i in range(36)])
    yield "image_decode", "png_grey_alpha_3x2", png(3, 2, 2, 8, [0, 255, 60, 128, 200, 0, 90, 255, 10, 20, 30, 40])
    yield "image_decode", "png_rgba16_2x2", png(2, 2, 4, 16, [i * 4000 for i in range(16)])
    yield "image_decode", "jpeg_oriented_8x6", JPEG_ORIENTED
    for name, (kind, message, text) in REQUESTS.items():
        yield "request", name, bytes([kind]) + encode(message, text)


def main():
    for target, name, data in seeds():
        (CORPUS / target).mkdir(parents=True, exist_ok=True)
        (CORPUS / target / name).write_bytes(data)


if __name__ == "__main__":
    main()
