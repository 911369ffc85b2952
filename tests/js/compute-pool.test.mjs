// The compute pool: jobs spread over the workers and come back in order,
// with progress; an error or a cancel ends a batch, and the pool goes on.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Cancelled, ComputePool, poolSize } from '../../web/compute-pool.js';

/** A stand-in worker: each job `{ value, ms, fail }` answers value × 2 after ms. */
class FakeWorker {
  constructor(log) {
    this.log = log;
    this.onmessage = null;
    this.terminated = false;
    log.started += 1;
  }

  postMessage({ id, job }) {
    this.log.jobs.push(job.value);
    setTimeout(() => {
      if (this.terminated) return;
      const data = job.fail ? { id, error: `job ${job.value} failed` } : { id, result: job.value * 2 };
      this.onmessage?.({ data });
    }, job.ms ?? 1);
  }

  terminate() {
    this.terminated = true;
    this.log.terminated += 1;
  }
}

function pool(size) {
  const log = { started: 0, terminated: 0, jobs: [] };
  return { log, pool: new ComputePool(size, () => new FakeWorker(log)) };
}

test('the pool is as large as the machine has cores, 1 to 8', () => {
  assert.equal(poolSize(2), 2);
  assert.equal(poolSize(64), 8);
  assert.equal(poolSize(0), 1);
  assert.equal(poolSize(undefined), 2);
});

test('jobs spread over the workers and come back in order, with progress', async () => {
  const { log, pool: p } = pool(3);
  const progress = [];
  // Later jobs finish first: the results still come back in the jobs' order.
  const jobs = [5, 4, 3, 2, 1, 0].map((v) => ({ value: v, ms: 2 * v + 1 }));
  const results = await p.run('fig6', jobs, (done, total) => progress.push([done, total]));
  assert.deepEqual(results, [10, 8, 6, 4, 2, 0]);
  assert.deepEqual(progress.map(([d]) => d), [1, 2, 3, 4, 5, 6]);
  assert.ok(progress.every(([, t]) => t === 6));
  assert.equal(log.started, 3);
});

test("a job's error rejects its batch with the message, and the next batch runs", async () => {
  const { pool: p } = pool(2);
  await assert.rejects(p.run('table1', [{ value: 1 }, { value: 2, fail: true }, { value: 3 }]), /job 2 failed/);
  assert.deepEqual(await p.run('table1', [{ value: 7 }]), [14]);
});

test('cancelling a running batch ends its workers, and a queued batch then runs on fresh ones', async () => {
  const { log, pool: p } = pool(2);
  const slow = p.run('fig6', [{ value: 1, ms: 50 }, { value: 2, ms: 50 }, { value: 3, ms: 50 }]);
  const queued = p.run('table1', [{ value: 4 }, { value: 5 }]);
  assert.ok(p.busy('fig6') && p.busy('table1'));
  assert.equal(p.cancel('fig6'), true);
  await assert.rejects(slow, Cancelled);
  assert.deepEqual(await queued, [8, 10]);
  assert.equal(log.terminated, 2);
  assert.equal(log.started, 4);
  assert.equal(p.cancel('fig6'), false, 'nothing left to cancel');
});

test('a new batch of the same tag replaces the old one', async () => {
  const { pool: p } = pool(1);
  const first = p.run('compare', [{ value: 1, ms: 30 }]);
  const second = p.run('compare', [{ value: 2 }]);
  await assert.rejects(first, Cancelled);
  assert.deepEqual(await second, [4]);
});

test('a queued batch can be cancelled before it starts', async () => {
  const { log, pool: p } = pool(1);
  const running = p.run('fig6', [{ value: 1, ms: 10 }]);
  const queued = p.run('table1', [{ value: 2 }]);
  p.cancel('table1');
  await assert.rejects(queued, Cancelled);
  assert.deepEqual(await running, [2]);
  assert.ok(!log.jobs.includes(2), 'the cancelled batch never reached a worker');
});
