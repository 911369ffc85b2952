// The hardware panel: connect (virtual rig, Web Serial or WebUSB), arm, run, stop,
// the live plot with the simulated run drawn over it, metrics, and the
// recordings kept in IndexedDB. The worker owns the port and runs the loop;
// this file moves messages and draws. It decides nothing about the motor.

import { periodHistogram, setupCanConsole } from './rig-console.js';
import { recordingColumns, recordingCsv, Recording, Sim } from '../pkg/bowden_wasm.js';
import { envelope } from './envelope.js';
import { toDegrees } from './format.js';
import { showMetrics } from './panels.js';
import { timePlot } from './plots.js';
import { openStore } from './recording-store.js';
import { buildRigSettings } from './rig-settings.js';

const $ = (id) => document.getElementById(id);

export function setupRigPanel({ getLink, download }) {
  const worker = new Worker(new URL('./rig-worker.js', import.meta.url), { type: 'module' });
  // For the benchmark script, which reads the loop's period statistics.
  window.__bowdenRigWorker = worker;
  const columns = recordingColumns();
  const ncols = columns.length;
  const settings = buildRigSettings($('rig-panel'));
  const status = $('rig-status');
  const plot = timePlot($('plot-rig'), 'angle (deg)', [
    { label: 'θd', color: '--ref', dash: [6, 4] },
    { label: 'θ measured (rig)', color: '--theta', width: 2 },
    { label: 'θs simulated, same settings', color: '--accent', dash: [3, 3] },
  ]);
  let store = null;
  let runId = null;
  let live = null;
  let sim = null;
  let state = 'closed';
  // The session's last report (bowden_rig's Snapshot), null when closed.
  let snapshot = null;
  let connectedLink = null;
  let transport = 'virtual';
  let recordedVia = 'virtual';
  let lastStatus = null;
  let lostDetail = null;
  let lastSaid = 0;
  // What the page said when the last run ended, kept for when it closes.
  let lastStop = null;

  openStore()
    .then((s) => {
      store = s;
      return refreshList();
    })
    .catch((err) => say(`Recordings cannot be kept in this browser: ${err?.message ?? err}`, true));

  function say(text, alarm = false) {
    status.textContent = text;
    status.classList.toggle('alarm', alarm);
  }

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
  }

  function beginLive() {
    live = Object.fromEntries(columns.map((c) => [c, []]));
    plotted = { t: [], ref: [], theta: [], sim: [] };
    sim = new Sim();
    sim.loadLink(connectedLink);
    sim.run();
    simTheta = toDegrees(sim.column('theta_s_rad'));
    const simT = sim.column('t_s');
    simH = simT.length > 1 ? simT[1] - simT[0] : 0;
  }

  const DEG = 180 / Math.PI;
  let plotted = null;
  let simTheta = null;
  let simH = 0;

  /** Appends the samples not yet plotted (in degrees) and redraws. */
  function drawLive() {
    if (!live) return;
    for (let i = plotted.t.length; i < live.t_s.length; i++) {
      plotted.t.push(live.t_s[i]);
      plotted.ref.push(live.ref_rad[i] * DEG);
      plotted.theta.push(live.theta_rad[i] * DEG);
      // The simulated run at the recording's own times: a period that
      // started late moved the rig's grid, so sample i is not always at i·h.
      const j = simH > 0 ? Math.round(live.t_s[i] / simH) : -1;
      plotted.sim.push(j >= 0 && j < simTheta.length ? simTheta[j] : null);
    }
    const series = [plotted.ref, plotted.theta, plotted.sim];
    // While the loop runs, two points a pixel: the same picture, for a
    // fraction of the drawing on the cores the loop shares.
    plot.setData(state === 'running' ? envelope(plotted.t, series, Math.max(100, Math.round(plot.width))) : [plotted.t, ...series]);
    $('plot-rig').dataset.points = String(plotted.t.length);
  }

  // The plot redraws at most 4 times a second and the store takes a batch
  // 4 times a second: the page's main thread shares two cores with the loop.
  let drawQueued = false;
  let pending = [];
  let saveTimer = null;

  function queueDraw() {
    if (drawQueued) return;
    drawQueued = true;
    setTimeout(() => {
      drawQueued = false;
      drawLive();
    }, 250);
  }

  /**
   * Stores the rows received since the last save. `leaving`: the page is
   * going away, so they are stashed synchronously too (recording-store.js).
   */
  function save({ leaving = false } = {}) {
    clearTimeout(saveTimer);
    saveTimer = null;
    if (!store || runId === null) return Promise.resolve();
    let stored = Promise.resolve();
    if (pending.length > 0) {
      const rows = Float64Array.from(pending.flat());
      pending = [];
      stored = store
        .append(runId, rows, ncols)
        .catch((err) => say(`The recording could not be stored in this browser: ${err?.message ?? err}. This page keeps the rows and tries again with the next ones and when it closes.`, true));
    }
    // After append: the stash holds every batch not committed yet.
    if (leaving) store.stash(runId);
    return stored;
  }

  function onSamples({ from, cols }) {
    if (!live) beginLive();
    const n = cols[columns[0]].length;
    for (const c of columns) for (const v of cols[c]) live[c].push(v);
    for (let i = 0; i < n; i++) pending.push(columns.map((c) => cols[c][i]));
    if (saveTimer === null) saveTimer = setTimeout(save, 250);
    queueDraw();
    $('rig-panel').dataset.samples = String(from + n);
  }

  function onState(m) {
    if (m.frames) canConsole.add(m.frames);
    if (m.jitter?.histogram) periodHistogram(m.jitter);
    const before = state;
    state = m.state;
    snapshot = m.snapshot;
    lastStatus = m;
    const stop = snapshot?.stop;
    buttons();
    const jitter = m.jitter?.n > 0 ? `, period jitter p99 ${m.jitter.p99Ms.toFixed(2)} ms (max period ${m.jitter.maxPeriodMs.toFixed(1)} ms)` : '';
    const stats = m.stats ? `; ${m.stats.replies} replies, ${m.stats.garbage_bytes} garbage bytes` : '';
    if (m.event === 'disconnected') lostDetail = m.detail;
    if (m.event === 'opened' && m.setup) $('rig-panel').dataset.setup = m.setup;
    if (state === 'running') lastStop = null;
    if (m.event === 'disconnected' || (state === 'idle' && stop?.kind === 'disconnect')) {
      lastStop = { text: `The device disconnected (${lostDetail ?? 'unknown cause'}). Motor off was sent; the session is idle. The recording (${m.samples} samples) is kept.`, alarm: true };
      say(lastStop.text, true);
    } else if (stop && state === 'idle') {
      lastStop = { text: `Stopped: ${stop.reason}. Motor off was sent. ${m.samples} samples recorded${stats}.`, alarm: stop.kind === 'fault' };
      say(lastStop.text, lastStop.alarm);
    } else if (state === 'closed' && before !== 'closed' && lastStop) {
      // How the last run ended stays on screen.
      say(`${lastStop.text} The adapter is closed.`, lastStop.alarm);
    } else if (before !== state || performance.now() - lastSaid > 500) {
      // Routine updates at 2 Hz: every repaint of the page costs the loop's
      // two cores something.
      lastSaid = performance.now();
      say(`State: ${state}${state === 'running' ? ` (${m.samples} samples)` : ''}${stats}${jitter}.`);
    }
    if (before === 'running' && state !== 'running') {
      drawLive();
      worker.postMessage({ type: 'metrics' });
      save().then(refreshList);
    }
  }

  worker.addEventListener('message', (e) => {
    const m = e.data;
    if (m.type === 'state') {
      // New rows first: the state that comes with them may end the run.
      if (m.rows) onSamples(m.rows);
      onState(m);
    }
    else if (m.type === 'metrics' && m.metrics) showMetrics($('rig-metrics'), m.metrics);
    else if (m.type === 'csv') download('bowden-rig-run.csv', m.text, 'text/csv');
    else if (m.type === 'refused') say(`Refused (${m.request}): ${m.message}`, true);
    else if (m.type === 'error') say(m.message, true);
  });
  worker.addEventListener('error', (e) => {
    say(`The hardware worker failed: ${e.message}. Motor off was requested.`, true);
    worker.postMessage({ type: 'stop' });
  });

  async function connect() {
    lostDetail = null;
    transport = $('rig-transport').value;
    const adapter = settings.adapter();
    connectedLink = getLink();
    const msg = { type: 'open', link: connectedLink, options: settings.values(), adapter: adapter.name };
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
      Object.assign(msg, { transport: 'usb', usbInfo: { vendorId: device.vendorId, productId: device.productId } });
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
    worker.postMessage(msg);
  }

  async function run() {
    runId = store ? await store.begin({ link: connectedLink, transport: recordedVia }) : null;
    beginLive();
    worker.postMessage({ type: 'start' });
  }

  const stop = () => worker.postMessage({ type: 'stop' });
  const canConsole = setupCanConsole(download);

  $('rig-connect').addEventListener('click', connect);
  $('rig-disconnect').addEventListener('click', () => worker.postMessage({ type: 'close' }));
  $('rig-arm').addEventListener('click', () => worker.postMessage({ type: 'arm' }));
  $('rig-run').addEventListener('click', run);
  $('rig-stop').addEventListener('click', stop);
  for (const b of document.querySelectorAll('[data-fault]')) {
    b.addEventListener('click', () => worker.postMessage({ type: 'fault', kind: b.dataset.fault }));
  }
  // The motor goes off whenever the page cannot watch it.
  document.addEventListener('keydown', (e) => {
    if (e.key === 'Escape') stop();
  });
  // Hidden is the last event a closing mobile page is sure to get.
  document.addEventListener('visibilitychange', () => {
    if (document.visibilityState !== 'hidden') return;
    stop();
    save({ leaving: true });
  });
  window.addEventListener('pagehide', () => {
    stop();
    save({ leaving: true });
  });

  async function refreshList() {
    if (!store) return;
    const list = $('rig-recordings');
    list.replaceChildren();
    for (const run of await store.list()) {
      const li = document.createElement('li');
      li.textContent = `#${run.id} · ${run.started.replace('T', ' ').slice(0, 19)} · ${run.samples} samples · ${run.transport}`;
      const show = button('Show', async () => {
        showRecording(Recording.fromRows(await store.rows(run.id)), run.link);
      });
      const csv = button('CSV', async () => download(`bowden-rig-run-${run.id}.csv`, recordingCsv(await store.rows(run.id)), 'text/csv'));
      const del = button('Delete', async () => {
        await store.remove(run.id);
        refreshList();
      });
      li.append(show, csv, del);
      list.append(li);
    }
  }

  function button(text, onClick) {
    const b = document.createElement('button');
    b.type = 'button';
    b.className = 'secondary';
    b.textContent = text;
    b.addEventListener('click', onClick);
    return b;
  }

  function showRecording(rec, link) {
    connectedLink = link;
    beginLive();
    live = Object.fromEntries(columns.map((c) => [c, Array.from(rec.column(c))]));
    drawLive();
    showMetrics($('rig-metrics'), rec.metrics(link));
    rec.free();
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
  return { worker, get lastStatus() { return lastStatus; } };
}
