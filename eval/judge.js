#!/usr/bin/env node
// The face-analysis judge: one process loads face-api's nets once and analyses a list of images.
//
//   node eval/judge.js [--models DIR] [--nets all|landmarks] [--out RESULT.json] (--list FILE | IMAGE...)
//
// --list: a file of image paths, one per line. --nets landmarks skips the recognition and
// expression nets (detection + 68 landmarks only). Writes (to --out, else stdout)
//   {"detector": {...}, "models": DIR, "results": [{"file", "width", "height", "faces", "face"}, ...]}
// in input order, `face` as lib/face_judge.js describes it (null: no face). An unreadable image is
// an error naming the file (exit status 1); a usage error exits 2.
'use strict';
const fs = require('fs');
const { FaceJudge, DETECTOR, DEFAULT_MODELS } = require('./lib/face_judge');
const { readRgb } = require('./lib/images');

function usage(message) {
  process.stderr.write(`judge: ${message}\nusage: node eval/judge.js [--models DIR] [--nets all|landmarks] ` +
                       '[--out RESULT.json] (--list FILE | IMAGE...)\n');
  process.exit(2);
}

function parseArgs(argv) {
  const args = { models: DEFAULT_MODELS, nets: 'all', out: null, images: [] };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    const value = () => (i + 1 < argv.length ? argv[++i] : usage(`${a}: missing value`));
    if (a === '--models') args.models = value();
    else if (a === '--nets') args.nets = value();
    else if (a === '--out') args.out = value();
    else if (a === '--list') args.images.push(...fs.readFileSync(value(), 'utf8').split('\n').filter((l) => l.length));
    else if (a.startsWith('--')) usage(`unknown flag '${a}'`);
    else args.images.push(a);
  }
  if (args.nets !== 'all' && args.nets !== 'landmarks') usage(`--nets: '${args.nets}', must be all or landmarks`);
  if (args.images.length === 0) usage('no images');
  if (!fs.existsSync(args.models)) usage(`--models: '${args.models}' does not exist`);
  return args;
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  const judge = await FaceJudge.load(args.models);
  const full = args.nets === 'all';
  const results = [];
  for (const file of args.images) {
    const img = readRgb(file);
    const r = await judge.analyze(img, { descriptor: full, expressions: full });
    results.push({ file, width: img.width, height: img.height, faces: r.faces, face: r.face });
  }
  const text = JSON.stringify({ detector: DETECTOR, models: args.models, nets: args.nets, results }) + '\n';
  if (args.out) fs.writeFileSync(args.out, text);
  else process.stdout.write(text);
}

main().catch((e) => {
  process.stderr.write(`judge: ${e.message}\n`);
  process.exit(1);
});
