// The hardware panel: connect (virtual rig, Web Serial or WebUSB), arm, run
// or jog, stop. The worker owns the port and runs the loop; the session's
// snapshot says which calls it takes. This file wires the panel's parts
// together: the live plot (rig-live.js), the status line (rig-status.js),
// the jog (rig-jog.js), the stored recordings (rig-recordings.js), the
// settings (rig-settings.js) and the CAN console and period histogram
// (rig-console.js). It decides nothing about the motor.

import { periodHistogram, setupCanConsole } from './rig-console.js';
import { recordingColumns, Recording } from '../pkg/bowden_wasm.js';
import { showMetrics } from './panels.js';
import { startWorker } from './compute-pool.js';
import { rigJog } from './rig-jog.js';
import { livePlot } from './rig-live.js';
import { rigRecordings } from './rig-recordings.js';
import { buildRigSettings } from './rig-settings.js';
import { rigStatus } from './rig-status.js';

const $ = (id) => document.getElementById(id);

/**
 * `core` is the page's compiled wasm (a WebAssembly.Module), handed to the
 * worker; `getLink()` is the page's link, `download(name, text, type)` saves
 * a file, `identify(name, csv, link)` adds a stored recording to the
 * identification panel.
 */
export function setupRigPanel({ core = null, getLink, download, identify }) {
  // The worker starts after the page's start-up (warm(), below) or at the
  // first Connect, whichever comes first: started with the page, its
  // modules and the core's instance competed with the first frames for the
  // machine's cores. Before it there is no device, so nothing else is sent.
  let worker = null;
  // Whether a Connect waits on the worker in hand (it has not loaded yet).
  let openWaiting = false;
  const send = (msg) => {
    if (!worker && msg.type !== 'open') return;
    if (msg.type === 'open') openWaiting = true;
    (worker ??= startRigWorker()).postMessage(msg);
  };
  const columns = recordingColumns();
  const settings = buildRigSettings($('rig-panel'));
  const statusEl = $('rig-status');
  const say = (text, alarm = false) => {
    statusEl.textContent = text;
    statusEl.classList.toggle('alarm', alarm);
  };
  const plot = livePlot($('plot-rig'), columns);
  const status = rigStatus(say);
  const jog = rigJog(send, () => begin('jog'));
  const canConsole = setupCanConsole(download);
  const recordings = rigRecordings({ list: $('rig-recordings'), ncols: columns.length, say, show: showRecording, download, identify });
  let state = 'closed';
  // The session's last report (bowden_rig's Snapshot), null when closed.
  let snapshot = null;
  let connectedLink = null;
  let connectedAngleRead = null;
  let transport = 'virtual';
  let recordedVia = 'virtual';
  let lastStatus = null;

  /** Renders the session's snapshot: the calls it takes now, how it stopped. */
  function buttons() {
    const open = state !== 'closed';
    const can = snapshot?.actions ?? {};
    $('rig-connect').disabled = open;
    $('rig-disconnect').disabled = !open;
    $('rig-arm').disabled = !can.arm;
    $('rig-run').disabled = !can.start;
    // STOP is there whenever a device is connected, whatever the session
    // does: it sends motor off (Escape does the same).
    $('rig-stop').disabled = !open && !can.stop;
    $('rig-faults').hidden = !(open && transport === 'virtual');
    $('rig-panel').dataset.state = state;
    $('rig-panel').dataset.stopKind = snapshot?.stop?.kind ?? '';
    jog.render(snapshot);
  }

  function onSamples({ from, cols }) {
    plot.add(cols);
    const n = cols[columns[0]].length;
    const rows = [];
    for (let i = 0; i < n; i++) rows.push(columns.map((c) => cols[c][i]));
    recordings.add(rows);
    plot.queueDraw();
    $('rig-panel').dataset.samples = String(from + n);
  }

  function onState(m) {
    if (m.frames) canConsole.add(m.frames);
    if (m.jitter?.histogram) periodHistogram(m.jitter);
    const before = state;
    state = m.state;
    snapshot = m.snapshot;
    lastStatus = m;
    plot.running = state === 'running';
    buttons();
    if (m.event === 'opened' && m.setup) $('rig-panel').dataset.setup = m.setup;
    status.update(m, before);
    if (before === 'running' && state !== 'running') {
      plot.draw();
      send({ type: 'metrics' });
      recordings.finish();
    }
  }

  function startRigWorker() {
    const w = startWorker(new URL('./rig-worker.js', import.meta.url), core);
    // For the benchmark script, which reads the loop's period statistics.
    window.__bowdenRigWorker = w;
    // A script that did not load (a network or server failure) sends a
    // plain Event before the worker's 'loaded': that worker never ran,
    // holds no port and will never answer, so it is dropped, and the next
    // Connect starts another (silently for an early start, warm(), that
    // nobody waited on). An exception sends an ErrorEvent, perhaps ahead of
    // a live worker's queued 'loaded' (two task sources, no order between
    // them): that worker may hold a port, so it is asked to stop the motor.
    let loaded = false;
    w.addEventListener('message', (e) => {
      if (e.data?.type === 'loaded') loaded = true;
      else onMessage(e);
    });
    w.addEventListener('error', (e) => {
      if (!loaded && !(e instanceof ErrorEvent)) {
        e.preventDefault();
        w.terminate();
        if (worker !== w) return;
        worker = null;
        window.__bowdenRigWorker = null;
        if (openWaiting) {
          openWaiting = false;
          say('The hardware worker (rig-worker.js) did not load: the page could not fetch or run it. Nothing was opened; Connect tries again.', true);
        }
        return;
      }
      say(`The hardware worker failed: ${e.message}. Motor off was requested.`, true);
      send({ type: 'stop' });
    });
    return w;
  }

  function onMessage(e) {
    const m = e.data;
    openWaiting = false;
    if (m.type === 'state') {
      // New rows first: the state that comes with them may end the run.
      if (m.rows) onSamples(m.rows);
      onState(m);
      // No metrics (a session already gone): the last ones stay.
    } else if (m.type === 'metrics' && (m.metrics || m.jog)) showRunMetrics(m.metrics, m.jog);
    else if (m.type === 'csv') download('bowden-rig-run.csv', m.text, 'text/csv');
    else if (m.type === 'refused') say(`Refused (${m.request}): ${m.message}`, true);
    else if (m.type === 'error') say(m.message, true);
  }

  async function connect() {
    status.reset();
    transport = $('rig-transport').value;
    const adapter = settings.adapter();
    connectedLink = getLink();
    const options = settings.values();
    // How the runs of this connection read their angle: their stored rows
    // export it in the CSV's first line, for the identifier.
    connectedAngleRead = options.angle_read;
    const msg = { type: 'open', link: connectedLink, options, adapter: adapter.name };
    if (transport === 'virtual') {
      msg.transport = 'virtual';
    } else if (adapter.link === 'usb') {
      // A candleLight is no serial port: WebUSB. The page asks for the
      // device on this click; the worker opens it through getDevices().
      if (!('usb' in navigator)) {
        say('This browser has no WebUSB (use Chrome, Edge or Opera on a desktop, from localhost or https). The virtual rig works everywhere.', true);
        return;
      }
      let device;
      try {
        const filters = transport === 'serial' ? adapter.usb_ids.map((u) => ({ vendorId: u.usbVendorId, productId: u.usbProductId })) : [];
        device = await navigator.usb.requestDevice({ filters });
      } catch (err) {
        say(`No USB device chosen (${err?.message ?? err}).`);
        return;
      }
      Object.assign(msg, { transport: 'usb', usbInfo: { vendorId: device.vendorId, productId: device.productId, serialNumber: device.serialNumber ?? null } });
    } else {
      if (!('serial' in navigator)) {
        say('This browser has no Web Serial (use Chrome or Edge on a desktop, from localhost or https). The virtual rig works everywhere.', true);
        return;
      }
      let port;
      try {
        // The chooser lists the adapter's USB ids, or every port.
        port = await navigator.serial.requestPort({ filters: transport === 'serial' ? adapter.usb_ids : [] });
      } catch (err) {
        say(`No port chosen (${err?.message ?? err}).`);
        return;
      }
      Object.assign(msg, { transport: 'serial', portInfo: port.getInfo() });
    }
    // What the recordings list says the run went through.
    recordedVia = msg.transport;
    say('Connecting…');
    send(msg);
  }

  /** Starts a recorded run: the experiment, or (`jog`) a jog. */
  async function begin(type) {
    const isJog = type === 'jog';
    await recordings.begin({ link: connectedLink, transport: recordedVia, jog: isJog, angleRead: connectedAngleRead });
    plot.begin(connectedLink, { jog: isJog });
    send({ type });
  }

  const stop = () => send({ type: 'stop' });

  $('rig-connect').addEventListener('click', connect);
  $('rig-disconnect').addEventListener('click', () => send({ type: 'close' }));
  $('rig-arm').addEventListener('click', () => send({ type: 'arm' }));
  $('rig-run').addEventListener('click', () => begin('start'));
  $('rig-stop').addEventListener('click', stop);
  for (const b of document.querySelectorAll('[data-fault]')) {
    b.addEventListener('click', () => send({ type: 'fault', kind: b.dataset.fault }));
  }
  // The motor goes off whenever the page cannot watch it.
  document.addEventListener('keydown', (e) => {
    if (e.key === 'Escape') stop();
  });
  // Hidden is the last event a closing mobile page is sure to get.
  document.addEventListener('visibilitychange', () => {
    if (document.visibilityState !== 'hidden') return;
    stop();
    recordings.save({ leaving: true });
  });
  window.addEventListener('pagehide', () => {
    stop();
    recordings.save({ leaving: true });
  });

  /** The run's Table I metrics; a jog has none: it follows the user's targets. */
  function showRunMetrics(metrics, isJog) {
    const host = $('rig-metrics');
    if (isJog) {
      const row = document.createElement('div');
      const dt = document.createElement('dt');
      const dd = document.createElement('dd');
      dt.textContent = 'Table I metrics';
      dd.textContent = 'none: a jog follows your targets, not an experiment';
      dd.dataset.metric = 'jog';
      row.append(dt, dd);
      host.replaceChildren(row);
    } else showMetrics(host, metrics);
  }

  function showRecording(rec, link, meta = {}) {
    connectedLink = link;
    try {
      plot.show(link, Object.fromEntries(columns.map((c) => [c, Array.from(rec.column(c))])), { jog: Boolean(meta.jog) });
      showRunMetrics(meta.jog ? null : rec.metrics(link), meta.jog);
    } finally {
      rec.free();
    }
  }

  $('rig-open').addEventListener('change', async (e) => {
    const file = e.target.files?.[0];
    if (!file) return;
    try {
      showRecording(Recording.fromCsv(await file.text()), getLink());
      say(`Reopened ${file.name}.`);
    } catch (err) {
      say(`${file.name}: ${err?.message ?? err}`, true);
    }
  });

  buttons();
  return {
    /** Starts the worker now, if no Connect has yet. */
    warm() {
      worker ??= startRigWorker();
    },
    get worker() {
      return worker;
    },
    get lastStatus() {
      return lastStatus;
    },
  };
}
