// The hardware loop's clock: calls `step()` every `periodMs` on a grid, in a
// worker, and keeps the statistics of the periods it produced. It decides
// nothing about the rig; `rig-worker.js` gives it the step.
//
// The schedule: the k-th period starts at grid0 + k·h, whatever the last
// took, so the loop does not drift. A period is never shorter than h: when
// one starts late (a busy core, a collection), the grid moves by the
// lateness instead of the next period being cut short, which would make two
// wrong intervals out of one for a controller and observer that assume h.
// After a stall of more than a period, the missed periods are skipped, never
// run back to back, so the loop cannot outpace the motor's replies.
//
// Waiting: a worker's timer wakes late by a varying amount (0.05 ms
// typically, more on a loaded machine), and setTimeout truncates its delay
// to whole milliseconds. The timer is asked for the last whole millisecond
// that ends at least MARGIN_MS before the period, so it fires about 0.9 ms
// early once the ~0.1 ms of work is done, and the rest is waited out: about
// a sixth of a core. Setting it a millisecond earlier measured no better:
// the longer wait was itself preempted more often.

/** Lateness under this keeps the grid: the wait's own granularity. */
export const REGRID_MS = 0.25;
export const MARGIN_MS = 0.3;
/** |period − h| is kept in bins of this width, up to BINS·BIN_MS. */
export const BIN_MS = 0.05;
const BINS = 2000;
/** How many of the longest periods are kept, with when they ended. */
export const WORST = 5;

/**
 * The next task, without the 4 ms clamp of nested timeouts. The channel is
 * made on first use: an idle one would keep a Node process alive.
 */
function messageTask() {
  let channel = null;
  let pending = null;
  return (f) => {
    if (!channel) {
      channel = new MessageChannel();
      channel.port1.onmessage = () => {
        const g = pending;
        pending = null;
        g?.();
      };
    }
    pending = f;
    channel.port2.postMessage(null);
  };
}

export class Pacer {
  /**
   * @param {object} o
   * @param {number} o.periodMs the period h
   * @param {(startMs: number) => void} o.step one period's work, given the
   *   time its period started (on the clock `now`): the grid's time, so that
   *   successive ones are never less than h − REGRID_MS apart, whatever
   *   delays the step itself. If it throws, the loop stops and the error
   *   propagates
   * @param {() => boolean} [o.measuring] whether the period that just ended
   *   counts in the statistics (default: all do)
   * @param {() => number} [o.now] a monotonic clock in ms
   * @param {(f: () => void, ms: number) => unknown} [o.setTimer]
   * @param {(id: unknown) => void} [o.clearTimer]
   * @param {(f: () => void) => void} [o.defer] run `f` as a new task
   */
  constructor({
    periodMs,
    step,
    measuring = () => true,
    now = () => performance.now(),
    // Wrapped: called as methods, the globals would throw "Illegal invocation".
    setTimer = (f, ms) => setTimeout(f, ms),
    clearTimer = (id) => clearTimeout(id),
    defer = messageTask(),
  }) {
    if (!(periodMs > 0)) throw new RangeError(`the period must be a positive number of ms, not ${periodMs}`);
    Object.assign(this, { periodMs, step, measuring, now, setTimer, clearTimer, defer });
    // Made once: a closure a period is garbage a period.
    this.onTimer = () => this.wake();
    this.onTask = () => this.arm();
    this.histogram = new Uint32Array(BINS);
    // The WORST longest periods, longest first: [ms, ended at (ms since the
    // statistics were reset)].
    this.worst = new Float64Array(2 * WORST);
    this.running = false;
    this.timer = null;
    this.resetStats();
  }

  /** Starts the grid now; the first period starts one period from now. */
  start() {
    this.stop();
    this.running = true;
    this.grid0 = this.now() + this.periodMs;
    this.tick = 0;
    this.lastStart = null;
    this.arm();
  }

  stop() {
    this.running = false;
    if (this.timer !== null) this.clearTimer(this.timer);
    this.timer = null;
  }

  resetStats() {
    this.histogram.fill(0);
    this.worst.fill(0);
    this.statsSince = this.now();
    this.count = 0;
    this.maxPeriodMs = 0;
    this.maxStepMs = 0;
    this.skipped = 0;
    this.regridded = 0;
    this.waitedMs = 0;
    this.lastStart = null;
  }

  /** Sets the timer for the next period (from a fresh task: see messageTask). */
  arm() {
    if (!this.running) return;
    const t = this.now();
    const h = this.periodMs;
    // Moves of the grid are counted with the periods: the run's only.
    const counting = this.measuring();
    let next = this.grid0 + this.tick * h;
    if (this.lastStart !== null && this.lastStart + h - next > REGRID_MS) {
      this.grid0 += this.lastStart + h - next;
      next = this.lastStart + h;
      if (counting) this.regridded += 1;
    }
    if (t - next > h) {
      const missed = Math.floor((t - next) / h);
      this.tick += missed;
      if (counting) this.skipped += missed;
      next += missed * h;
    }
    this.next = next;
    this.timer = this.setTimer(this.onTimer, Math.max(0, Math.floor(next - t - MARGIN_MS)));
  }

  wake() {
    this.timer = null;
    if (!this.running) return;
    const woke = this.now();
    let t = woke;
    while (t < this.next) t = this.now();
    const counted = this.lastStart !== null && this.measuring();
    if (counted) {
      const period = t - this.lastStart;
      this.histogram[Math.min(BINS - 1, Math.floor(Math.abs(period - this.periodMs) / BIN_MS))] += 1;
      this.count += 1;
      if (period > this.maxPeriodMs) this.maxPeriodMs = period;
      if (period > this.worst[2 * WORST - 2]) this.keepWorst(period, t - this.statsSince);
      this.waitedMs += t - woke;
    }
    this.lastStart = t;
    try {
      this.step(t);
    } catch (err) {
      // A step that fails ends the loop; the caller hears of it.
      this.stop();
      throw err;
    } finally {
      const took = this.now() - t;
      if (counted && took > this.maxStepMs) this.maxStepMs = took;
      this.tick += 1;
      if (this.running) this.defer(this.onTask);
    }
  }

  /** Puts a period among the longest, in order (no allocation). */
  keepWorst(period, at) {
    const w = this.worst;
    let i = WORST - 1;
    for (; i > 0 && w[2 * i - 2] < period; i--) {
      w[2 * i] = w[2 * i - 2];
      w[2 * i + 1] = w[2 * i - 1];
    }
    w[2 * i] = period;
    w[2 * i + 1] = at;
  }

  /** The statistics of the counted periods (p99 is null until there is one). */
  stats() {
    let seen = 0;
    let bin = 0;
    for (; bin < BINS - 1; bin++) {
      seen += this.histogram[bin];
      if (seen >= 0.99 * this.count) break;
    }
    return {
      n: this.count,
      p99Ms: this.count > 0 ? (bin + 1) * BIN_MS : null,
      maxPeriodMs: this.maxPeriodMs,
      maxStepMs: this.maxStepMs,
      skipped: this.skipped,
      regridded: this.regridded,
      spinShare: this.count > 0 ? this.waitedMs / (this.count * this.periodMs) : 0,
      // The longest periods, and when each ended, in ms since resetStats().
      worst: Array.from({ length: WORST }, (_, i) => ({ ms: this.worst[2 * i], atMs: this.worst[2 * i + 1] })).filter((p) => p.ms > 0),
    };
  }
}
