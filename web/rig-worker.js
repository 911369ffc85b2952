// The hardware loop's worker. It owns the serial port, the WebUSB device
// (a candleLight, gs_usb) or the virtual rig, and runs the 200 Hz loop on
// pacer.js's timer. It only moves bytes between
// the port and bowden_wasm and reports what the core decided: the
// controller, the observer, the state machine, every safety rule and the
// loop's pacing (when to wake, for a period or the watchdog, and what to
// skip) are Rust's RigSession and Pacing.

import init, { Due, GsUsbSetup, Pacing, recordingColumns, Rig, rigAdapters, VirtualRig } from '../pkg/bowden_wasm.js';
import { Timer } from './pacer.js';

let wasmMemory = null;
// The page's compiled core, when its first message hands one over
// (compute-pool.js's startWorker). It is instantiated at the first open, not
// at the page's load: a page that never connects a rig pays nothing here.
let wasmModule = null;
let ready = null;
// A core that failed to load is tried again at the next open.
const loadCore = () =>
  (ready ??= init(wasmModule ? { module_or_path: wasmModule } : undefined).then(
    (exports) => {
      wasmMemory = exports.memory;
    },
    (err) => {
      ready = null;
      throw new Error(`the hardware worker could not load the core: ${err?.message ?? err}`);
    },
  ));
let rig = null;
let virtualRig = null;
let port = null;
let reader = null;
let writer = null;
// The WebUSB device and its gs_usb set-up (bowden_rig::gsusb::GsUsbSetup).
let usb = null;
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
// The loss of this connection's device was reported (lost() says it once).
let lostReported = false;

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
  if (usb) return usbWrite(bytes);
  return writer?.write(bytes).catch((err) => lost(`write failed: ${err?.message ?? err}`));
}

const TIMEOUT = Symbol('timeout');

/** `promise`, or a rejection with TIMEOUT after `ms`: every USB transfer but IN is bounded. */
function bounded(promise, ms) {
  let timer;
  const late = new Promise((_, reject) => {
    timer = setTimeout(() => reject(TIMEOUT), ms);
  });
  return Promise.race([promise, late]).finally(() => clearTimeout(timer));
}

/**
 * Bulk OUT: one transfer per host frame, the size Rust gives
 * (Rig.outTransferLen), each bounded in time. A stall is cleared and is a
 * fault; a transfer that does not complete in time is a fault too.
 */
function usbWrite(bytes) {
  const n = rig?.outTransferLen() ?? bytes.length;
  const sends = [];
  for (let i = 0; i < bytes.length; i += n) sends.push(usbOut(bytes.slice(i, i + n)));
  return Promise.all(sends);
}

async function usbOut(chunk) {
  const { device, setup } = usb;
  const ep = setup.endpointOut;
  let result;
  try {
    result = await bounded(device.transferOut(ep, chunk), setup.bulkOutTimeoutMs);
  } catch (err) {
    if (err === TIMEOUT) linkFault('timeout', ep, false, setup.bulkOutTimeoutMs);
    else lost(`USB write failed: ${err?.name ?? 'error'}: ${err?.message ?? err}`);
    return;
  }
  if (result.status === 'stall') {
    await bounded(device.clearHalt('out', ep), setup.controlTimeoutMs).catch(() => {});
    linkFault('stall', ep, false);
  }
}

/** A USB transfer failed: the session faults and sends motor off. */
function linkFault(kind, endpoint, inbound, ms = 0) {
  if (!rig || closing) return;
  rig.linkFault(kind, endpoint, inbound, ms, now());
  flush();
  status();
}

/**
 * Bulk IN: one transfer at a time, each handed to the session whole (a
 * transfer is one or more whole host frames). Not bounded in time: silence
 * is the watchdog's business, and a WebUSB transfer cannot be cancelled.
 */
async function usbReadLoop() {
  const current = usb;
  const { device, setup } = current;
  // This open's loop: it runs until closeUsb() lets this device go (not
  // merely until close() begins, which still reads the echoes of motor
  // off), and never feeds a later session.
  while (usb === current && current.reading) {
    let result;
    try {
      result = await device.transferIn(setup.endpointIn, setup.inTransferLen);
    } catch (err) {
      // NotFoundError: the device was unplugged; AbortError: it was closed.
      if (usb === current && current.reading) lost(`${err?.name ?? 'error'}: ${err?.message ?? err}`);
      return;
    }
    if (usb !== current) return;
    if (result.status === 'stall') {
      await bounded(device.clearHalt('in', setup.endpointIn), setup.controlTimeoutMs).catch(() => {});
      linkFault('stall', setup.endpointIn, true);
    } else if (result.data?.byteLength) {
      inbox.push(new Uint8Array(result.data.buffer, result.data.byteOffset, result.data.byteLength));
      arrived();
    }
  }
}

