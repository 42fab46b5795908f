// Node driver of web/gaussians_q.js for tests/web/gaussians_q_js_test.cc (fzstd from NODE_PATH,
// deploy/fetch-web-modules.sh installs it to /usr/local/share/gaia/web-modules).
//
//   node decode_gaussians_q.js STATIC FRAME OUT [REPEATS]
//       decodes FRAME, prints "sequence S count N" and writes positions, rotations, scales,
//       opacities and sh as little-endian float32 to OUT, one after the other; with REPEATS,
//       also decodes it REPEATS times more (after 10 warm-up decodes) and prints the median
//   node decode_gaussians_q.js --check STATIC FRAME...
//       prints, per frame, "ok sequence S" or "error: <message>"
//   node decode_gaussians_q.js --mutate STATIC FRAME COUNT
//       decodes COUNT garbled copies of FRAME (a few bytes set at random, or the header's, or cut
//       short, or random bytes after the magic; a fixed seed) and prints "mutated COUNT frames: K
//       rejected, A accepted, X other errors" (other: anything but the decoder's GAUSSIANS_Q Error)
// A static part the decoder rejects prints "error: <message>" and exits 1.
'use strict';
const fs = require('fs');
const path = require('path');
const GaussiansQ = require(path.join(__dirname, '..', '..', 'web', 'gaussians_q.js'));

function read(file) {
  return new Uint8Array(fs.readFileSync(file));
}

function readStaticOrExit(file) {
  try {
    return GaussiansQ.readStatic(read(file));
  } catch (e) {
    console.log('error: ' + e.message);
    process.exit(1);
  }
}

function check(args) {
  const part = readStaticOrExit(args[0]);
  for (const file of args.slice(1)) {
    try {
      console.log('ok sequence ' + GaussiansQ.decodeFrame(part, read(file)).sequence);
    } catch (e) {
      console.log('error: ' + e.message);
    }
  }
}

function decode(args) {
  const part = readStaticOrExit(args[0]);
  const frame = read(args[1]);
  let g;
  try {
    g = GaussiansQ.decodeFrame(part, frame);
  } catch (e) {
    console.log('error: ' + e.message);
    process.exit(1);
  }
  console.log('sequence ' + g.sequence + ' count ' + g.count);
  const fields = [g.positions, g.rotations, g.scales, g.opacities, g.sh];
  const out = Buffer.alloc(fields.reduce((sum, f) => sum + 4 * f.length, 0));
  let at = 0;
  for (const f of fields) {
    for (let i = 0; i < f.length; ++i, at += 4) out.writeFloatLE(f[i], at);
  }
  fs.writeFileSync(args[2], out);
  if (args.length > 3) {
    const repeats = Number(args[3]);
    for (let i = 0; i < 10; ++i) GaussiansQ.decodeFrame(part, frame);
    const times = [];
    for (let i = 0; i < repeats; ++i) {
      const start = process.hrtime.bigint();
      GaussiansQ.decodeFrame(part, frame);
      times.push(Number(process.hrtime.bigint() - start) / 1e6);
    }
    times.sort((a, b) => a - b);
    console.log('decode T = ' + part.resolution + ' N = ' + g.count + ' D = ' + part.dynamicCount + ' (' +
                frame.length + ' bytes): median ' + times[times.length >> 1].toFixed(2) + ' ms of ' + repeats +
                ', min ' + times[0].toFixed(2) + ' ms');
  }
}

function mutate(args) {
  const part = readStaticOrExit(args[0]);
  const good = read(args[1]);
  const count = Number(args[2]);
  let state = 12345;
  const below = (m) => {  // a 31-bit LCG: deterministic garbage, not statistics
    state = (Math.imul(state, 1103515245) + 12345) & 0x7FFFFFFF;
    return state % m;
  };
  let rejected = 0, accepted = 0, other = 0;
  for (let t = 0; t < count; ++t) {
    let b = Uint8Array.from(good);
    switch (t % 4) {
      case 0:
        for (let i = 1 + below(4); i > 0; --i) b[below(b.length)] = below(256);
        break;
      case 1:
        b = b.subarray(0, below(b.length));
        break;
      case 2:
        b[below(136)] = below(256);
        break;
      default:
        b = new Uint8Array(12 + below(4000)).map(() => below(256));
        b.set(good.subarray(0, 12));
    }
    try {
      GaussiansQ.decodeFrame(part, b);
      ++accepted;
    } catch (e) {
      if (e instanceof Error && e.message.startsWith('GAUSSIANS_Q frame: ')) {
        ++rejected;
      } else {
        ++other;
        console.log('other error: ' + (e && e.stack));
      }
    }
  }
  console.log('mutated ' + count + ' frames: ' + rejected + ' rejected, ' + accepted + ' accepted, ' + other +
              ' other errors');
}

const args = process.argv.slice(2);
if (args[0] === '--check') {
  check(args.slice(1));
} else if (args[0] === '--mutate') {
  mutate(args.slice(1));
} else {
  decode(args);
}
