// Rig recordings kept in IndexedDB as they arrive, so that a disconnect or a
// reload loses nothing. Rows are flat Float64Arrays in the rig's column
// order (SI), exactly as the worker streams them.
//
// A page that is going away cannot wait for IndexedDB: the rows it has not
// stored yet are also stashed in localStorage, which is synchronous, and
// the next openStore() moves whatever of them did not reach IndexedDB into
// it.

const DB = 'bowden-lab';
const VERSION = 1;
/** localStorage keys of stashed rows: this prefix and the run's id. */
export const STASH_PREFIX = 'bowden-rig-unsaved-';

function request(req) {
  return new Promise((resolve, reject) => {
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error);
  });
}

export async function openStore() {
  const req = indexedDB.open(DB, VERSION);
  req.onupgradeneeded = () => {
    const db = req.result;
    db.createObjectStore('runs', { keyPath: 'id', autoIncrement: true });
    const chunks = db.createObjectStore('chunks', { autoIncrement: true });
    chunks.createIndex('run', 'run');
  };
  const db = await request(req);
  const store = new RecordingStore(db);
  await store.rescue();
  return store;
}

const committed = (tx) =>
  new Promise((resolve, reject) => {
    tx.oncomplete = resolve;
    tx.onerror = () => reject(tx.error);
    tx.onabort = () => reject(tx.error ?? new Error('the transaction was aborted'));
  });

class RecordingStore {
  constructor(db) {
    this.db = db;
    // Each run this page writes, as last written: appends need no read.
    this.runs = new Map();
  }

  tx(stores, mode = 'readonly') {
    return this.db.transaction(stores, mode);
  }

  /** A new run; returns its id. */
  async begin(meta) {
    const run = { ...meta, samples: 0, started: new Date().toISOString() };
    const tx = this.tx(['runs'], 'readwrite');
    const id = await request(tx.objectStore('runs').add(run));
    this.runs.set(id, { ...run, id });
    return id;
  }

  /**
   * Appends rows (flat, `ncols` per row) to run `id`, which this page began.
   * Every request of the transaction is made before this returns, with no
   * read first, so a page that is going away can still issue it. Resolves
   * once it is committed.
   */
  append(id, rows, ncols) {
    const run = this.runs.get(id);
    if (!run || rows.length === 0) return Promise.resolve();
    const from = run.samples;
    run.samples += rows.length / ncols;
    const tx = this.tx(['runs', 'chunks'], 'readwrite');
    tx.objectStore('chunks').add({ run: id, from, rows });
    tx.objectStore('runs').put({ ...run });
    return committed(tx);
  }

  /**
   * Keeps rows that are about to be appended to run `id` in localStorage as
   * well, synchronously: for a page that is going away. Call it before
   * append(). Returns whether they were stashed (the storage may be full or
   * switched off).
   */
  stash(id, rows, ncols) {
    const run = this.runs.get(id);
    if (!run || rows.length === 0) return false;
    try {
      // JSON has no NaN: a missing value is stored as null.
      localStorage.setItem(`${STASH_PREFIX}${id}`, JSON.stringify({ run: id, from: run.samples, ncols, rows: Array.from(rows) }));
      return true;
    } catch {
      return false;
    }
  }

  /**
   * Moves stashed rows into their runs, the part that IndexedDB does not
   * have yet, and clears the stash. A stash that cannot be read is dropped.
   */
  async rescue() {
    const keys = [];
    try {
      for (let i = 0; i < localStorage.length; i++) {
        const k = localStorage.key(i);
        if (k?.startsWith(STASH_PREFIX)) keys.push(k);
      }
    } catch {
      return;
    }
    for (const key of keys) {
      try {
        const stash = JSON.parse(localStorage.getItem(key));
        const tx = this.tx(['runs', 'chunks'], 'readwrite');
        const runs = tx.objectStore('runs');
        const run = await request(runs.get(stash.run));
        const n = stash.rows.length / stash.ncols;
        if (run && Number.isInteger(n) && run.samples < stash.from + n) {
          // Rows before run.samples are already stored.
          const skip = Math.max(0, run.samples - stash.from);
          const rows = Float64Array.from(stash.rows.slice(skip * stash.ncols), (v) => v ?? NaN);
          tx.objectStore('chunks').add({ run: stash.run, from: stash.from + skip, rows });
          run.samples = stash.from + n;
          runs.put(run);
        }
        await committed(tx);
      } catch {
        // Not ours, or half written: nothing in it can be trusted.
      }
      localStorage.removeItem(key);
    }
  }

  async list() {
    const runs = await request(this.tx(['runs']).objectStore('runs').getAll());
    return runs.sort((a, b) => b.id - a.id);
  }

  /** Every row of run `id`, flat, in order. */
  async rows(id) {
    const chunks = await request(this.tx(['chunks']).objectStore('chunks').index('run').getAll(id));
    chunks.sort((a, b) => a.from - b.from);
    const total = chunks.reduce((n, c) => n + c.rows.length, 0);
    const out = new Float64Array(total);
    let at = 0;
    for (const c of chunks) {
      out.set(c.rows, at);
      at += c.rows.length;
    }
    return out;
  }

  async remove(id) {
    this.runs.delete(id);
    const tx = this.tx(['runs', 'chunks'], 'readwrite');
    tx.objectStore('runs').delete(id);
    const keys = await request(tx.objectStore('chunks').index('run').getAllKeys(id));
    for (const k of keys) tx.objectStore('chunks').delete(k);
    await new Promise((resolve) => {
      tx.oncomplete = resolve;
    });
  }
}
