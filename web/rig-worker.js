// The hardware loop's worker. It owns the serial port (or the virtual rig)
// and runs the 200 Hz loop on pacer.js's timer. It only moves bytes between
// the port and bowden_wasm and reports what the core decided: the
// controller, the observer, the state machine, every safety rule and the
// loop's pacing (when to wake, for a period or the watchdog, and what to
// skip) are Rust's RigSession and Pacing.

import init, { Due, Pacing, recordingColumns, Rig, rigAdapters, VirtualRig } from '../pkg/bowden_wasm.js';
import { Timer } from './pacer.js';

let wasmMemory = null;
const ready = init().then((exports) => {
  wasmMemory = exports.memory;
});
let rig = null;
let virtualRig = null;
let port = null;
let reader = null;
let writer = null;
const inbox = [];
let pacing = null;
const timer = new Timer();
// A run requested and waiting for the next period: its message's
// { resolve, reject }.
let startRequest = null;
let t0 = 0;
let tick = 0;
let posted = 0;
// The raw CAN console: the number of the last frame posted.
let framesPosted = -1;
let columns = [];
let closing = false;

const now = () => (performance.now() - t0) / 1000;
const post = (msg, transfer = []) => self.postMessage(msg, transfer);

/**
 * The state, with the rows recorded since the last message: one message,
 * since each wakes the page's main thread, which then competes with this
 * one for the cores.
 */
function status(extra = {}) {
  const n = rig ? rig.len : 0;
  const msg = {
    type: 'state',
    state: rig ? rig.state() : 'closed',
    // The session's own report: the calls it takes, how it stopped.
    snapshot: rig ? rig.snapshot() : null,
    stats: rig ? rig.stats() : null,
    samples: n,
    ...extra,
  };
  const frames = rig ? rig.frames(framesPosted) : [];
  if (frames.length > 0) {
    msg.frames = frames;
    framesPosted = frames[frames.length - 1].seq;
  }
  let transfer = [];
  if (n > posted) {
    const cols = Object.fromEntries(columns.map((c) => [c, rig.column(c, posted)]));
    msg.rows = { from: posted, cols };
    // Columns are copies out of wasm memory: theirs to keep.
    transfer = Object.values(cols).map((a) => a.buffer);
    posted = n;
  }
  post(msg, transfer);
}

/**
 * Writes to the port (or the virtual rig). Returns the port's promise, or
 * undefined when there is nothing to wait for (no garbage a period).
 */
function write(bytes) {
  if (!bytes) return undefined;
  if (virtualRig) {
    virtualRig.receive(bytes, now());
    return undefined;
  }
  return writer?.write(bytes).catch((err) => lost(`write failed: ${err?.message ?? err}`));
}

/** Writes what the session has to say. */
function flush() {
  return write(rig?.takeOutput());
}

function postMetrics() {
  // A jog's metrics are null: it follows the user's targets.
  post({ type: 'metrics', metrics: rig && !rig.isEmpty() ? rig.metrics() : null, jog: rig ? rig.snapshot().lastRunWasJog : false });
}

/** The device is gone: motor off is queued (and tried), the session idles. */
function lost(why) {
  if (!rig || closing) return;
  rig.disconnect(now());
  flush();
  status({ event: 'disconnected', detail: why });
}

/**
 * What has arrived by `s`: the port's bytes, or the virtual rig's. They are
 * handed over at `s`, as bowden drive hands over what it read when it woke:
 * whatever the session sends in answer goes out now, and its watchdog runs
 * from now, not from when the bytes came in.
 */
function take(s) {
  if (inbox.length) {
    for (const bytes of inbox) rig.receive(bytes, s);
    inbox.length = 0;
  }
  if (virtualRig) {
    virtualRig.advance(s);
    const back = virtualRig.takeOutput();
    if (back) rig.receive(back, s);
  }
}

/** One period, which started at `s`. */
function step(s) {
  if (!startRequest || !begin(s)) rig.tick(s);
  if (tick % 10 === 0) status({ jitter: jitterStats() });
  tick += 1;
}

