// The landmark picture (docs/images/eval-landmarks.png): tiles cropped around the face of chosen
// renders, each with the detector's box, the 68 detected landmarks (contours joined as iBUG
// groups them), the top expression and its probability, and a caption.
//
//   writeLandmarkPicture('out.png', [{image, face, caption}, ...], {columns: 4, tile: 320});
'use strict';
const { writePng } = require('./images');
const { drawText, textWidth, setPixel, GLYPH_HEIGHT } = require('./bitmap_font');
const { topExpression } = require('./face_judge');

const CONTOURS = [[0, 16, false], [17, 21, false], [22, 26, false], [27, 30, false], [31, 35, false],
                  [36, 41, true], [42, 47, true], [48, 59, true], [60, 67, true]];
const BOX = [60, 220, 90], POINT = [255, 60, 40], LINE = [255, 210, 60], TEXT = [255, 255, 255], BAR = [30, 30, 30];

function line(img, a, b, color) {
  const n = Math.ceil(Math.max(Math.abs(b[0] - a[0]), Math.abs(b[1] - a[1]))) + 1;
  for (let k = 0; k <= n; ++k) {
    const t = k / n;
    setPixel(img, Math.round(a[0] + t * (b[0] - a[0])), Math.round(a[1] + t * (b[1] - a[1])), color);
  }
}

function rect(img, x, y, w, h, color) {
  for (const d of [0, 1]) {
    line(img, [x - d, y - d], [x + w + d, y - d], color);
    line(img, [x - d, y + h + d], [x + w + d, y + h + d], color);
    line(img, [x - d, y - d], [x - d, y + h + d], color);
    line(img, [x + w + d, y - d], [x + w + d, y + h + d], color);
  }
}

function fill(img, x, y, w, h, color) {
  for (let j = y; j < y + h; ++j) for (let i = x; i < x + w; ++i) setPixel(img, i, j, color);
}

// Copies the tile×tile window of `src` centred on (cx, cy) (clamped into the image) to (ox, oy).
function paste(dst, src, cx, cy, tile, ox, oy) {
  const x0 = Math.max(0, Math.min(src.width - tile, Math.round(cx - tile / 2)));
  const y0 = Math.max(0, Math.min(src.height - tile, Math.round(cy - tile / 2)));
  for (let y = 0; y < tile; ++y) {
    for (let x = 0; x < tile; ++x) {
      const s = 3 * ((y0 + y) * src.width + x0 + x), d = 3 * ((oy + y) * dst.width + ox + x);
      dst.rgb[d] = src.rgb[s];
      dst.rgb[d + 1] = src.rgb[s + 1];
      dst.rgb[d + 2] = src.rgb[s + 2];
    }
  }
  return [x0, y0];
}

function drawTile(dst, t, tile, ox, oy) {
  const f = t.face;
  const centre = f ? [f.box[0] + f.box[2] / 2, f.box[1] + f.box[3] / 2] : [t.image.width / 2, t.image.height / 2];
  const [x0, y0] = paste(dst, t.image, centre[0], centre[1], tile, ox, oy);
  const at = (p) => [p[0] - x0 + ox, p[1] - y0 + oy];
  const scale = 2, bar = GLYPH_HEIGHT * scale + 8;
  if (f) {
    const [bx, by] = at([f.box[0], f.box[1]]);
    rect(dst, Math.round(bx), Math.round(by), Math.round(f.box[2]), Math.round(f.box[3]), BOX);
    for (const [a, b, closed] of CONTOURS) {
      for (let i = a; i < b; ++i) line(dst, at(f.landmarks[i]), at(f.landmarks[i + 1]), LINE);
      if (closed) line(dst, at(f.landmarks[b]), at(f.landmarks[a]), LINE);
    }
    for (const p of f.landmarks) {
      const [px, py] = at(p).map(Math.round);
      fill(dst, px - 1, py - 1, 3, 3, POINT);
    }
  }
  const label = !f ? 'NO FACE' : f.expressions ? `${topExpression(f.expressions)} ${f.expressions[topExpression(f.expressions)].toFixed(2)}`
    : `score ${f.score.toFixed(2)}`;
  fill(dst, ox, oy, tile, bar, BAR);
  drawText(dst, label, ox + 6, oy + 4, { scale, color: TEXT });
  fill(dst, ox, oy + tile - bar, tile, bar, BAR);
  drawText(dst, t.caption, ox + Math.max(6, (tile - textWidth(t.caption, scale)) >> 1), oy + tile - bar + 4, { scale, color: TEXT });
}

function writeLandmarkPicture(file, tiles, { columns = 4, tile = 320 } = {}) {
  const rows = Math.ceil(tiles.length / columns);
  const img = { width: columns * tile, height: rows * tile, rgb: new Uint8Array(columns * tile * rows * tile * 3).fill(255) };
  tiles.forEach((t, k) => drawTile(img, t, tile, (k % columns) * tile, Math.floor(k / columns) * tile));
  writePng(file, img);
}

module.exports = { writeLandmarkPicture };
