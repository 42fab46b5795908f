// Runs the judge (judge.js) over many images in `jobs` parallel processes, each loading the nets
// once and taking every jobs-th task (interleaved, so the expensive and the cheap tasks spread
// evenly); results come back in task order. A task is {file, nets: 'all' | 'landmarks'}.
//
//   const results = await judgeAll(tasks, {jobs: 2, workDir: 'out/eval/judge'});
'use strict';
const fs = require('fs');
const path = require('path');
const { spawn } = require('child_process');

const JUDGE = path.join(__dirname, '..', 'judge.js');

function runJudge(args) {
  return new Promise((resolve, reject) => {
    const child = spawn(process.execPath, [JUDGE, ...args], { stdio: ['ignore', 'inherit', 'pipe'] });
    let stderr = '';
    child.stderr.on('data', (d) => { stderr += d; });
    child.on('error', reject);
    child.on('close', (code) => (code === 0 ? resolve() : reject(new Error(`judge exited ${code}: ${stderr.trim()}`))));
  });
}

async function judgeAll(tasks, { jobs = 2, workDir, models } = {}) {
  fs.mkdirSync(workDir, { recursive: true });
  const runs = [];
  for (let j = 0; j < jobs; ++j) {
    for (const nets of ['all', 'landmarks']) {
      const mine = tasks.map((t, i) => ({ ...t, i })).filter((t) => t.i % jobs === j && t.nets === nets);
      if (mine.length === 0) continue;
      const list = path.join(workDir, `tasks-${j}-${nets}.txt`), out = path.join(workDir, `results-${j}-${nets}.json`);
      fs.writeFileSync(list, mine.map((t) => t.file).join('\n') + '\n');
      runs.push({ mine, out, args: ['--nets', nets, '--list', list, '--out', out, ...(models ? ['--models', models] : [])] });
    }
  }
  // Each process runs its lists one after the other; the processes run side by side.
  const byJob = Array.from({ length: jobs }, (_, j) => runs.filter((r) => r.out.includes(`results-${j}-`)));
  await Promise.all(byJob.map(async (list) => { for (const r of list) await runJudge(r.args); }));
  const results = new Array(tasks.length);
  for (const r of runs) {
    const got = JSON.parse(fs.readFileSync(r.out, 'utf8')).results;
    r.mine.forEach((t, k) => { results[t.i] = got[k]; });
  }
  return results;
}

module.exports = { judgeAll };