/**
 * Runs the gs_usb set-up: each control transfer Rust plans, through
 * `control(t)` (WebUSB's, or the virtual rig's), its answer back to Rust,
 * which plans the next or throws why the device cannot be used.
 */
async function runSetup(setup, control) {
  for (let t = setup.first(); t; ) {
    let status;
    let data;
    try {
      ({ status, data } = await bounded(control(t), setup.controlTimeoutMs));
    } catch (err) {
      status = err === TIMEOUT ? `no answer in ${setup.controlTimeoutMs} ms` : `${err?.name ?? 'error'}: ${err?.message ?? err}`;
    }
    t = setup.next(status, data);
  }
}

/** One control transfer over WebUSB: `{status, data}`. */
async function usbControl(device, interfaceNumber, t) {
  const params = { requestType: 'vendor', recipient: 'interface', request: t.request, value: t.value, index: t.index };
  if (t.direction === 'out') {
    const r = await device.controlTransferOut(params, new Uint8Array(t.data));
    return { status: r.status };
  }
  const r = await device.controlTransferIn(params, t.length);
  return { status: r.status, data: r.data ? new Uint8Array(r.data.buffer, r.data.byteOffset, r.data.byteLength) : undefined };
}

/** WebUSB's description of the device's interfaces, for Rust to judge. */
function describeInterfaces(device) {
  return (device.configuration?.interfaces ?? []).map((i) => ({
    number: i.interfaceNumber,
    class: i.alternate.interfaceClass,
    endpoints: i.alternate.endpoints.map((e) => ({ number: e.endpointNumber, direction: e.direction, type: e.type })),
  }));
}

async function openUsb(m) {
  const devices = await navigator.usb.getDevices();
  const wanted = m.usbInfo ?? {};
  // The device the user chose, by its ids and its serial number: with two
  // adapters (two rigs) granted, never the other one.
  const device = devices.find(
    (d) => d.vendorId === wanted.vendorId && d.productId === wanted.productId && (d.serialNumber ?? null) === (wanted.serialNumber ?? null),
  );
  if (!device) throw new Error('the USB device chosen is no longer granted to this page or is unplugged; choose it again with Connect');
  await device.open();
  try {
    if (device.configuration === null) await device.selectConfiguration(1);
    const setup = rig.gsUsbSetup(describeInterfaces(device));
    try {
      await device.claimInterface(setup.interfaceNumber);
    } catch (err) {
      throw new Error(GsUsbSetup.claimRefused(err?.message ?? String(err)));
    }
    await runSetup(setup, (t) => usbControl(device, setup.interfaceNumber, t));
    usb = { device, setup, reading: true };
  } catch (err) {
    await bounded(device.close(), 1000).catch(() => {});
    throw err;
  }
  navigator.usb.addEventListener('disconnect', onUsbDisconnect);
  usbReadLoop();
  return usb.setup.summary();
}

function onUsbDisconnect(e) {
  if (usb && e.device === usb.device) lost('the device was disconnected');
}

/** The virtual rig behind gs_usb: the same set-up, through its control endpoint. */
async function configureVirtual() {
  const setup = rig.gsUsbSetup([
    { number: 0, class: 0xff, endpoints: [{ number: 1, direction: 'in', type: 'bulk' }, { number: 2, direction: 'out', type: 'bulk' }] },
  ]);
  await runSetup(setup, async (t) => {
    try {
      return { status: 'ok', data: virtualRig.control(t.direction, t.request, new Uint8Array(t.data), t.length, now()) };
    } catch {
      return { status: 'stall' };
    }
  });
  const summary = setup.summary();
  setup.free();
  return summary;
}

/**
 * How long closing waits for the adapter to echo what it was sent (motor
 * off) before it resets the channel, ms: an OUT transfer's completion only
 * says the adapter took the frame, and MODE reset could drop it before it
 * reached the bus.
 */
const ECHO_WAIT_MS = 50;