/**
 * Starts the requested run at `s`, the start of this period: its t = 0.
 * Whether it started; if not, the request is refused with the session's
 * reason and the period is an ordinary one.
 */
function begin(s) {
  const { resolve, reject, jog } = startRequest;
  startRequest = null;
  try {
    if (jog) rig.startJog(s);
    else rig.start(s);
  } catch (err) {
    reject(err);
    return false;
  }
  posted = 0;
  resolve();
  return true;
}

/** A requested run that will not start: refused with `why`, or quietly. */
function cancelStart(why) {
  if (why) startRequest?.reject(new Error(why));
  else startRequest?.resolve();
  startRequest = null;
}

/** The run's period statistics, the timer's own, and the worker's wasm memory. */
function jitterStats() {
  const stats = pacing?.stats() ?? {};
  const periodMs = (rig?.periodSecs() ?? 0) * 1000;
  return {
    ...stats,
    // |period − h| in 0.5 ms bins up to 10 ms, the last holding the rest.
    histogram: pacing ? Array.from(pacing.histogram(0.5, 20)) : [],
    maxStepMs: timer.maxCallMs,
    spinShare: stats.n > 0 ? timer.waitedMs / (stats.n * periodMs) : 0,
    wasmBytes: wasmMemory?.buffer.byteLength ?? 0,
  };
}

/** Sets the timer for when the pacing says: the next period, or the watchdog. */
function loop() {
  if (!rig || !pacing || closing) return;
  timer.at(t0 + pacing.wakeAt(rig.watchdogDeadline()) * 1000, wake);
}

/** Woken at `tMs` (performance.now()): the pacing says what for. */
function wake(tMs) {
  if (!rig || !pacing || closing) return;
  const s = (tMs - t0) / 1000;
  try {
    take(s);
    const due = pacing.due(s, rig.watchdogDeadline(), rig.isRunning());
    if (due === Due.Period) step(s);
    else if (due === Due.Watchdog) rig.watch(s);
    // What the session answered, whatever the wake-up was for (as bowden
    // drive writes it after every wake-up).
    flush();
  } catch (err) {
    // The loop ends with the motor off; Connect starts a new one.
    timer.stop();
    emergency(err);
    return;
  }
  loop();
}

/** Any failure in the worker: stop the motor first, then report. */
function emergency(err) {
  cancelStart('the hardware loop failed before the run started');
  try {
    rig?.stop(now());
    rig?.disconnect(now());
    flush();
  } finally {
    post({ type: 'error', message: `the hardware loop failed: ${err?.message ?? err}; motor off was sent` });
  }
}

self.addEventListener('error', (e) => emergency(e.error ?? e.message));
self.addEventListener('unhandledrejection', (e) => emergency(e.reason));

async function readLoop() {
  try {
    for (;;) {
      const { value, done } = await reader.read();
      if (done) break;
      if (value?.length) inbox.push(value);
    }
  } catch (err) {
    // NetworkError: the device was unplugged. Other errors: the line broke.
    lost(`${err?.name ?? 'error'}: ${err?.message ?? err}`);
  }
}

async function openSerial(m) {
  const ports = await navigator.serial.getPorts();
  const wanted = m.portInfo ?? {};
  port =
    ports.find((p) => {
      const info = p.getInfo();
      return info.usbVendorId === wanted.usbVendorId && info.usbProductId === wanted.usbProductId;
    }) ?? ports[0];
  if (!port) throw new Error('no serial port was granted to this page; choose one with Connect');
  // The adapter's line, as bowden drive opens it (bowden_rig::ADAPTERS).
  const adapter = rigAdapters().find((a) => a.name === m.adapter);
  if (!adapter) throw new Error(`unknown adapter ${m.adapter}`);
  await port.open(adapter.serial);
  reader = port.readable.getReader();
  writer = port.writable.getWriter();
  port.addEventListener('disconnect', () => lost('the device was disconnected'));
  readLoop();
}

