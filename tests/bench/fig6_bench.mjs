// Times Fig. 6 in wasm under Node, for one or more builds side by side in
// one process, round after round in turn, so that the shared machine's load
// falls on all of them alike. Measurements, not tests: nothing here fails on
// a timing. By hand:
//
//   cargo xtask dist && node tests/bench/fig6_bench.mjs [pkg folder …]
//
// Each folder holds bowden_wasm.js and its .wasm (default: target/site/pkg).
// For each build: the whole figure (`figure('fig6', 'v=3')`, one thread),
// the same 48 runs as the page's workers take them (`amplitudeRatio`, one
// after another: the pool's total work), and a digest of the figure's CSV,
// to tell which builds give the same bits. The targets are in
// docs/BENCHMARKS.md.
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { performance } from 'node:perf_hooks';

const dirs = process.argv.slice(2);
if (dirs.length === 0) dirs.push(fileURLToPath(new URL('../../target/site/pkg/', import.meta.url)));
const rounds = Number(process.env.ROUNDS ?? 7);

const builds = [];
for (const dir of dirs) {
  const pkg = await import(pathToFileURL(join(dir, 'bowden_wasm.js')).href);
  await pkg.default({ module_or_path: readFileSync(join(dir, 'bowden_wasm_bg.wasm')) });
  const [freqs, phis] = pkg.fig6Points();
  builds.push({
    dir,
    digest: createHash('sha256').update(JSON.stringify(pkg.figure('fig6', 'v=3'))).digest('hex').slice(0, 16),
    whole: () => pkg.figure('fig6', 'v=3'),
    jobs: () => phis.forEach((phi) => freqs.forEach((f) => pkg.amplitudeRatio('v=3', phi, f))),
    ms: { whole: [], jobs: [] },
  });
}

for (let r = 0; r < rounds + 1; r += 1) {
  for (const b of builds) {
    for (const kind of ['whole', 'jobs']) {
      const t0 = performance.now();
      b[kind]();
      if (r > 0) b.ms[kind].push(performance.now() - t0);
    }
  }
}

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const range = (xs) => `${Math.min(...xs).toFixed(0)}–${Math.max(...xs).toFixed(0)}`;
console.log(`| build | figure('fig6'), median ms (range) | 48 × amplitudeRatio, median ms (range) | digest of the figure |`);
console.log('|---|---:|---:|---|');
for (const b of builds) {
  console.log(`| ${b.dir} | ${median(b.ms.whole).toFixed(1)} (${range(b.ms.whole)}) | ${median(b.ms.jobs).toFixed(1)} (${range(b.ms.jobs)}) | ${b.digest} |`);
}
console.log(`${rounds} rounds after one warm-up, in turn; target: ≤ 300 ms of work.`);
