// The benchmark's reference: the hardware loop's own timer and pacing (the
// Rust policy, through wasm) with nothing to do, in a worker of the same
// page. What it measures is this machine's and this browser's floor; the
// rig's figures beside it show what the loop's work adds. Served into the
// page by rig_bench.mjs.
import init, { Pacing } from '../pkg/bowden_wasm.js';
import { Timer } from '../web/pacer.js';

self.onmessage = async (e) => {
  await init();
  const timer = new Timer();
  const t0 = performance.now();
  const pacing = new Pacing(0.005, 0);
  const loop = () =>
    timer.at(t0 + pacing.wakeAt(undefined) * 1000, (t) => {
      pacing.due((t - t0) / 1000, undefined, true);
      loop();
    });
  loop();
  setTimeout(() => {
    timer.stop();
    const stats = pacing.stats();
    self.postMessage({ ...stats, maxStepMs: timer.maxCallMs, spinShare: stats.n > 0 ? timer.waitedMs / (stats.n * 5) : 0 });
  }, e.data.seconds * 1000);
};
