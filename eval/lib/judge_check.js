// Item 8 of docs/EVALUATION.md, the judge on real photos and non-faces: Debian python3-skimage's
// astronaut.png (public domain, frontal, smiling) and camera.png (grey, small face) must be
// detected with their 68 landmarks in the detector's box grown by 10 % of its size per side
// (face-api's boxes are tight: jaw and brow points overhang them by a few pixels) and be two
// people (> 0.6 apart); a uniform grey
// image and seeded uniform RGB noise must have no face; the same image twice must give
// identical results.
'use strict';
const fs = require('fs');
const path = require('path');
const { writePng } = require('./images');
const { descriptorDistance } = require('./face_judge');

const SKIMAGE_DATA = '/usr/lib/python3/dist-packages/skimage/data';
const GROW = 0.1;  // the box grown by 10 % of its size on each side holds all 68 points

function blankImage(size) {
  return { width: size, height: size, rgb: new Uint8Array(size * size * 3).fill(128) };
}

// Uniform 8-bit RGB noise from a 32-bit SplitMix generator with a fixed seed.
function noiseImage(size, seed = 14) {
  let s = seed >>> 0;
  const next = () => {
    s = (s + 0x9e3779b9) >>> 0;
    let z = s;
    z = Math.imul(z ^ (z >>> 16), 0x85ebca6b) >>> 0;
    z = Math.imul(z ^ (z >>> 13), 0xc2b2ae35) >>> 0;
    return (z ^ (z >>> 16)) >>> 0;
  };
  const rgb = new Uint8Array(size * size * 3);
  for (let i = 0; i < rgb.length; ++i) rgb[i] = next() & 255;
  return { width: size, height: size, rgb };
}

// The check's images in `dir`; astronaut twice (determinism). Returns {name: file}.
function checkImages(dir) {
  fs.mkdirSync(dir, { recursive: true });
  writePng(path.join(dir, 'blank.png'), blankImage(512));
  writePng(path.join(dir, 'noise.png'), noiseImage(512));
  return { astronaut: path.join(SKIMAGE_DATA, 'astronaut.png'), camera: path.join(SKIMAGE_DATA, 'camera.png'),
           astronaut_again: path.join(SKIMAGE_DATA, 'astronaut.png'),
           blank: path.join(dir, 'blank.png'), noise: path.join(dir, 'noise.png') };
}

function landmarksInBox(f) {
  const [x, y, w, h] = f.box;
  const inside = (p, g) => p[0] >= x - g * w && p[0] <= x + w + g * w && p[1] >= y - g * h && p[1] <= y + h + g * h;
  return { in_box: f.landmarks.filter((p) => inside(p, 0)).length, all_in_grown_box: f.landmarks.every((p) => inside(p, GROW)) };
}

// results: {name: judge result} for the names of checkImages.
function judgeCheck(results) {
  const photo = (name) => {
    const f = results[name].face;
    return f ? { detected: true, score: f.score, ...landmarksInBox(f) } : { detected: false };
  };
  const a = results.astronaut.face, c = results.camera.face;
  const out = {
    astronaut: photo('astronaut'), camera: photo('camera'),
    photos_distance: a && c ? descriptorDistance(a.descriptor, c.descriptor) : null,
    blank_has_face: results.blank.face !== null, noise_has_face: results.noise.face !== null,
    deterministic: JSON.stringify(results.astronaut) === JSON.stringify({ ...results.astronaut_again, file: results.astronaut.file }),
  };
  const photoOk = (p) => p.detected && p.all_in_grown_box;
  out.pass = photoOk(out.astronaut) && photoOk(out.camera) && out.photos_distance > 0.6 && !out.blank_has_face &&
             !out.noise_has_face && out.deterministic;
  return out;
}

module.exports = { checkImages, judgeCheck, noiseImage, blankImage, landmarksInBox, SKIMAGE_DATA };
