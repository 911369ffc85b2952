// The hardware loop's worker. It owns the serial port (or the virtual rig)
// and paces the 200 Hz loop on a drift-free schedule. It only moves bytes
// between the port and bowden_wasm and reports what the core decided: the
// controller, the observer, the state machine and every safety rule are the
// Rust RigSession's.

import init, { recordingColumns, Rig, VirtualRig } from '../pkg/bowden_wasm.js';

const ready = init();
let rig = null;
let virtualRig = null;
let port = null;
let reader = null;
let writer = null;
let inbox = [];
let timer = null;
let t0 = 0;
let tick = 0;
let periodMs = 5;
let lastTickMs = null;
let posted = 0;
/** |period − h| in 0.05 ms bins, and the longest period: O(1) to update. */
const BIN_MS = 0.05;
let histogram = new Uint32Array(2000);
let periodCount = 0;
let maxPeriodMs = 0;
let maxStepMs = 0;
let skipped = 0;
let columns = [];
let closing = false;

const now = () => (performance.now() - t0) / 1000;
const post = (msg) => self.postMessage(msg);

function status(extra = {}) {
  post({
    type: 'state',
    state: rig ? rig.state() : 'closed',
    stopReason: rig?.stopReason() ?? null,
    stats: rig ? rig.stats() : null,
    samples: rig ? rig.len : 0,
    ...extra,
  });
}

async function write(bytes) {
  if (!bytes) return;
  if (virtualRig) {
    virtualRig.receive(bytes, now());
    return;
  }
  try {
    await writer?.write(bytes);
  } catch (err) {
    lost(`write failed: ${err?.message ?? err}`);
  }
}

function flush() {
  const out = rig?.takeOutput();
  if (out) write(out);
}

/** The device is gone: motor off is queued (and tried), the session idles. */
function lost(why) {
  if (!rig || closing) return;
  rig.disconnect(now());
  flush();
  status({ event: 'disconnected', detail: why });
}

function step() {
  const t = performance.now();
  if (lastTickMs !== null) {
    const period = t - lastTickMs;
    const bin = Math.min(histogram.length - 1, Math.floor(Math.abs(period - periodMs) / BIN_MS));
    histogram[bin] += 1;
    periodCount += 1;
    if (period > maxPeriodMs) maxPeriodMs = period;
  }
  lastTickMs = t;
  const s = now();
  for (const { bytes, at } of inbox) rig.receive(bytes, at);
  inbox = [];
  if (virtualRig) {
    virtualRig.advance(s);
    const back = virtualRig.takeOutput();
    if (back) rig.receive(back, s);
  }
  rig.tick(s);
  flush();
  if (tick % 10 === 0) sendSamples();
  const took = performance.now() - t;
  if (took > maxStepMs) maxStepMs = took;
  tick += 1;
  // The next timer is set from a message task, not from this timer's
  // callback: chained timeouts are clamped to 4 ms after five levels of
  // nesting, and a message task starts a new chain.
  rearm.postMessage(null);
}

// Drift-free: the k-th period starts at t0 + k·h, whatever the last took.
const rearmChannel = new MessageChannel();
const rearm = rearmChannel.port2;
// A worker's timer wakes up to about a millisecond late: it is set a little
// early and the rest is waited out (about a sixth of a core while connected).
const EARLY_MS = 0.8;
rearmChannel.port1.onmessage = () => {
  if (!rig || closing) return;
  // Never catch up: after a stall (a busy core, a collection), periods that
  // were missed are skipped rather than run back to back, so the loop never
  // outpaces the motor's replies and its watchdog counts real periods.
  const late = performance.now() - (t0 + tick * periodMs);
  if (late > periodMs) {
    const missed = Math.floor(late / periodMs);
    tick += missed;
    skipped += missed;
  }
  const next = t0 + tick * periodMs;
  timer = setTimeout(() => {
    while (performance.now() < next) {
      // The period starts at `next`.
    }
    guarded();
  }, Math.max(0, next - performance.now() - EARLY_MS));
};

function sendSamples() {
  const n = rig.len;
  if (n > posted) {
    const cols = Object.fromEntries(columns.map((c) => [c, rig.column(c, posted)]));
    post({ type: 'samples', from: posted, cols }, Object.values(cols).map((a) => a.buffer));
    posted = n;
  }
  status({ jitter: jitterStats() });
}

function jitterStats() {
  if (periodCount < 2) return null;
  const target = 0.99 * periodCount;
  let seen = 0;
  let bin = 0;
  for (; bin < histogram.length; bin++) {
    seen += histogram[bin];
    if (seen >= target) break;
  }
  return { p99Ms: (bin + 1) * BIN_MS, maxPeriodMs, maxStepMs, n: periodCount, skipped };
}

function guarded() {
  try {
    step();
  } catch (err) {
    emergency(err);
  }
}

/** Any failure in the worker: stop the motor first, then report. */
function emergency(err) {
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
      if (value?.length) inbox.push({ bytes: value, at: now() });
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
  // CANable's CDC-ACM ignores the rate; the CH340 of USB-CAN-A runs at 2 Mbaud.
  const usbcana = m.adapter === 'usbcana';
  await port.open({ baudRate: usbcana ? 2000000 : 115200, stopBits: usbcana ? 2 : 1, bufferSize: 4096 });
  reader = port.readable.getReader();
  writer = port.writable.getWriter();
  port.addEventListener('disconnect', () => lost('the device was disconnected'));
  readLoop();
}

async function close() {
  closing = true;
  clearTimeout(timer);
  timer = null;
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

const handlers = {
  async open(m) {
    await ready;
    if (rig) await close();
    columns = recordingColumns();
    periodMs = m.periodMs ?? 5;
    rig = Rig.withOptions(m.link, { adapter: m.adapter, motorId: m.motorId, ...(m.limits ?? {}) });
    if (m.transport === 'virtual') virtualRig = new VirtualRig(m.link, m.adapter, m.motorId);
    else await openSerial(m);
    t0 = performance.now();
    tick = 0;
    posted = 0;
    histogram = new Uint32Array(2000);
    periodCount = 0;
    maxPeriodMs = 0;
    maxStepMs = 0;
    skipped = 0;
    lastTickMs = null;
    rig.connect(now());
    flush();
    timer = setTimeout(guarded, periodMs);
    status({ event: 'opened' });
  },
  arm() {
    // After a run the adapter is closed: open it again first.
    if (rig.state() === 'idle') rig.connect(now());
    rig.arm(now());
    flush();
  },
  start() {
    posted = 0;
    rig.start(now());
    flush();
  },
  stop() {
    rig?.stop(now());
    flush();
    status();
  },
  close,
  csv() {
    post({ type: 'csv', text: rig ? rig.csv() : '' });
  },
  metrics() {
    post({ type: 'metrics', metrics: rig && !rig.isEmpty() ? rig.metrics() : null });
  },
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
