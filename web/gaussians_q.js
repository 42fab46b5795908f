// File: gaussians_q.js
//
// A decoder of GAUSSIANS_Q (quantized, zstd-coded Gaussian frames) for the viewer's client-side
// renderer, a plain classic script: in a page it defines globalThis.GaussiansQ (load fzstd.js
// before it, from the server's web modules); in Node it is also module.exports and takes fzstd
// from require('fzstd'). Byte layout: docs/gaussian-buffers.md ("GAUSSIANS_Q"); this is a port
// of the numpy decoder in docs/clients.md and of the C++ decoder (core/encode/gaussian_quantized.cc,
// core/encode/texel_prediction.h), whose checks and messages it repeats. Golden test:
// tests/web/gaussians_q_js_test.cc.
//
//   const part = GaussiansQ.readStatic(staticBytes);         // once per stream (throws Error)
//   const g = GaussiansQ.decodeFrame(part, frameBytes);       // per frame (throws Error)
//   g.sequence, g.count (N), g.positions [3N], g.rotations [4N] (w, x, y, z), g.scales [3N],
//   g.opacities [N], g.sh [12N] ([g][k][c], band 1 turned by R = q ⊗ q_T⁻¹)
//
// The arrays decodeFrame returns belong to `part`: the next decodeFrame of the same part
// overwrites them (draw, or copy, before decoding the next frame).
//
// Not checked, unlike the C++ decoder: the zstd frames' XXH64 content checksums (fzstd 0.1.1
// does not verify them), so a flipped byte inside a compressed block can decode to wrong values
// where it leaves the block's structure intact.
(function (root) {
  'use strict';

  var VERSION = 3;
  var SH_FLOATS = 12;
  var CHANNELS = 4 + SH_FLOATS;  // ln s (3), opacity, canonical SH (12)
  var STATIC_HEADER = 28;
  var FRAME_HEADER = 136;
  var ESCAPED_FIELDS = 6;
  var MAX_RESOLUTION = 65535;
  var INV_SQRT2 = Math.fround(0.70710678118654752);
  // Dequantize over [−1/√2, 1/√2] in 1023 levels, in float as the C++ decoder: lo + q·((hi − lo)/1023).
  var ROTATION_STEP = Math.fround(Math.fround(INV_SQRT2 + INV_SQRT2) / 1023);
  var fround = Math.fround;

  function fail(part, what) {
    return new Error('GAUSSIANS_Q ' + part + ': ' + what);
  }

  function hasMagic(bytes, magic) {
    if (bytes.length < 8) return false;
    for (var i = 0; i < 8; ++i) {
      if (bytes[i] !== magic.charCodeAt(i)) return false;
    }
    return true;
  }

  function checkBytes(bytes, part) {
    if (!(bytes instanceof Uint8Array)) throw fail(part, 'expected a Uint8Array');
  }

  // The item on texel texel[k] − T for each item k, or −1 (texel_prediction.h: ItemsAbove).
  function itemsAbove(texel, resolution) {
    var n = texel.length;
    var above = new Int32Array(n).fill(-1);
    var p = 0;
    for (var k = 0; k < n; ++k) {
      var target = texel[k] - resolution;
      if (target < 0) continue;
      while (p < k && texel[p] < target) ++p;
      if (p < k && texel[p] === target) above[k] = p;
    }
    return above;
  }

  // Strictly increasing and below `limit`.
  function increasing(v, limit) {
    for (var i = 0; i < v.length; ++i) {
      if (v[i] >= limit || (i > 0 && v[i] <= v[i - 1])) return false;
    }
    return true;
  }

  function readFloats(view, offset, count) {
    var out = new Float32Array(count);
    for (var i = 0; i < count; ++i) out[i] = view.getFloat32(offset + 4 * i, true);
    return out;
  }

  function allFinite(v) {
    for (var i = 0; i < v.length; ++i) {
      if (!isFinite(v[i])) return false;
    }
    return true;
  }

  function readStatic(bytes) {
    checkBytes(bytes, 'static');
    if (!hasMagic(bytes, 'GAIAQS01')) throw fail('static', 'magic is not GAIAQS01');
    var view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    if (bytes.length < 12) throw fail('static', 'truncated header');
    var version = view.getUint32(8, true);
    if (version !== VERSION) throw fail('static', 'version ' + version + ', expected ' + VERSION);
    if (bytes.length < STATIC_HEADER) throw fail('static', 'truncated header');
    var n = view.getUint32(12, true), degree = view.getUint32(16, true);
    var d = view.getUint32(20, true), resolution = view.getUint32(24, true);
    if (degree !== 1) throw fail('static', 'sh_degree ' + degree + ', expected 1');
    if (resolution < 1 || resolution > MAX_RESOLUTION) {
      throw fail('static', 'T = ' + resolution + ', expected 1 to ' + MAX_RESOLUTION);
    }
    var need = (4 + 3 + 1 + SH_FLOATS) * 4 * n + 4 * d + 4 * n;
    if (need !== bytes.length - STATIC_HEADER) {
      throw fail('static', n + ' Gaussians and ' + d + ' dynamic take ' + need + ' bytes, not ' +
                 (bytes.length - STATIC_HEADER));
    }
    var o = STATIC_HEADER;
    var rotations = readFloats(view, o, 4 * n); o += 16 * n;
    var scales = readFloats(view, o, 3 * n); o += 12 * n;
    var opacities = readFloats(view, o, n); o += 4 * n;
    var sh = readFloats(view, o, SH_FLOATS * n); o += 4 * SH_FLOATS * n;
    if (!allFinite(rotations) || !allFinite(scales) || !allFinite(opacities) || !allFinite(sh)) {
      throw fail('static', 'non-finite attribute');
    }
    // q_T⁻¹ = conj(q_T) for the skinning rotation R = q ⊗ q_T⁻¹.
    var conjugates = new Float32Array(4 * n);
    for (var g = 0; g < n; ++g) {
      var w = rotations[4 * g], x = rotations[4 * g + 1], y = rotations[4 * g + 2], z = rotations[4 * g + 3];
      if (Math.abs(fround(Math.sqrt(fround(w * w + x * x + y * y + z * z))) - 1) > 1e-3) {
        throw fail('static', 'rotations[' + g + '] is not a unit quaternion');
      }
      conjugates[4 * g] = w;
      conjugates[4 * g + 1] = -x;
      conjugates[4 * g + 2] = -y;
      conjugates[4 * g + 3] = -z;
    }
    var dynamicIndex = new Uint32Array(d), texel = new Uint32Array(n);
    for (var i = 0; i < d; ++i, o += 4) dynamicIndex[i] = view.getUint32(o, true);
    for (var k = 0; k < n; ++k, o += 4) texel[k] = view.getUint32(o, true);
    if (!increasing(dynamicIndex, n)) throw fail('static', 'dynamic_index is not increasing below N = ' + n);
    var texels = resolution * resolution;
    if (!increasing(texel, texels)) {
      throw fail('static', 'texel is not increasing below T² = ' + texels + ' (T = ' + resolution + ')');
    }
    var dynamicTexel = new Uint32Array(d);
    for (var j = 0; j < d; ++j) dynamicTexel[j] = texel[dynamicIndex[j]];
    return {
      count: n, dynamicCount: d, resolution: resolution,
      rotations: rotations, conjugates: conjugates, scales: scales, opacities: opacities, sh: sh,
      dynamicIndex: dynamicIndex, texel: texel,
      above: itemsAbove(texel, resolution), dynamicAbove: itemsAbove(dynamicTexel, resolution),
      work: null,  // the output and scratch arrays, made by the first decodeFrame
    };
  }

  function workOf(part) {
    if (part.work === null) {
      var n = part.count, d = part.dynamicCount;
      part.work = {
        positions: new Float32Array(3 * n), rotations: new Float32Array(4 * n), scales: new Float32Array(3 * n),
        opacities: new Float32Array(n), sh: new Float32Array(SH_FLOATS * n),
        values: new Uint16Array(n), kept: new Uint16Array(3 * n), rotationAbove: new Int32Array(n),
        codes: new Uint8Array(d), body: new Uint8Array(0),
      };
    }
    return part.work;
  }

  var zstd = null;
  function zstdLibrary() {
    if (zstd === null) {
      try {
        zstd = typeof root.fzstd !== 'undefined' ? root.fzstd : require('fzstd');
      } catch (e) {
        throw new Error('GAUSSIANS_Q: fzstd is not loaded (load fzstd.js before gaussians_q.js; ' +
                        'deploy/fetch-web-modules.sh installs it): ' + e.message);
      }
    }
    return zstd;
  }

  // The zstd frames that make up `packed` exactly, as [start, end, content size] (zstd's
  // ZSTD_getFrameContentSize / ZSTD_findFrameCompressedSize, as the C++ ContentSizeOfFrames), or
  // null where one is not a frame, does not declare its content size or the sum passes 2^31 − 1.
  function framesOf(packed) {
    var frames = [], at = 0, total = 0, length = packed.length;
    if (length === 0) return null;
    while (at < length) {
      if (length - at < 8) return null;
      var magic = (packed[at] | packed[at + 1] << 8 | packed[at + 2] << 16 | packed[at + 3] << 24) >>> 0;
      if ((magic & 0xFFFFFFF0) >>> 0 === 0x184D2A50) {  // skippable: no content
        var skip = (packed[at + 4] | packed[at + 5] << 8 | packed[at + 6] << 16 | packed[at + 7] << 24) >>> 0;
        if (skip > length - at - 8) return null;
        at += 8 + skip;
        continue;
      }
      if (magic !== 0xFD2FB528) return null;
      var start = at, descriptor = packed[at + 4];
      var fcsFlag = descriptor >> 6, singleSegment = (descriptor >> 5) & 1, checksum = (descriptor >> 2) & 1;
      var dictBytes = [0, 1, 2, 4][descriptor & 3];
      if (descriptor & 8) return null;  // reserved bit
      if (fcsFlag === 0 && !singleSegment) return null;  // no content size
      var fcsBytes = [singleSegment, 2, 4, 8][fcsFlag];
      var p = at + 5 + (singleSegment ? 0 : 1) + dictBytes;
      if (p + fcsBytes > length) return null;
      var content = 0;
      for (var b = 0; b < Math.min(fcsBytes, 4); ++b) content += packed[p + b] * Math.pow(2, 8 * b);
      if (fcsBytes === 8 && (packed[p + 4] | packed[p + 5] | packed[p + 6] | packed[p + 7]) !== 0) return null;
      if (fcsBytes === 2) content += 256;
      p += fcsBytes;
      for (var last = 0; !last;) {  // the blocks
        if (p + 3 > length) return null;
        var header = packed[p] | packed[p + 1] << 8 | packed[p + 2] << 16;
        var type = (header >> 1) & 3, size = header >>> 3;
        last = header & 1;
        if (type === 3) return null;
        p += 3 + (type === 1 ? 1 : size);
        if (p > length) return null;
      }
      at = p + 4 * checksum;
      if (at > length) return null;
      total += content;
      if (total > 0x7FFFFFFF) return null;
      frames.push([start, at, content]);
    }
    return { frames: frames, total: total };
  }

  // Inflates `packed` (zstd frames whose contents sum to `size`) into the part's reused body.
  function inflate(packed, size, work) {
    var parsed = framesOf(packed);
    if (parsed === null || parsed.total !== size) {
      throw fail('frame', 'zstd frames missing, corrupt or of the wrong size');
    }
    if (work.body.length < size) work.body = new Uint8Array(size);
    var body = work.body.subarray(0, size), library = zstdLibrary(), out = 0;
    for (var f = 0; f < parsed.frames.length; ++f) {
      var frame = parsed.frames[f];
      if (frame[2] === 0) continue;
      var got;
      try {
        // Without an output buffer: fzstd 0.1.1 is ~10× slower writing into one.
        got = library.decompress(packed.subarray(frame[0], frame[1]));
      } catch (e) {
        throw fail('frame', 'zstd: ' + e.message);
      }
      if (got.length !== frame[2]) throw fail('frame', 'zstd: short body');
      body.set(got, out);
      out += frame[2];
    }
    return body;
  }

  // One escaped field (texel_prediction.h): residuals from the plane at body[at…at + n) and the
  // escapes from *escape on, predicted over `above` as `bits`-bit values into values[0..n).
  // Returns the next escape's index, or −1 where the plane names more escapes than there are.
  function reconstructEscaped(body, at, n, escapesAt, escapeCount, escape, above, bits, values) {
    var mask = (1 << bits) - 1, v = 0;
    for (var k = 0; k < n; ++k) {
      var z = body[at + k];
      if (z === 255) {
        if (escape >= escapeCount) return -1;
        var e = escapesAt + 2 * escape++;
        z = (255 + (body[e] | body[e + 1] << 8)) & 0xFFFF;
      }
      v = (v + ((z >>> 1) ^ -(z & 1))) & mask;
      var u = above[k];
      values[k] = (v + (u >= 0 ? values[u] : 0)) & mask;
    }
    return escape;
  }

  // An 8-bit field (a dynamic channel's codes): its residuals are the plane's bytes, unescaped.
  function reconstructBytes(body, at, n, above, values) {
    var v = 0;
    for (var k = 0; k < n; ++k) {
      var z = body[at + k];
      v = (v + ((z >>> 1) ^ -(z & 1))) & 255;
      var u = above[k];
      values[k] = (v + (u >= 0 ? values[u] : 0)) & 255;
    }
  }

  function decodeFrame(part, bytes) {
    if (part === null || typeof part !== 'object' || !(part.above instanceof Int32Array)) {
      throw fail('frame', 'the static part is not one GaussiansQ.readStatic made');
    }
    checkBytes(bytes, 'frame');
    if (!hasMagic(bytes, 'GAIAQD01')) throw fail('frame', 'magic is not GAIAQD01');
    if (bytes.length < 12) throw fail('frame', 'truncated header');
    var view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    var version = view.getUint32(8, true);
    if (version !== VERSION) throw fail('frame', 'version ' + version + ', expected ' + VERSION);
    if (bytes.length < FRAME_HEADER) throw fail('frame', 'truncated header');
    var n = view.getUint32(12, true), d = view.getUint32(16, true);
    var sequence = view.getUint32(20, true) + view.getUint32(24, true) * 4294967296;
    var box = readFloats(view, 28, 6), step = readFloats(view, 52, CHANNELS);
    var zero = bytes.subarray(116, 132), bodySize = view.getUint32(132, true);
    if (n !== part.count || d !== part.dynamicCount) {
      throw fail('frame', 'N = ' + n + ', D = ' + d + ' do not match the static part (' + part.count + ', ' +
                 part.dynamicCount + ')');
    }
    if (!allFinite(box) || !allFinite(step)) throw fail('frame', 'non-finite bounding box or channel step');
    for (var a = 0; a < 3; ++a) {
      if (box[a] > box[3 + a]) throw fail('frame', 'box_min[' + a + '] > box_max[' + a + ']');
    }
    var coded = 0;
    for (var c = 0; c < CHANNELS; ++c) {
      if (step[c] < 0) throw fail('frame', 'channel ' + c + ': step < 0');
      if (step[c] > 0) ++coded;
    }
    var planes = 7 * n + coded * d, maxEscapes = ESCAPED_FIELDS * n;
    if (bodySize < planes || (bodySize - planes) % 2 !== 0 || (bodySize - planes) / 2 > maxEscapes) {
      throw fail('frame', 'body_size ' + bodySize + ' is not ' + planes + ' plane bytes (N = ' + n + ', D = ' + d +
                 ', ' + coded + ' coded channels) and up to ' + maxEscapes + ' two-byte escapes');
    }
    var work = workOf(part);
    var body = inflate(bytes.subarray(FRAME_HEADER), bodySize, work);
    var fields = { body: body, at: 0, escapesAt: planes, escapeCount: (bodySize - planes) / 2, escape: 0 };
    decodePositions(fields, part, box, work);
    decodeRotations(fields, part, work);
    if (fields.escape !== fields.escapeCount) {
      throw fail('frame', fields.escapeCount + ' escapes, the planes name ' + fields.escape);
    }
    applyChannels(fields, part, step, zero, work);
    turnBand1(n, work.rotations, part.conjugates, work.sh);
    return {
      sequence: sequence, count: n, positions: work.positions, rotations: work.rotations, scales: work.scales,
      opacities: work.opacities, sh: work.sh,
    };
  }

  // The next escaped field of `fields` (the body and where its next plane and escape are) into
  // `values`, predicted over `above` as `bits`-bit values.
  function nextEscapedField(fields, n, above, bits, values) {
    var escape = reconstructEscaped(fields.body, fields.at, n, fields.escapesAt, fields.escapeCount, fields.escape,
                                    above, bits, values);
    if (escape < 0) throw fail('frame', 'fewer escapes than the planes name');
    fields.escape = escape;
    fields.at += n;
  }

  // Positions: 16-bit fixed point in the box, x = box_min + q·((box_max − box_min)/65535) in float.
  function decodePositions(fields, part, box, work) {
    var n = part.count, values = work.values, positions = work.positions;
    for (var a = 0; a < 3; ++a) {
      nextEscapedField(fields, n, part.above, 16, values);
      var lo = box[a], hi = box[3 + a];
      var unit = hi > lo ? fround(fround(hi - lo) / 65535) : 0;
      for (var g = 0; g < n; ++g) positions[3 * g + a] = lo + fround(values[g] * unit);
    }
  }

  // Rotations, smallest three: `largest`, then the three kept components predicted over the item
  // above where its largest component is the same.
  function decodeRotations(fields, part, work) {
    var n = part.count, largest = fields.body.subarray(fields.at, fields.at + n);
    fields.at += n;
    var above = part.above, rotationAbove = work.rotationAbove;
    for (var g = 0; g < n; ++g) {
      if (largest[g] > 3) throw fail('frame', 'rotation ' + g + ': largest component index ' + largest[g] + ' > 3');
      var u = above[g];
      rotationAbove[g] = u >= 0 && largest[u] === largest[g] ? u : -1;
    }
    var kept = work.kept, values = work.values;
    for (var f = 0; f < 3; ++f) {
      nextEscapedField(fields, n, rotationAbove, 10, values);
      for (g = 0; g < n; ++g) kept[3 * g + f] = values[g];
    }
    unpackRotations(n, largest, kept, work.rotations);
  }

  // The dropped component √(1 − Σv²), then normalized; in float as the C++ UnpackRotation.
  function unpackRotations(n, largest, kept, rotations) {
    for (var g = 0; g < n; ++g) {
      var a = fround(-INV_SQRT2 + fround(kept[3 * g] * ROTATION_STEP));
      var b = fround(-INV_SQRT2 + fround(kept[3 * g + 1] * ROTATION_STEP));
      var c = fround(-INV_SQRT2 + fround(kept[3 * g + 2] * ROTATION_STEP));
      var sum = fround(fround(fround(a * a) + fround(b * b)) + fround(c * c));
      var m = fround(Math.sqrt(Math.max(0, fround(1 - sum))));
      var norm = fround(Math.sqrt(fround(sum + fround(m * m))));
      var o = 4 * g;
      switch (largest[g]) {
        case 0: rotations[o] = m / norm; rotations[o + 1] = a / norm; rotations[o + 2] = b / norm; rotations[o + 3] = c / norm; break;
        case 1: rotations[o] = a / norm; rotations[o + 1] = m / norm; rotations[o + 2] = b / norm; rotations[o + 3] = c / norm; break;
        case 2: rotations[o] = a / norm; rotations[o + 1] = b / norm; rotations[o + 2] = m / norm; rotations[o + 3] = c / norm; break;
        default: rotations[o] = a / norm; rotations[o + 1] = b / norm; rotations[o + 2] = c / norm; rotations[o + 3] = m / norm;
      }
    }
  }

  // Every Gaussian's scale, opacity and canonical SH: the identity's, changed for the dynamic ones
  // by the coded channels' Δ = (c − zero)·step (s = s_T·exp Δ, o = o_T + Δ, sh = sh_T + Δ).
  function applyChannels(fields, part, step, zero, work) {
    var d = part.dynamicCount, dynamicIndex = part.dynamicIndex, codes = work.codes;
    work.scales.set(part.scales);
    work.opacities.set(part.opacities);
    work.sh.set(part.sh);
    for (var c = 0; c < CHANNELS; ++c) {
      if (!(step[c] > 0)) continue;  // every code is `zero`: Δ = 0, the identity's value
      reconstructBytes(fields.body, fields.at, d, part.dynamicAbove, codes);
      fields.at += d;
      var s = step[c], z0 = zero[c];
      if (c < 3) {
        applyScale(d, dynamicIndex, codes, s, z0, c, part.scales, work.scales);
      } else if (c === 3) {
        applySum(d, dynamicIndex, codes, s, z0, 1, 0, part.opacities, work.opacities);
      } else {
        applySum(d, dynamicIndex, codes, s, z0, SH_FLOATS, c - 4, part.sh, work.sh);
      }
    }
  }

  function applyScale(d, dynamicIndex, codes, s, z0, axis, identity, out) {
    for (var k = 0; k < d; ++k) {
      var i = 3 * dynamicIndex[k] + axis;
      out[i] = identity[i] * Math.exp(fround((codes[k] - z0) * s));
    }
  }

  function applySum(d, dynamicIndex, codes, s, z0, stride, offset, identity, out) {
    for (var k = 0; k < d; ++k) {
      var i = stride * dynamicIndex[k] + offset;
      out[i] = identity[i] + fround((codes[k] - z0) * s);
    }
  }

  // Band 1 turned by R = q ⊗ q_T⁻¹ (core/render/sh_rotation.h): v = (−sh3, −sh1, sh2), v' = R·v.
  function turnBand1(n, rotations, conj, sh) {
    for (var g = 0; g < n; ++g) {
      var aw = rotations[4 * g], ax = rotations[4 * g + 1], ay = rotations[4 * g + 2], az = rotations[4 * g + 3];
      var bw = conj[4 * g], bx = conj[4 * g + 1], by = conj[4 * g + 2], bz = conj[4 * g + 3];
      var rw = aw * bw - ax * bx - ay * by - az * bz;
      var rx = aw * bx + ax * bw + ay * bz - az * by;
      var ry = aw * by - ax * bz + ay * bw + az * bx;
      var rz = aw * bz + ax * by - ay * bx + az * bw;
      var inv = 1 / Math.sqrt(rw * rw + rx * rx + ry * ry + rz * rz);
      rw *= inv; rx *= inv; ry *= inv; rz *= inv;
      var tx = 2 * rx, ty = 2 * ry, tz = 2 * rz;
      var m00 = 1 - (ty * ry + tz * rz), m01 = tx * ry - tz * rw, m02 = tx * rz + ty * rw;
      var m10 = tx * ry + tz * rw, m11 = 1 - (tx * rx + tz * rz), m12 = ty * rz - tx * rw;
      var m20 = tx * rz - ty * rw, m21 = ty * rz + tx * rw, m22 = 1 - (tx * rx + ty * ry);
      var o = SH_FLOATS * g;
      for (var c = 0; c < 3; ++c) {
        var vx = -sh[o + 9 + c], vy = -sh[o + 3 + c], vz = sh[o + 6 + c];
        sh[o + 3 + c] = -(m10 * vx + m11 * vy + m12 * vz);
        sh[o + 6 + c] = m20 * vx + m21 * vy + m22 * vz;
        sh[o + 9 + c] = -(m00 * vx + m01 * vy + m02 * vz);
      }
    }
  }

  var GaussiansQ = { readStatic: readStatic, decodeFrame: decodeFrame };
  root.GaussiansQ = GaussiansQ;
  if (typeof module !== 'undefined' && module.exports) module.exports = GaussiansQ;
})(typeof globalThis !== 'undefined' ? globalThis : this);
