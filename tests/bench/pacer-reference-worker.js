// The benchmark's reference: the hardware loop's own Pacer with nothing to
// do, in a worker of the same page. What it measures is this machine's and
// this browser's floor; the rig's figures beside it show what the loop's
// work adds. Served into the page by rig_bench.mjs.
import { Pacer } from '../web/pacer.js';

self.onmessage = (e) => {
  const pacer = new Pacer({ periodMs: 5, step() {} });
  pacer.start();
  setTimeout(() => {
    pacer.stop();
    self.postMessage(pacer.stats());
  }, e.data.seconds * 1000);
};
