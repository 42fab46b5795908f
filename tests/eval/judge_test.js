// The judge of ./gaia eval checked (docs/EVALUATION.md, item 8 and the judge's determinism), and
// the current avatar's jaw read by it: a commanded jaw sweep rendered by gaia-tool render-set must
// move the measured mouth opening up at every step. Avatar quality targets are not asserted here.
//   node tests/eval/judge_test.js GAIA_TOOL SCRATCH_DIR
'use strict';
const assert = require('assert');
const fs = require('fs');
const path = require('path');
const { spawnSync } = require('child_process');

const evalDir = path.join(__dirname, '..', '..', 'eval');
const { FaceJudge, descriptorDistance } = require(path.join(evalDir, 'lib', 'face_judge'));
const { checkImages, judgeCheck } = require(path.join(evalDir, 'lib', 'judge_check'));
const { readRgb } = require(path.join(evalDir, 'lib', 'images'));
const { mouthOpening } = require(path.join(evalDir, 'lib', 'face_measures'));
const { STREAM_SEED, JAW_SWEEP } = require(path.join(evalDir, 'lib', 'eval_set'));

const [tool, scratch] = process.argv.slice(2);
let failures = 0;
function check(name, fn) {
  try {
    fn();
    console.log(`ok    ${name}`);
  } catch (e) {
    failures += 1;
    console.log(`FAIL  ${name}: ${e.message}`);
  }
}

async function main() {
  fs.rmSync(scratch, { recursive: true, force: true });
  fs.mkdirSync(scratch, { recursive: true });
  const judge = await FaceJudge.load();
  const images = checkImages(path.join(scratch, 'check'));
  const results = {};
  for (const [name, file] of Object.entries(images)) results[name] = { file, ...(await judge.analyze(readRgb(file))) };
  const c = judgeCheck(results);
  console.log(JSON.stringify(c));
  check('astronaut.png: a face, its 68 landmarks in the box grown 10 %', () => {
    assert.ok(c.astronaut.detected && c.astronaut.score > 0.9, `score ${c.astronaut.score}`);
    assert.ok(c.astronaut.all_in_grown_box, `${c.astronaut.in_box}/68 in the box`);
  });
  check('camera.png: a face, its 68 landmarks in the box grown 10 %', () => {
    assert.ok(c.camera.detected, 'not detected');
    assert.ok(c.camera.all_in_grown_box, `${c.camera.in_box}/68 in the box`);
  });
  check('the two portraits are two people (> 0.6)', () => assert.ok(c.photos_distance > 0.6, `${c.photos_distance}`));
  check('astronaut.png reads as happy', () => {
    const e = results.astronaut.face.expressions;
    assert.ok(e.happy > 0.5, JSON.stringify(e));
  });
  check('a uniform grey image has no face', () => assert.strictEqual(c.blank_has_face, false));
  check('seeded RGB noise has no face', () => assert.strictEqual(c.noise_has_face, false));
  check('the same image twice in one process: identical output', () => assert.ok(c.deterministic));

  // The judge process on the same image: identical to this process's result.
  const out = path.join(scratch, 'judge.json');
  const child = spawnSync(process.execPath, [path.join(evalDir, 'judge.js'), '--out', out, images.astronaut], { encoding: 'utf8' });
  check('judge.js in another process: identical output', () => {
    assert.strictEqual(child.status, 0, child.stderr);
    const other = JSON.parse(fs.readFileSync(out, 'utf8')).results[0];
    assert.deepStrictEqual(other.face, results.astronaut.face);
    assert.strictEqual(descriptorDistance(other.face.descriptor, results.astronaut.face.descriptor), 0);
  });

  // A jaw sweep of the current avatar through the real pipeline.
  const set = JAW_SWEEP.map((jaw, k) => ({ name: `jaw${k}`, seed: STREAM_SEED, params: { jaw_pose: [jaw, 0, 0] } }));
  fs.writeFileSync(path.join(scratch, 'set.json'), JSON.stringify(set));
  const render = spawnSync(tool, ['render-set', path.join(scratch, 'set.json'), '--out', path.join(scratch, 'jaw'), '--resolution', '512'],
                           { encoding: 'utf8' });
  check('gaia-tool render-set renders the jaw sweep', () => assert.strictEqual(render.status, 0, render.stderr + render.stdout));
  const opening = [];
  for (const r of set) {
    const f = (await judge.analyze(readRgb(path.join(scratch, 'jaw', `${r.name}.png`)), {})).face;
    opening.push(f ? mouthOpening(f.landmarks) : null);
  }
  console.log(`jaw ${JAW_SWEEP.join(' ')} -> mouth opening ${opening.map((x) => (x === null ? 'no face' : x.toFixed(3))).join(' ')}`);
  check('every render of the jaw sweep has a face', () => assert.ok(opening.every((x) => x !== null)));
  check('the measured mouth opening rises at every step of the jaw sweep', () => {
    for (let k = 1; k < opening.length; ++k) assert.ok(opening[k] > opening[k - 1], `step ${k}: ${opening[k - 1]} -> ${opening[k]}`);
  });
  if (failures) {
    console.log(`${failures} check(s) failed`);
    process.exit(1);
  }
}

main().catch((e) => {
  console.log(`FAIL: ${e.stack}`);
  process.exit(1);
});
