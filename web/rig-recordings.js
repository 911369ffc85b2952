// The hardware panel's recordings kept in this browser (IndexedDB, through
// recording-store.js): the rows of the run in progress stored in batches
// four times a second (and stashed synchronously when the page goes away),
// and the list of stored runs with Show, CSV and Delete.

import { recordingCsv, Recording } from '../pkg/bowden_wasm.js';
import { openStore } from './recording-store.js';

/**
 * The store behind `list` (a <ul>). `say(text, alarm)` reports problems;
 * `show(recording, link)` displays a stored run; `download(name, text,
 * type)` saves a file; `identify(name, csv, link)` hands a stored run to
 * the identification panel.
 */
export function rigRecordings({ list, ncols, say, show, download, identify }) {
  let store = null;
  let runId = null;
  let pending = [];
  let saveTimer = null;

  openStore()
    .then((s) => {
      store = s;
      return refresh();
    })
    .catch((err) => say(`Recordings cannot be kept in this browser: ${err?.message ?? err}`, true));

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

  async function refresh() {
    if (!store) return;
    list.replaceChildren();
    for (const run of await store.list()) {
      const li = document.createElement('li');
      li.textContent = `#${run.id} · ${run.started.replace('T', ' ').slice(0, 19)} · ${run.samples} samples · ${run.transport}${run.jog ? ' · jog' : ''}`;
      const showButton = button('Show', async () => show(Recording.fromRows(await store.rows(run.id)), run.link, run));
      const name = `bowden-rig-run-${run.id}.csv`;
      const csv = button('CSV', async () => download(name, recordingCsv(await store.rows(run.id), angleRead(run)), 'text/csv'));
      // What is known of it is the link it ran: its φ, its experiment.
      const ident = button('Identify', async () => identify(name, recordingCsv(await store.rows(run.id), angleRead(run)), run.link));
      ident.title = 'Identify friction and inertia from this recording (with any others added)';
      const del = button('Delete', async () => {
        await store.remove(run.id);
        refresh();
      });
      li.append(showButton, csv, ident, del);
      list.append(li);
    }
  }

  return {
    /** A new stored run, described by `meta` ({link, transport, jog, angleRead}). */
    async begin(meta) {
      runId = store ? await store.begin(meta) : null;
    },
    /** Rows (arrays of `ncols` numbers) to store with the next batch. */
    add(rows) {
      for (const row of rows) pending.push(row);
      if (saveTimer === null) saveTimer = setTimeout(save, 250);
    },
    save,
    /** The run ended: the last rows, then the list. */
    finish() {
      return save().then(refresh);
    },
  };
}

function button(text, onClick) {
  const b = document.createElement('button');
  b.type = 'button';
  b.className = 'secondary';
  b.textContent = text;
  b.addEventListener('click', onClick);
  return b;
}

/**
 * How a stored run read its angle (`fresh` or `reply`, the rig table's
 * angle_read). A run stored before the rig could read a fresh angle has
 * none: its angles were replies, one period old.
 */
function angleRead(run) {
  return run.angleRead ?? 'reply';
}
