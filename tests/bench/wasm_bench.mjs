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
import { rigidScenario, runRigid } from './js_rigid_loop.mjs';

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

/**
 * The plain-JavaScript loop does the core's steps: with no noise and no
 * jitter, for both observers, its θs stays within 0.01° of the core's over
 * the whole run (only the last bits of Math's functions differ from libm's).
 */
function referenceCheck(Sim) {
  for (const obs of ['sto_explicit', 'sto_implicit']) {
    const sim = new Sim();
    sim.loadLink(`v=3&model=rigid&phi_deg=180&obs=${obs}&noise_counts=0&jitter_ms=0`);
    sim.run();
    const core = sim.column('theta_s_rad');
    const [, , theta] = runRigid(rigidScenario((k) => sim.get(k)));
    let gap = 0;
    for (let i = 0; i < core.length; i += 1) gap = Math.max(gap, Math.abs(core[i] - theta[i]));
    sim.free();
    if (!(theta.length === core.length && (gap * 180) / Math.PI < 0.01)) {
      throw new Error(`the JavaScript loop departs from the core by ${(gap * 180) / Math.PI}° (${obs})`);
    }
  }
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
  const { Sim, table1, figure } = pkg;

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
      { f: () => table1('v=3'), every: 8 },
    ],
    { warmup: 16, rounds: 320 },
  );
  if (probe.digest() !== digest) throw new Error('the re-run changed the digest');
  probe.free();

  referenceCheck(Sim);

  // Every Table I cell, each a `Sim` loaded with its link, in turn.
  const CELLS = [];
  for (const model of ['two_mass', 'rigid']) {
    for (const ctrl of ['twisting', 'pid', 'adaptive']) {
      for (const phi of [0, 90, 180, 360]) CELLS.push({ model, ctrl, phi });
    }
  }
  // The twisting cells also at the v=2 defaults, in the same rounds, which
  // tells the defaults' share of a change in these figures from the
  // machine's (docs/BENCHMARKS.md).
  for (const model of ['two_mass', 'rigid']) {
    for (const phi of [0, 90, 180, 360]) CELLS.push({ model, ctrl: 'twisting', phi, v: 2 });
  }
  const cellLink = ({ model, ctrl, phi, v = 3 }) => `v=${v}${model === 'rigid' ? '&model=rigid' : ''}${phi ? `&phi_deg=${phi}` : ''}${ctrl === 'twisting' ? '' : `&ctrl=${ctrl}`}`;
  const sims = CELLS.map((cell) => {
    const sim = new Sim();
    const errors = sim.loadLink(cellLink(cell));
    if (errors.length) throw new Error(`${cellLink(cell)}: ${errors.join('; ')}`);
    return sim;
  });
  const cellMs = timeInTurn(sims.map((sim) => ({ f: () => sim.run(), every: 1 })), { warmup: 4, rounds: 60 });

  // The rigid φ > 0 twisting cells beside the plain-JavaScript loop of the
  // same steps, in alternating rounds in this one process.
  const rigidCells = CELLS.map((c, i) => ({ ...c, i })).filter((c) => c.model === 'rigid' && c.ctrl === 'twisting' && c.phi > 0);
  const v3 = (c) => (c.v ?? 3) === 3;
  const jsScenarios = rigidCells.map((c) => rigidScenario((k) => sims[c.i].get(k)));
  const pairs = timeInTurn(
    rigidCells.flatMap((c, j) => [
      { f: () => sims[c.i].run(), every: 1 },
      { f: () => runRigid(jsScenarios[j]), every: 1 },
    ]),
    { warmup: 10, rounds: 120 },
  );

  // The whole Fig. 6 sweep (48 sine runs) and the whole Table I.
  const [fig6Ms] = timeInTurn([{ f: () => figure('fig6', 'v=3'), every: 1 }], { warmup: 1, rounds: 5 });

  const realTime = (m) => durS / (m * 1e-3);
  console.log('Every Table I cell (3 s, 60° step), median of 60 rounds in turn:');
  console.log();
  console.log('| model | controller | φ | median ms | real-time factor | target |');
  console.log('|---|---|---:|---:|---:|---|');
  CELLS.forEach((c, i) => {
    if (!v3(c)) return;
    const m = quantile(cellMs[i], 0.5);
    const target = c.model === 'two_mass' ? `≥ 3000×: ${realTime(m) >= 3000 ? 'yes' : 'no'}` : '';
    console.log(`| ${c.model} | ${c.ctrl} | ${c.phi}° | ${fmt(m, 3)} | ${realTime(m).toFixed(0)}× | ${target} |`);
  });
  for (const model of ['two_mass', 'rigid']) {
    const idx = CELLS.map((c, i) => [c, i]).filter(([c]) => c.model === model && v3(c)).map(([, i]) => i);
    const total = idx.reduce((sum, i) => sum + quantile(cellMs[i], 0.5), 0);
    const worst = Math.max(...idx.map((i) => quantile(cellMs[i], 0.5)));
    console.log(`| ${model} | the 12 cells, mix | | ${fmt(total / idx.length, 3)} mean | ${realTime(total / idx.length).toFixed(0)}× (slowest ${realTime(worst).toFixed(0)}×) | |`);
  }
  console.log();
  console.log('The rigid twisting cells at φ > 0 against the plain-JavaScript loop, alternating, 120 rounds:');
  console.log();
  console.log('| defaults | φ | wasm median ms | JS median ms | JS / wasm | target: wasm ≥ 2× faster |');
  console.log('|---|---:|---:|---:|---:|---|');
  rigidCells.forEach((c, j) => {
    const w = quantile(pairs[2 * j], 0.5);
    const p = quantile(pairs[2 * j + 1], 0.5);
    console.log(`| v=${c.v ?? 3} | ${c.phi}° | ${fmt(w, 3)} | ${fmt(p, 3)} | ${fmt(p / w, 2)} | ${p / w >= 2 ? 'yes' : 'no'} |`);
  });
  console.log();
  console.log('The twisting cells at the v=2 and v=3 defaults, in the same rounds:');
  console.log();
  console.log('| model | φ | v=2 median ms | v=3 median ms | v=3 / v=2 |');
  console.log('|---|---:|---:|---:|---:|');
  CELLS.forEach((c, i) => {
    if (v3(c)) return;
    const j = CELLS.findIndex((d) => v3(d) && d.model === c.model && d.ctrl === c.ctrl && d.phi === c.phi);
    const [m2, m3] = [quantile(cellMs[i], 0.5), quantile(cellMs[j], 0.5)];
    console.log(`| ${c.model} | ${c.phi}° | ${fmt(m2, 3)} | ${fmt(m3, 3)} | ${fmt(m3 / m2, 2)} |`);
  });
  console.log();
  console.log(`Fig. 6, the whole sweep (48 sine runs): median ${fmt(quantile(fig6Ms, 0.5), 1)} ms of 5 (target ≤ 300 ms: ${quantile(fig6Ms, 0.5) <= 300 ? 'yes' : 'no'})`);
  console.log();
  sims.forEach((sim) => sim.free());

  const rows = [
    ['`new Sim()` (default run, 3 s step)', construct, true, [['≥ 3000× real time', (m) => realTime(m) >= 3000]]],
    ['`sim.run()` (3 s step, re-run)', rerun, true, [
      ['≥ 3000× real time', (m) => realTime(m) >= 3000],
      ['≤ 4 ms', (m) => m <= 4],
    ]],
    ["`table1('v=3')` (12 step runs + 2 sine runs)", table, false, [['≤ 100 ms', (m) => m <= 100]]],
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
