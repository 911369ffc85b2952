// The hardware loop's timer: calls a function at a time it is given, in a
// worker, as exactly as a browser's timers allow. It holds no rule: when the
// loop wakes, and what for (a period, the watchdog, skipping what a stall
// missed), is bowden_rig's Pacing, through wasm (rig-worker.js asks it).
//
// Waiting: a worker's timer wakes late by a varying amount (0.05 ms
// typically, more on a loaded machine), and setTimeout truncates its delay
// to whole milliseconds. The timer is asked for the last whole millisecond
// that ends at least MARGIN_MS before the time, so it fires about 0.9 ms
// early once the ~0.1 ms of work is done, and the rest is waited out: about
// a sixth of a core at 200 Hz. Setting it a millisecond earlier measured no
// better: the longer wait was itself preempted more often.

export const MARGIN_MS = 0.3;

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

export class Timer {
  /**
   * @param {object} [o]
   * @param {() => number} [o.now] a monotonic clock in ms
   * @param {(f: () => void, ms: number) => unknown} [o.setTimer]
   * @param {(id: unknown) => void} [o.clearTimer]
   * @param {(f: () => void) => void} [o.defer] run `f` as a new task
   */
  constructor({
    now = () => performance.now(),
    // Wrapped: called as methods, the globals would throw "Illegal invocation".
    setTimer = (f, ms) => setTimeout(f, ms),
    clearTimer = (id) => clearTimeout(id),
    defer = messageTask(),
  } = {}) {
    Object.assign(this, { now, setTimer, clearTimer, defer });
    this.timer = null;
    this.pending = null;
    this.onTimer = () => this.fire();
    this.resetStats();
  }

  /**
   * Calls `f(t)`, from a fresh task, with the first reading `t` of the clock
   * that is at or after `atMs`. Replaces a call not yet made. If `f` throws,
   * the error propagates.
   */
  at(atMs, f) {
    this.stop();
    const p = { atMs, f };
    this.pending = p;
    this.defer(() => {
      if (this.pending !== p) return;
      this.timer = this.setTimer(this.onTimer, Math.max(0, Math.floor(atMs - this.now() - MARGIN_MS)));
    });
  }

  stop() {
    if (this.timer !== null) this.clearTimer(this.timer);
    this.timer = null;
    this.pending = null;
  }

  fire() {
    this.timer = null;
    const p = this.pending;
    this.pending = null;
    if (!p) return;
    const woke = this.now();
    let t = woke;
    while (t < p.atMs) t = this.now();
    this.calls += 1;
    this.waitedMs += t - woke;
    try {
      p.f(t);
    } finally {
      const took = this.now() - t;
      if (took > this.maxCallMs) this.maxCallMs = took;
    }
  }

  /** How long it waited out its margin, and its longest call, since the last reset. */
  resetStats() {
    this.calls = 0;
    this.waitedMs = 0;
    this.maxCallMs = 0;
  }
}
