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
    // Each run this page writes: its record as last written (appends need
    // no read) and its batches not yet committed, in order.
    this.runs = new Map();
  }

  tx(stores, mode = 'readonly') {
    return this.db.transaction(stores, mode);
  }

  /** A new run; returns its id. */
  async begin(meta) {
    const record = { ...meta, samples: 0, started: new Date().toISOString() };
    const tx = this.tx(['runs'], 'readwrite');
    const id = await request(tx.objectStore('runs').add(record));
    this.runs.set(id, { record: { ...record, id }, unstored: [] });
    return id;
  }

  /**
   * Appends rows (flat, `ncols` per row) to run `id`, which this page began.
   * Every request of the transaction is made before this returns, with no
   * read first, so a page that is going away can still issue it. A batch
   * whose transaction failed is written again with the next one. Resolves
   * once this one is committed.
   */
  append(id, rows, ncols) {
    const run = this.runs.get(id);
    if (!run || rows.length === 0) return Promise.resolve();
    const batch = { from: run.record.samples, rows, ncols, failed: false };
    run.record.samples += rows.length / ncols;
    run.unstored.push(batch);
    const batches = run.unstored.filter((b) => b.failed || b === batch);
    for (const b of batches) b.failed = false;
    const tx = this.tx(['runs', 'chunks'], 'readwrite');
    for (const b of batches) tx.objectStore('chunks').add({ run: id, from: b.from, rows: b.rows });
    tx.objectStore('runs').put({ ...run.record });
    return committed(tx).then(
      () => {
        run.unstored = run.unstored.filter((b) => !batches.includes(b));
        if (run.unstored.length === 0) this.unstash(id);
      },
      (err) => {
        for (const b of batches) b.failed = true;
        throw err;
      },
    );
  }

  /**
   * Copies every batch of run `id` that is not committed yet to
   * localStorage, synchronously: for a page that is going away, after its
   * last append(). Returns whether they were stashed (the storage may be
   * full or switched off).
   */
  stash(id) {
    const run = this.runs.get(id);
    if (!run || run.unstored.length === 0) return false;
    const batches = run.unstored.map((b) => ({ from: b.from, ncols: b.ncols, rows: Array.from(b.rows) }));
    try {
      // JSON has no NaN: a missing value is stored as null.
      localStorage.setItem(`${STASH_PREFIX}${id}`, JSON.stringify({ run: id, batches }));
      return true;
    } catch {
      return false;
    }
  }

  unstash(id) {
    try {
      localStorage.removeItem(`${STASH_PREFIX}${id}`);
    } catch {
      // Storage switched off: there is no stash either.
    }
  }

  /**
   * Moves stashed batches into their runs: those IndexedDB does not hold
   * (each batch is stored whole, as a chunk with its `from`), then counts
   * the run's samples from what it holds. A stash is cleared once that is
   * committed, or at once if it cannot be read.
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
      let stash;
      try {
        stash = JSON.parse(localStorage.getItem(key));
        if (!Number.isInteger(stash?.run) || !Array.isArray(stash.batches)) throw new Error('not a stash');
      } catch {
        localStorage.removeItem(key);
        continue;
      }
      try {
        const tx = this.tx(['runs', 'chunks'], 'readwrite');
        const runs = tx.objectStore('runs');
        const chunks = tx.objectStore('chunks');
        const run = await request(runs.get(stash.run));
        const ncols = stash.batches[0]?.ncols;
        if (run && Number.isInteger(ncols) && ncols > 0) {
          const held = await request(chunks.index('run').getAll(stash.run));
          const have = new Set(held.map((c) => c.from));
          let values = held.reduce((n, c) => n + c.rows.length, 0);
          for (const b of stash.batches) {
            if (have.has(b.from) || b.ncols !== ncols || !Array.isArray(b.rows) || b.rows.length % ncols !== 0) continue;
            chunks.add({ run: stash.run, from: b.from, rows: Float64Array.from(b.rows, (v) => v ?? NaN) });
            have.add(b.from);
            values += b.rows.length;
          }
          run.samples = values / ncols;
          runs.put(run);
        }
        await committed(tx);
        localStorage.removeItem(key);
      } catch {
        // IndexedDB refused it: the stash stays for the next load.
      }
    }
  }

  async list() {
    const runs = await request(this.tx(['runs']).objectStore('runs').getAll());
    return runs.sort((a, b) => b.id - a.id);
  }

  /** Every row of run `id`, flat, in order. */
  async rows(id) {
    let chunks = await request(this.tx(['chunks']).objectStore('chunks').index('run').getAll(id));
    chunks.sort((a, b) => a.from - b.from);
    // A batch written twice (a commit that was reported as failed) is kept once.
    chunks = chunks.filter((c, i) => i === 0 || c.from !== chunks[i - 1].from);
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
    await committed(tx);
  }
}