async function close() {
  closing = true;
  cancelStart('the adapter was closed before the run started');
  timer.stop();
  pacing?.free();
  pacing = null;
  // Disconnecting mid-run is an exit like any other: motor off first,
  // written before the port is let go, and the last rows to the page.
  if (rig) {
    // Stopped at the user's request, then off and closed at once.
    rig.stop(now());
    rig.disconnect(now());
    // A device that takes no more bytes cannot hold the close up for long.
    await Promise.race([flush(), new Promise((r) => setTimeout(r, 250))]);
    status();
    // The page asks for them when the run ends, too late once it is gone.
    try {
      postMetrics();
    } catch {
      // Too few samples for metrics: the page shows none.
    }
  }
  try {
    await reader?.cancel();
  } catch {
    // Already broken: nothing to cancel.
  }
  reader?.releaseLock();
  writer?.releaseLock();
  try {
    await port?.close();
  } catch {
    // A port that vanished cannot be closed.
  }
  port = reader = writer = null;
  rig?.free();
  virtualRig?.free();
  rig = virtualRig = null;
  closing = false;
  status();
}

/**
 * Requests a run (the experiment, or with `jog` a jog) at the start of the
 * next period, on the pacing's grid, so that its t = 0 and every later
 * sample are whole periods apart. Started when this message came, its first
 * period could be any fraction of h: a run one sample longer, a
 * controller's first step over the wrong h.
 */
function requestRun(jog) {
  if (!pacing) throw new Error('connect first');
  // The period statistics are the run's.
  pacing.resetStats(now());
  timer.resetStats();
  cancelStart();
  return new Promise((resolve, reject) => {
    startRequest = { resolve, reject, jog };
  });
}

const handlers = {
  async open(m) {
    await ready;
    if (rig) await close();
    columns = recordingColumns();
    rig = Rig.withOptions(m.link, m.options);
    if (m.transport === 'virtual') virtualRig = new VirtualRig(m.link, m.adapter, Number(m.options.motor_id));
    else await openSerial(m);
    t0 = performance.now();
    tick = 0;
    posted = 0;
    framesPosted = -1;
    rig.connect(now());
    flush();
    // The scenario's period; the statistics are the run's (periods while
    // torque commands are sent).
    pacing = new Pacing(rig.periodSecs(), now());
    loop();
    status({ event: 'opened' });
  },
  arm() {
    // After a run the session opens the adapter again itself.
    rig.arm(now());
    flush();
  },
  start() {
    return requestRun(false);
  },
  /** A jog: a run whose reference is the user's live target. */
  jog() {
    return requestRun(true);
  },
  /** The jog's target, degrees; the session brings it inside the limits. */
  target(m) {
    if (!rig) throw new Error('connect first');
    rig.setJogTargetDeg(Number(m.deg));
    status();
  },
  /** The jog's target moved by whole jog steps. */
  jogStep(m) {
    if (!rig) throw new Error('connect first');
    rig.stepJogTarget(Number(m.steps));
    status();
  },
  stop() {
    // A Stop before the run began: it does not begin.
    cancelStart();
    rig?.stop(now());
    flush();
    status();
  },
  close,
  csv() {
    post({ type: 'csv', text: rig ? rig.csv() : '' });
  },
  metrics: postMetrics,
  fault(m) {
    if (!virtualRig) throw new Error('faults can only be injected into the virtual rig');
    if (m.kind === 'drop') virtualRig.dropReplies(m.count ?? 5);
    else if (m.kind === 'garbage') virtualRig.injectGarbage(new Uint8Array(m.bytes ?? [0xff, 0x00, 0x13, 0x37, 0x0d, 0x07, 0xaa]));
    else if (m.kind === 'error') virtualRig.raiseErrors(m.bits ?? 0x08);
    else if (m.kind === 'unplug') {
      virtualRig.disconnect();
      lost('the virtual rig was unplugged');
    }
  },
};

self.addEventListener('message', async (e) => {
  const m = e.data;
  try {
    await handlers[m.type]?.(m);
  } catch (err) {
    // The state first, then why: the page keeps the last message on screen.
    status();
    post({ type: 'refused', request: m.type, message: err?.message ?? String(err) });
  }
});
