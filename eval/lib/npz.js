// Reads the float arrays of a numpy .npz (a zip of .npy members, STORED or DEFLATE, ZIP64 sizes
// as numpy writes them) — what the report needs from the demo track.
//
//   const track = readNpz('demo-track.npz');   // {jaw_pose: {shape: [150, 3], data: Float64Array}, ...}
'use strict';
const fs = require('fs');
const zlib = require('zlib');

function fail(file, what) {
  throw new Error(`${file}: ${what}`);
}

// ZIP64 extended information (0x0001) replaces the 0xffffffff fields, in order.
function zip64(extra, fields) {
  for (let p = 0; p + 4 <= extra.length;) {
    const id = extra.readUInt16LE(p), size = extra.readUInt16LE(p + 2);
    if (id === 1) {
      let q = p + 4;
      for (const k of Object.keys(fields)) {
        if (fields[k] === 0xffffffff) { fields[k] = Number(extra.readBigUInt64LE(q)); q += 8; }
      }
    }
    p += 4 + size;
  }
  return fields;
}

function members(buf, file) {
  let eocd = -1;
  for (let p = buf.length - 22; p >= Math.max(0, buf.length - 65557); --p) {
    if (buf.readUInt32LE(p) === 0x06054b50) { eocd = p; break; }
  }
  if (eocd < 0) fail(file, 'not a zip archive (no end of central directory)');
  let count = buf.readUInt16LE(eocd + 10), offset = buf.readUInt32LE(eocd + 16);
  if (offset === 0xffffffff || count === 0xffff) {
    const loc = eocd - 20;
    if (loc < 0 || buf.readUInt32LE(loc) !== 0x07064b50) fail(file, 'ZIP64 locator missing');
    const e64 = Number(buf.readBigUInt64LE(loc + 8));
    count = Number(buf.readBigUInt64LE(e64 + 32));
    offset = Number(buf.readBigUInt64LE(e64 + 48));
  }
  const out = [];
  for (let i = 0, p = offset; i < count; ++i) {
    if (buf.readUInt32LE(p) !== 0x02014b50) fail(file, 'bad central directory entry');
    const method = buf.readUInt16LE(p + 10);
    const nameLen = buf.readUInt16LE(p + 28), extraLen = buf.readUInt16LE(p + 30), commentLen = buf.readUInt16LE(p + 32);
    const name = buf.toString('utf8', p + 46, p + 46 + nameLen);
    const f = zip64(buf.subarray(p + 46 + nameLen, p + 46 + nameLen + extraLen),
                    { size: buf.readUInt32LE(p + 24), csize: buf.readUInt32LE(p + 20), local: buf.readUInt32LE(p + 42) });
    const l = f.local;
    const start = l + 30 + buf.readUInt16LE(l + 26) + buf.readUInt16LE(l + 28);
    const raw = buf.subarray(start, start + f.csize);
    let data;
    if (method === 0) data = raw;
    else if (method === 8) data = zlib.inflateRawSync(raw);
    else fail(file, `${name}: compression method ${method} (expected STORED or DEFLATE)`);
    out.push({ name, data });
    p += 46 + nameLen + extraLen + commentLen;
  }
  return out;
}

function parseNpy(buf, what) {
  if (buf.length < 10 || buf.readUInt32BE(0) !== 0x934e554d) fail(what, 'not an .npy array');
  const major = buf[6];
  const headerLen = major === 1 ? buf.readUInt16LE(8) : buf.readUInt32LE(8);
  const start = major === 1 ? 10 : 12;
  const header = buf.toString('latin1', start, start + headerLen);
  const descr = /'descr':\s*'([^']+)'/.exec(header), shape = /'shape':\s*\(([^)]*)\)/.exec(header);
  if (!descr || !shape || /'fortran_order':\s*True/.test(header)) fail(what, `unsupported npy header ${header.trim()}`);
  const dims = shape[1].split(',').map((s) => s.trim()).filter((s) => s.length).map(Number);
  const n = dims.reduce((a, b) => a * b, 1);
  const body = buf.subarray(start + headerLen);
  const data = new Float64Array(n);
  if (descr[1] === '<f4') for (let i = 0; i < n; ++i) data[i] = body.readFloatLE(4 * i);
  else if (descr[1] === '<f8') for (let i = 0; i < n; ++i) data[i] = body.readDoubleLE(8 * i);
  else return null;  // not a float array: not needed here
  return { shape: dims, data };
}

function readNpz(file) {
  const out = {};
  for (const m of members(fs.readFileSync(file), file)) {
    const key = m.name.replace(/\.npy$/, '');
    const a = parseNpy(m.data, `${file}: ${m.name}`);
    if (a) out[key] = a;
  }
  return out;
}

// Row t of a [T, K] array as a plain array (zeros when the array is missing).
function row(array, t, k) {
  if (!array) return new Array(k).fill(0);
  const width = array.shape[1];
  return Array.from(array.data.subarray(t * width, t * width + width));
}

module.exports = { readNpz, row };
