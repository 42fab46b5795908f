// FaceJudge: face-api's trained nets (@vladmandic/face-api 1.7.15, MIT) on tfjs's wasm backend,
// loaded once: the SSD MobileNet v1 detector, the 68-point landmark net, the 128-d recognition
// net and the 7-class expression net. analyze() returns, for the largest detected face,
//   {score, box: [x, y, w, h], landmarks: 68 × [x, y], descriptor: 128 numbers,
//    expressions: {neutral, happy, sad, angry, fearful, disgusted, surprised}}
// or null when no face scores ≥ DETECTOR.minConfidence. Pixel coordinates of the input image.
// Deterministic: the wasm kernels are single-threaded and run the same operations in the same
// order for the same input.
//
//   const judge = await FaceJudge.load(modelDir);
//   const face = await judge.analyze(readRgb('x.png'), {descriptor: true, expressions: true});
'use strict';
const path = require('path');
const tf = require('@tensorflow/tfjs');
require('@tensorflow/tfjs-backend-wasm');
const faceapi = require('@vladmandic/face-api/dist/face-api.node-wasm.js');

// The detector's options (docs/EVALUATION.md): a face is a detection with score ≥ 0.5 after
// non-maximum suppression at IoU 0.5; at most 10 per image; the largest by box area is judged.
const DETECTOR = Object.freeze({ minConfidence: 0.5, maxResults: 10 });
const EXPRESSIONS = Object.freeze(['neutral', 'happy', 'sad', 'angry', 'fearful', 'disgusted', 'surprised']);
const DEFAULT_MODELS = path.join(__dirname, '..', 'node_modules', '@vladmandic', 'face-api', 'model');

class FaceJudge {
  static async load(modelDir = DEFAULT_MODELS) {
    await tf.setBackend('wasm');
    await tf.ready();
    await faceapi.nets.ssdMobilenetv1.loadFromDisk(modelDir);
    await faceapi.nets.faceLandmark68Net.loadFromDisk(modelDir);
    await faceapi.nets.faceRecognitionNet.loadFromDisk(modelDir);
    await faceapi.nets.faceExpressionNet.loadFromDisk(modelDir);
    return new FaceJudge(modelDir);
  }

  constructor(modelDir) {
    this.modelDir = modelDir;
    this.options = new faceapi.SsdMobilenetv1Options(DETECTOR);
  }

  // img: {width, height, rgb}. want.descriptor / want.expressions run those nets too.
  async analyze(img, want = { descriptor: true, expressions: true }) {
    const input = tf.tensor3d(img.rgb, [img.height, img.width, 3], 'int32');
    try {
      let task = faceapi.detectAllFaces(input, this.options).withFaceLandmarks();
      if (want.expressions) task = task.withFaceExpressions();
      if (want.descriptor) task = task.withFaceDescriptors();
      const faces = await task;
      if (faces.length === 0) return { faces: 0, face: null };
      const area = (f) => f.detection.box.width * f.detection.box.height;
      const largest = faces.reduce((a, b) => (area(b) > area(a) ? b : a));
      return { faces: faces.length, face: FaceJudge.plain(largest) };
    } finally {
      input.dispose();
    }
  }

  static plain(f) {
    const b = f.detection.box;
    const out = {
      score: f.detection.score,
      box: [b.x, b.y, b.width, b.height],
      landmarks: f.landmarks.positions.map((p) => [p.x, p.y]),
    };
    if (f.descriptor) out.descriptor = Array.from(f.descriptor);
    if (f.expressions) out.expressions = Object.fromEntries(EXPRESSIONS.map((k) => [k, f.expressions[k]]));
    return out;
  }
}

function descriptorDistance(a, b) {
  let s = 0;
  for (let i = 0; i < a.length; ++i) s += (a[i] - b[i]) ** 2;
  return Math.sqrt(s);
}

function topExpression(expressions) {
  let best = null;
  for (const k of EXPRESSIONS) if (best === null || expressions[k] > expressions[best]) best = k;
  return best;
}

module.exports = { FaceJudge, DETECTOR, EXPRESSIONS, DEFAULT_MODELS, descriptorDistance, topExpression };
