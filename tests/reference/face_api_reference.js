// The golden reference of tests/face: face-api 1.7.15 on tfjs 4.22 (wasm backend) running the
// same trained nets as core/face, offline, from the packages eval/install.sh puts in
// eval/node_modules (eval/package-lock.json).
//
//   node face_api_reference.js MODEL_DIR MIN_CONFIDENCE DUMP_DIR IMAGE.png...
//
// For each PNG (decoded with pngjs; its first three channels, as a uint8 tensor3d): one JSON line
//   {"image", "width", "height", "fnv1a" (FNV-1a 32 of the RGB bytes the nets saw),
//    "faces": [{"score", "box": [x, y, width, height], "landmarks": [[x, y] × 68]}]}
// from detectAllFaces(tensor, new SsdMobilenetv1Options({minConfidence})).withFaceLandmarks(),
// and in DUMP_DIR, as raw float32 little-endian: BASENAME.ssd_input.f32 (the detector's
// toBatchTensor(512, false), before normalisation) and BASENAME.landmark_input_I.f32 (face I's
// toBatchTensor(112, true) of extractFaceTensors' crop).
'use strict';

const fs = require('fs');
const path = require('path');

const modules = path.resolve(__dirname, '../../eval/node_modules');
const tf = require(path.join(modules, '@tensorflow/tfjs'));
require(path.join(modules, '@tensorflow/tfjs-backend-wasm'));
const faceapi = require(path.join(modules, '@vladmandic/face-api/dist/face-api.node-wasm.js'));
const { PNG } = require(path.join(modules, 'pngjs'));

function readRgb(file) {
  const png = PNG.sync.read(fs.readFileSync(file));
  const rgb = new Uint8Array(png.width * png.height * 3);
  for (let i = 0; i < png.width * png.height; i++) {
    for (let c = 0; c < 3; c++) rgb[i * 3 + c] = png.data[i * 4 + c];
  }
  return { width: png.width, height: png.height, rgb };
}

function fnv1a(bytes) {
  let h = 0x811c9dc5;
  for (const b of bytes) h = Math.imul(h ^ b, 0x01000193) >>> 0;
  return h;
}

async function dumpBatchTensor(input, size, centered, file) {
  const netInput = await faceapi.toNetInput(input);
  const batch = netInput.toBatchTensor(size, centered);
  fs.writeFileSync(file, Buffer.from((await batch.data()).buffer));
  batch.dispose();
}

async function analyse(file, minConfidence, dumpDir) {
  const { width, height, rgb } = readRgb(file);
  const image = tf.tensor3d(rgb, [height, width, 3], 'int32');
  const base = path.join(dumpDir, path.basename(file, '.png'));
  await dumpBatchTensor(image, 512, false, `${base}.ssd_input.f32`);
  const results = await faceapi
    .detectAllFaces(image, new faceapi.SsdMobilenetv1Options({ minConfidence }))
    .withFaceLandmarks();
  const faces = [];
  for (const [i, r] of results.entries()) {
    const [crop] = await faceapi.extractFaceTensors(image, [r.detection]);
    await dumpBatchTensor(crop, 112, true, `${base}.landmark_input_${i}.f32`);
    crop.dispose();
    const b = r.detection.box;
    faces.push({
      score: r.detection.score,
      box: [b.x, b.y, b.width, b.height],
      landmarks: r.landmarks.positions.map((p) => [p.x, p.y]),
    });
  }
  image.dispose();
  return { image: file, width, height, fnv1a: fnv1a(rgb), faces };
}

async function main() {
  const [modelDir, minConfidence, dumpDir, ...images] = process.argv.slice(2);
  if (!modelDir || !minConfidence || !dumpDir || images.length === 0) {
    throw new Error('usage: face_api_reference.js MODEL_DIR MIN_CONFIDENCE DUMP_DIR IMAGE.png...');
  }
  await tf.setBackend('wasm');
  await tf.ready();
  await faceapi.nets.ssdMobilenetv1.loadFromDisk(modelDir);
  await faceapi.nets.faceLandmark68Net.loadFromDisk(modelDir);
  for (const file of images) {
    process.stdout.write(`${JSON.stringify(await analyse(file, Number(minConfidence), dumpDir))}\n`);
  }
}

main().catch((e) => {
  process.stderr.write(`${e.stack || e}\n`);
  process.exit(1);
});