/** Resets the gs_usb channel, lets the interface and the device go. */
async function closeUsb() {
  const current = usb;
  const { device, setup } = current;
  navigator.usb.removeEventListener('disconnect', onUsbDisconnect);
  const until = performance.now() + ECHO_WAIT_MS;
  while (rig && rig.txInFlight() > 0 && performance.now() < until) {
    await new Promise((r) => setTimeout(r, 2));
    for (const bytes of inbox.splice(0)) rig.receive(bytes, now());
  }
  current.reading = false;
  usb = null;
  inbox.length = 0;
  try {
    await bounded(usbControl(device, setup.interfaceNumber, setup.reset()), setup.controlTimeoutMs);
    await bounded(device.releaseInterface(setup.interfaceNumber), setup.controlTimeoutMs);
  } catch {
    // An unplugged device takes no more requests.
  }
  await bounded(device.close(), setup.controlTimeoutMs).catch(() => {});
  setup.free();
}

/** Writes what the session has to say. */
function flush() {
  return write(rig?.takeOutput());
}

function postMetrics() {
  // A jog's metrics are null: it follows the user's targets.
  post({ type: 'metrics', metrics: rig && !rig.isEmpty() ? rig.metrics() : null, jog: rig ? rig.snapshot().lastRunWasJog : false });
}

/**
 * The device is gone: motor off is queued (and tried), the session idles.
 * Said once: an unplug reaches the worker as the disconnect event and as
 * failed transfers both ways.
 */
function lost(why) {
  if (!rig || closing || lostReported) return;
  lostReported = true;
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

/**
 * Bytes came in while a period waits for its fresh read (angle_read
 * fresh): they go to the session at once, and the period's command goes
 * out now rather than at the next wake-up, which is then the next period.
 */
function arrived() {
  if (!rig || !pacing || closing || !rig.awaitingRead()) return;
  const s = now();
  guarded(() => {
    take(s);
    flush();
  });
}

/** Sets the timer for when the pacing says: the next period, a fresh read's deadline, or the watchdog. */
function loop() {
  if (!rig || !pacing || closing) return;
  timer.at(t0 + pacing.wakeAt(rig.wakeDeadline()) * 1000, wake);
}

/**
 * Runs one turn of the loop, then sets the timer again; if the turn
 * throws, the loop ends with the motor off, and Connect starts a new one.
 */
function guarded(turn) {
  try {
    turn();
  } catch (err) {
    timer.stop();
    emergency(err);
    return;
  }
  loop();
}

/** Woken at `tMs` (performance.now()): the pacing says what for. */
function wake(tMs) {
  if (!rig || !pacing || closing) return;
  const s = (tMs - t0) / 1000;
  guarded(() => {
    take(s);
    const due = pacing.due(s, rig.wakeDeadline(), rig.isRunning());
    if (due === Due.Period) step(s);
    else if (due === Due.Watchdog) rig.watch(s);
    // What the session answered, whatever the wake-up was for (as bowden
    // drive writes it after every wake-up).
    flush();
    // The virtual rig answers a fresh read within the write: the period's
    // command goes out now. A port's answer comes through arrived().
    if (virtualRig && rig.awaitingRead()) {
      take(s);
      flush();
    }
  });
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
      if (value?.length) {
        inbox.push(value);
        arrived();
      }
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
  if (!adapter.serial) throw new Error(`${adapter.label} is a USB device, not a serial port: choose it with Connect, which asks for USB devices`);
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
  if (usb) await closeUsb();
  rig?.free();
  virtualRig?.free();
  rig = virtualRig = null;
  // Nothing read for this connection reaches the next.
  inbox.length = 0;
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
    await loadCore();
    if (rig) await close();
    columns = recordingColumns();
    rig = Rig.withOptions(m.link, m.options);
    lostReported = false;
    t0 = performance.now();
    const usbAdapter = rigAdapters().find((a) => a.name === m.adapter)?.link === 'usb';
    let setupSummary = null;
    try {
      if (m.transport === 'virtual') {
        virtualRig = new VirtualRig(m.link, m.adapter, Number(m.options.motor_id));
        if (usbAdapter) setupSummary = await configureVirtual();
      } else if (m.transport === 'usb') setupSummary = await openUsb(m);
      else await openSerial(m);
    } catch (err) {
      // Nothing reached the motor: the channel never opened. The page is
      // back where it was before Connect.
      await close();
      throw err;
    }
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
    status({ event: 'opened', setup: setupSummary });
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
  if (m.wasmModule) {
    wasmModule = m.wasmModule;
    return;
  }
  try {
    await handlers[m.type]?.(m);
  } catch (err) {
    // The state first, then why: the page keeps the last message on screen.
    status();
    post({ type: 'refused', request: m.type, message: err?.message ?? String(err) });
  }
});

// Every module of this worker has loaded: from here on an `error` event is
// an exception in a live worker, not a script that never ran (rig-panel.js).
post({ type: 'loaded' });
