// Rig recordings kept in IndexedDB as they arrive, so that a disconnect or a
// reload loses nothing. Rows are flat Float64Arrays in the rig's column
// order (SI), exactly as the worker streams them.

const DB = 'bowden-lab';
const VERSION = 1;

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
  return new RecordingStore(db);
}

class RecordingStore {
  constructor(db) {
    this.db = db;
  }

  tx(stores, mode = 'readonly') {
    return this.db.transaction(stores, mode);
  }

  /** A new run; returns its id. */
  async begin(meta) {
    const tx = this.tx(['runs'], 'readwrite');
    return request(tx.objectStore('runs').add({ ...meta, samples: 0, started: new Date().toISOString() }));
  }

  /** Appends rows (flat, `ncols` per row) to run `id`. */
  async append(id, rows, ncols) {
    const tx = this.tx(['runs', 'chunks'], 'readwrite');
    const runs = tx.objectStore('runs');
    const run = await request(runs.get(id));
    if (!run) return;
    tx.objectStore('chunks').add({ run: id, from: run.samples, rows });
    run.samples += rows.length / ncols;
    runs.put(run);
    await new Promise((resolve, reject) => {
      tx.oncomplete = resolve;
      tx.onerror = () => reject(tx.error);
    });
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
    const tx = this.tx(['runs', 'chunks'], 'readwrite');
    tx.objectStore('runs').delete(id);
    const keys = await request(tx.objectStore('chunks').index('run').getAllKeys(id));
    for (const k of keys) tx.objectStore('chunks').delete(k);
    await new Promise((resolve) => {
      tx.oncomplete = resolve;
    });
  }
}
