// The page's pool of compute workers: Table I, Fig. 6 and Compare run here,
// off the main thread, as many jobs at once as the machine has cores.
// A batch of jobs carries a tag (`table1`, `fig6`, …); batches run one after
// another, each reports its progress, and each can be cancelled, as can a
// batch that a newer one of the same tag replaces. Cancelling a running
// batch ends its workers at once (a job in the core cannot be interrupted)
// and the pool starts fresh ones.

/** The number of workers: the machine's cores, 1 to 8. */
export function poolSize(cores = globalThis.navigator?.hardwareConcurrency) {
  return Math.max(1, Math.min(8, Number.isFinite(cores) ? cores : 2));
}

/** Raised by a batch that was cancelled. */
export class Cancelled extends Error {
  constructor() {
    super('cancelled');
    this.name = 'Cancelled';
  }
}

/**
 * Starts the module worker `url`. Given `wasmModule`, the page's compiled
 * core (a WebAssembly.Module), its first message hands it over: the worker
 * instantiates it rather than fetching and compiling the wasm again, which
 * on a cold load competes with the page for the machine's cores.
 */
export function startWorker(url, wasmModule = null) {
  const worker = new Worker(url, { type: 'module' });
  if (wasmModule) worker.postMessage({ wasmModule });
  return worker;
}

/**
 * The pool's worker factory: module workers of compute-worker.js, handed
 * `wasmModule` when given, else each compiling its own core.
 */
export function computeWorkers(wasmModule = null) {
  return () => startWorker(new URL('./compute-worker.js', import.meta.url), wasmModule);
}

export class ComputePool {
  /** `makeWorker()` starts one worker (by default, computeWorkers()'s). */
  constructor(size = poolSize(), makeWorker = computeWorkers()) {
    this.size = size;
    this.makeWorker = makeWorker;
    this.workers = [];
    this.queue = [];
    this.running = null;
    this.nextId = 0;
  }

  /**
   * Runs `jobs` (plain objects for compute-worker.js) as the batch `tag`
   * and resolves with their results, in order. `onProgress(done, total)` is
   * called as each finishes. A job's error rejects the batch with the
   * core's message; `cancel(tag)`, or a newer batch of the same tag, rejects
   * it with `Cancelled`.
   */
  run(tag, jobs, onProgress = () => {}) {
    this.cancel(tag);
    return new Promise((resolve, reject) => {
      this.queue.push({ tag, jobs, onProgress, resolve, reject, results: new Array(jobs.length), next: 0, done: 0 });
      this.pump();
    });
  }

  /** Whether a batch of `tag` is queued or running. */
  busy(tag) {
    return this.running?.tag === tag || this.queue.some((b) => b.tag === tag);
  }

  /** Cancels the batch of `tag`, queued or running; true if there was one. */
  cancel(tag) {
    const queued = this.queue.findIndex((b) => b.tag === tag);
    if (queued >= 0) {
      const [batch] = this.queue.splice(queued, 1);
      batch.reject(new Cancelled());
      return true;
    }
    if (this.running?.tag !== tag) return false;
    const batch = this.running;
    this.running = null;
    for (const w of this.workers) w.terminate();
    this.workers = [];
    batch.reject(new Cancelled());
    this.pump();
    return true;
  }

  pump() {
    if (this.running || this.queue.length === 0) return;
    const batch = this.queue.shift();
    this.running = batch;
    if (batch.jobs.length === 0) {
      this.end(batch);
      batch.resolve(batch.results);
      return;
    }
    while (this.workers.length < this.size) this.workers.push(this.makeWorker());
    for (const w of this.workers) this.feed(batch, w);
  }

  end(batch) {
    if (this.running === batch) this.running = null;
    for (const w of this.workers) w.onmessage = null;
    this.pump();
  }

  feed(batch, worker) {
    if (this.running !== batch || batch.next >= batch.jobs.length) return;
    const index = batch.next;
    batch.next += 1;
    const id = (this.nextId += 1);
    worker.onmessage = (event) => {
      if (this.running !== batch || event.data.id !== id) return;
      if (event.data.error !== undefined) {
        this.end(batch);
        batch.reject(new Error(event.data.error));
        return;
      }
      batch.results[index] = event.data.result;
      batch.done += 1;
      batch.onProgress(batch.done, batch.jobs.length);
      if (batch.done === batch.jobs.length) {
        this.end(batch);
        batch.resolve(batch.results);
      } else {
        this.feed(batch, worker);
      }
    };
    worker.postMessage({ id, job: batch.jobs[index] });
  }
}
