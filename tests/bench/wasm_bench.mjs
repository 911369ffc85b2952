// Times the wasm build of the core under Node, as the page calls it, and
// prints a markdown table. Measurements, not tests: nothing here fails on a
// timing. `cargo xtask bench` builds the site and runs this; by hand:
//
//   cargo xtask dist && node tests/bench/wasm_bench.mjs
//
// BOWDEN_PKG names another folder holding bowden_wasm.js and its .wasm
// (default: target/site/pkg). The figures and their targets are in
// docs/BENCHMARKS.md.
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { performance } from 'node:perf_hooks';

const PKG = process.env.BOWDEN_PKG ?? fileURLToPath(new URL('../../target/site/pkg/', import.meta.url));

/**
 * Times each of `calls` ({ f, every }) in turn, round after round, so that a
 * burst of load on the shared machine falls on all of them alike: `f` runs
 * once every `every` rounds. The first `warmup` rounds are not counted.
 * Returns, for each call, its sorted times in ms.
 */
function timeInTurn(calls, { warmup, rounds }) {
  const ms = calls.map(() => []);
  for (let r = 0; r < warmup + rounds; r += 1) {
    calls.forEach(({ f, every }, i) => {
      if (r % every !== 0) return;
      const start = performance.now();
      f();
      const elapsed = performance.now() - start;
      if (r >= warmup) ms[i].push(elapsed);
    });
  }
  return ms.map((xs) => xs.sort((a, b) => a - b));
}

/** The q-quantile of sorted `xs`, by the nearest-rank rule. */
function quantile(xs, q) {
  return xs[Math.max(0, Math.ceil(q * xs.length) - 1)];
}

function fmt(x, digits) {
  return x.toLocaleString('en-US', { minimumFractionDigits: digits, maximumFractionDigits: digits });
}

async function main() {
  const js = join(PKG, 'bowden_wasm.js');
  const wasmPath = join(PKG, 'bowden_wasm_bg.wasm');
  if (!existsSync(js) || !existsSync(wasmPath)) {
    console.error(`wasm_bench: no build at ${PKG}; run \`cargo xtask dist\` first`);
    process.exit(1);
  }
  const pkg = await import(pathToFileURL(js).href);
  // `--target web` fetches its .wasm by URL unless given the bytes.
  await pkg.default({ module_or_path: readFileSync(wasmPath) });
  const { Sim, table1 } = pkg;

  // The default scenario as the build itself reports it (its sub-steps are
  // whole at the defaults: h = 5 ms of 0.1 ms sub-steps).
  const probe = new Sim();
  const durS = Number(probe.get('dur_s'));
  const substeps = Math.round((durS * 1e3) / Number(probe.get('plant_dt_ms')));
  const periods = Math.round((durS * 1e3) / Number(probe.get('h_ms')));
  const digest = probe.digest();

  const [construct, rerun, table] = timeInTurn(
    [
      { f: () => new Sim().free(), every: 1 },
      { f: () => probe.run(), every: 1 },
      { f: () => table1('v=2'), every: 8 },
    ],
    { warmup: 16, rounds: 320 },
  );
  if (probe.digest() !== digest) throw new Error('the re-run changed the digest');
  probe.free();

  const realTime = (m) => durS / (m * 1e-3);
  const rows = [
    ['`new Sim()` (default run, 3 s step)', construct, true, [['≥ 3000× real time', (m) => realTime(m) >= 3000]]],
    ['`sim.run()` (3 s step, re-run)', rerun, true, [
      ['≥ 3000× real time', (m) => realTime(m) >= 3000],
      ['≤ 4 ms', (m) => m <= 4],
    ]],
    ["`table1('v=2')` (12 step runs + 2 sine runs)", table, false, [['≤ 100 ms', (m) => m <= 100]]],
  ];
  console.log(`Node ${process.version}, ${new Date().toISOString().slice(0, 10)}; ` +
    `default run: ${periods} control periods, ${substeps} plant sub-steps, digest ${digest}`);
  console.log();
  console.log('| call | runs | min ms | median ms | p95 ms | real-time factor (median) | ns per sub-step, whole run (median) | target: met |');
  console.log('|---|---:|---:|---:|---:|---:|---:|---|');
  for (const [name, ms, isRun, targets] of rows) {
    const median = quantile(ms, 0.5);
    const rtf = isRun ? `${realTime(median).toFixed(0)}×` : '';
    const ns = isRun ? fmt((median * 1e6) / substeps, 1) : '';
    const verdicts = targets.map(([text, met]) => `${text}: ${met(median) ? 'yes' : 'no'}`).join('; ');
    console.log(`| ${name} | ${ms.length} | ${fmt(ms[0], 3)} | ${fmt(median, 3)} | ${fmt(quantile(ms, 0.95), 3)} | ${rtf} | ${ns} | ${verdicts} |`);
  }
}

await main();
