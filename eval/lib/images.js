// Image files ↔ packed 8-bit RGB (the judge's input and the landmark picture's canvas).
//   const img = readRgb('frame.jpg');   // {width, height, rgb: Uint8Array(width*height*3)}
//   writePng('out.png', img);
'use strict';
const fs = require('fs');
const { PNG } = require('pngjs');
const jpeg = require('jpeg-js');

function rgbaToRgb(rgba, width, height) {
  const rgb = new Uint8Array(width * height * 3);
  for (let i = 0; i < width * height; ++i) {
    rgb[3 * i] = rgba[4 * i];
    rgb[3 * i + 1] = rgba[4 * i + 1];
    rgb[3 * i + 2] = rgba[4 * i + 2];
  }
  return rgb;
}

// PNG (any bit depth or colour type: pngjs normalises to 8-bit RGBA; alpha is dropped) or JPEG,
// chosen by the file's signature.
function decodeRgb(bytes, name) {
  if (bytes.length >= 8 && bytes.readUInt32BE(0) === 0x89504e47) {
    const png = PNG.sync.read(bytes);
    return { width: png.width, height: png.height, rgb: rgbaToRgb(png.data, png.width, png.height) };
  }
  if (bytes.length >= 3 && bytes[0] === 0xff && bytes[1] === 0xd8 && bytes[2] === 0xff) {
    const img = jpeg.decode(bytes, { useTArray: true, formatAsRGBA: true, maxMemoryUsageInMB: 1024 });
    return { width: img.width, height: img.height, rgb: rgbaToRgb(img.data, img.width, img.height) };
  }
  throw new Error(`${name}: not a PNG or JPEG file`);
}

function readRgb(file) {
  return decodeRgb(fs.readFileSync(file), file);
}

function writePng(file, img) {
  const png = new PNG({ width: img.width, height: img.height });
  for (let i = 0; i < img.width * img.height; ++i) {
    png.data[4 * i] = img.rgb[3 * i];
    png.data[4 * i + 1] = img.rgb[3 * i + 1];
    png.data[4 * i + 2] = img.rgb[3 * i + 2];
    png.data[4 * i + 3] = 255;
  }
  fs.writeFileSync(file, PNG.sync.write(png));
}

module.exports = { decodeRgb, readRgb, writePng };
