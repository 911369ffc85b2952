// A worker of the page's compute pool (compute-pool.js): it runs one job at
// a time on the Rust core and posts back its result. It decides nothing:
// each job is one call of bowden_wasm.

import init, { amplitudeRatio, calibrationDescend, calibrationFinish, calibrationSearch, identify, lessonStep, Sim, table1Assemble, table1Cell, tuneRuns } from '../pkg/bowden_wasm.js';

// The core: the page's compiled module when its first message hands one
// over (compute-pool.js's startWorker), else fetched and compiled here.
let ready = null;
// A core that failed to load fails its job with the reason, and the next job
// tries again.
const load = (options) =>
  init(options).catch((err) => {
    ready = null;
    throw new Error(`the compute worker could not load the core: ${err?.message ?? err}`);
  });

/** The job's result, or a throw with the core's message. */
function perform(job) {
  switch (job.kind) {
    case 'table1-cell':
      return table1Cell(job.link, job.ctrl, job.phi);
    case 'table1-assemble':
      return table1Assemble(job.link, job.cells);
    case 'identify':
      return identify(job.files, job.keys);
    case 'tune-runs':
      return tuneRuns(job.links);
    case 'lesson-step':
      return lessonStep(job.lesson, job.step);
    case 'ratio':
      return amplitudeRatio(job.link, job.phi, job.freq);
    case 'calib-search':
      return calibrationSearch(job.link, job.fit, job.samples, job.descents, job.trendRows, job.from, job.to);
    case 'calib-descend':
      return calibrationDescend(job.link, job.fit, job.samples, job.descents, job.trendRows, job.k);
    case 'calib-finish':
      return calibrationFinish(job.link, job.fit, job.samples, job.descents, job.trendRows, job.fits);
    case 'compare-run': {
      const s = new Sim();
      try {
        const errors = s.loadLink(job.link);
        if (errors.length) throw new Error(errors.join('; '));
        s.set('ctrl', job.ctrl);
        s.run();
        return {
          ctrl: job.ctrl,
          t: s.column('t_s'),
          theta: s.column('theta_s_rad'),
          metrics: s.metrics(),
          digest: s.digest(),
        };
      } finally {
        s.free();
      }
    }
    default:
      throw new Error(`unknown job \`${job.kind}\``);
  }
}

self.addEventListener('message', async (event) => {
  if (event.data.wasmModule) {
    ready = load({ module_or_path: event.data.wasmModule });
    // Its failure is the first job's to report (no job may come).
    ready.catch(() => {});
    return;
  }
  ready ??= load();
  const { id, job } = event.data;
  try {
    await ready;
    const result = perform(job);
    const transfer = result instanceof Float64Array ? [result.buffer] : result && result.t ? [result.t.buffer, result.theta.buffer] : [];
    self.postMessage({ id, result }, transfer);
  } catch (err) {
    self.postMessage({ id, error: String(err?.message ?? err) });
  }
});
