// A pool of sampler workers. Host-neutral: the browser and Node each supply
// a `spawn` that returns a WorkerPort (pool-node.ts, pool-browser.ts).
// Batches go to idle workers first-come; a worker that dies or errors is
// replaced and its batch rerun on the replacement, a bounded number of times.
// A frame's reference and start states (K of them: hundreds of states) go to
// a worker once, before the first of its batches that the worker takes, not
// with every batch (protocol.ts).
import type { FrameMessage, FromWorker, InitMessage, OptimizeMessage, RangeMessage, RunMessage, ToWorker } from './protocol';

export interface WorkerPort {
  post(msg: ToWorker): void;
  /** every message from the worker */
  onMessage(cb: (msg: FromWorker) => void): void;
  /** the worker died (uncaught error, exit, out of memory) */
  onFailure(cb: (err: Error) => void): void;
  terminate(): void;
}

export type Spawn = () => WorkerPort;

export interface RunResult {
  costs: Float64Array;
  records: Float64Array;
  seconds: number;
}

/** What a worker's CMA-ES returns (Sampler.optimize). */
export interface OptimizeResult {
  mean: Float64Array;
  std: Float64Array;
  record: Float64Array;
  evaluations: number;
  seconds: number;
}

const MAX_RESTARTS_PER_BATCH = 3;

interface Slot {
  port: WorkerPort;
  ready: Promise<FromWorker & { type: 'ready' }>;
  isReady: boolean;
  busy: boolean;
  generation: number;
  /** the frame the worker holds (FrameMessage.frameId; -1: none) */
  frameId: number;
}

/** A frame to sample: a run request without its range (the batches of runFrame share it). */
export type FrameSamples = Omit<RunMessage, 'id' | 'type' | 'first' | 'count'>;

type Work =
  | { kind: 'range'; frame: FrameMessage; range: Omit<RangeMessage, 'id'> }
  | { kind: 'optimize'; msg: OptimizeMessage };

interface Job {
  work: Work;
  restarts: number;
  // resolved with a RunResult for 'run', an OptimizeResult for 'optimize'
  resolve: (r: RunResult | OptimizeResult) => void;
  reject: (e: Error) => void;
}

export class SamplerPool {
  readonly size: number;
  recordSize = 0;
  stateSize = 0;
  version = '';
  /** workers replaced so far (for tests and the summary) */
  restarts = 0;
  /** batches that were rerun because their worker died */
  reruns = 0;
  private slots: Slot[] = [];
  private queue: Job[] = [];
  private running = new Map<number, { job: Job; slot: number }>();
  private nextId = 1;
  private nextFrame = 1;
  private closed = false;

  private constructor(
    size: number,
    private readonly spawn: Spawn,
    private readonly init: InitMessage,
  ) {
    this.size = size;
  }

  static async create(size: number, spawn: Spawn, init: InitMessage): Promise<SamplerPool> {
    if (!(size >= 1 && size <= 64)) throw new Error(`workers: expected 1..64, got ${size}`);
    const pool = new SamplerPool(size, spawn, init);
    for (let i = 0; i < size; i++) pool.slots.push(pool.startWorker(i, 0));
    let ready: (FromWorker & { type: 'ready' })[];
    try {
      ready = await Promise.all(pool.slots.map((s) => s.ready));
    } catch (e) {
      pool.close(); // the other workers would keep the process alive
      throw e;
    }
    pool.recordSize = ready[0].recordSize;
    pool.stateSize = ready[0].stateSize;
    pool.version = ready[0].version;
    return pool;
  }

  private startWorker(index: number, generation: number): Slot {
    const port = this.spawn();
    let resolveReady!: (m: FromWorker & { type: 'ready' }) => void;
    let rejectReady!: (e: Error) => void;
    const ready = new Promise<FromWorker & { type: 'ready' }>((res, rej) => {
      resolveReady = res;
      rejectReady = rej;
    });
    ready.catch(() => {}); // a replacement's start failure is handled by startFailed, not by an awaiter
    const slot: Slot = { port, ready, isReady: false, busy: false, generation, frameId: -1 };
    const startFailed = (err: Error): void => {
      rejectReady(err);
      this.startFailed(index, slot, err);
    };
    port.onMessage((msg) => {
      if (this.slots[index] !== slot) return; // a replaced worker's late message
      if (msg.type === 'ready') {
        slot.isReady = true;
        resolveReady(msg);
        this.pump();
      } else if (msg.type === 'result') {
        this.finish(msg.id, { costs: msg.costs, records: msg.records, seconds: msg.seconds });
      } else if (msg.type === 'optimized') {
        this.finish(msg.id, { mean: msg.mean, std: msg.std, record: msg.record, evaluations: msg.evaluations, seconds: msg.seconds });
      } else if (msg.id === null) {
        startFailed(new Error(`sampler worker failed to start: ${msg.message}`));
      } else {
        // an error inside a run is a bad input, not a dead worker: fail the batch
        const entry = this.running.get(msg.id);
        if (entry) {
          this.running.delete(msg.id);
          slot.busy = false;
          entry.job.reject(new Error(msg.message));
          this.pump();
        }
      }
    });
    port.onFailure((err) => {
      if (this.closed || this.slots[index] !== slot) return;
      // one that dies before it is ready would die again: not replaced
      if (!slot.isReady) startFailed(new Error(`sampler worker failed to start: ${err.message}`));
      else this.replace(index, err);
    });
    port.post(this.init);
    return slot;
  }

  private replace(index: number, err: Error): void {
    const old = this.slots[index];
    old.port.terminate();
    this.restarts++;
    const orphans = [...this.running.entries()].filter(([, r]) => r.slot === index);
    for (const [id, { job }] of orphans) {
      this.running.delete(id);
      if (job.restarts >= MAX_RESTARTS_PER_BATCH) {
        job.reject(new Error(`sampler worker died ${job.restarts + 1} times on one batch: ${err.message}`));
      } else {
        job.restarts++;
        this.reruns++;
        this.queue.unshift(job);
      }
    }
    this.slots[index] = this.startWorker(index, old.generation + 1);
  }

  /**
   * A worker that cannot start. While the pool is created, create() rejects
   * with the error (its ready promise); a replacement that cannot start ends
   * the pool: every batch waiting or running fails with the error, instead
   * of waiting for a worker that will never come.
   */
  private startFailed(index: number, slot: Slot, err: Error): void {
    slot.port.terminate();
    if (this.closed || this.slots[index] !== slot || slot.generation === 0) return;
    this.failAll(err);
  }

  private failAll(err: Error): void {
    this.closed = true;
    for (const s of this.slots) s.port.terminate();
    for (const { job } of this.running.values()) job.reject(err);
    for (const job of this.queue) job.reject(err);
    this.running.clear();
    this.queue = [];
  }

  private finish(id: number, result: RunResult | OptimizeResult): void {
    const entry = this.running.get(id);
    if (!entry) return;
    this.running.delete(id);
    this.slots[entry.slot].busy = false;
    entry.job.resolve(result);
    this.pump();
  }

  private pump(): void {
    for (let i = 0; i < this.slots.length && this.queue.length > 0; i++) {
      const slot = this.slots[i];
      if (slot.busy || !slot.isReady) continue;
      const job = this.queue.shift()!;
      slot.busy = true;
      const id = this.nextId++;
      this.running.set(id, { job, slot: i });
      const { work } = job;
      if (work.kind === 'range') {
        if (slot.frameId !== work.frame.frameId) {
          slot.port.post(work.frame);
          slot.frameId = work.frame.frameId;
        }
        slot.port.post({ ...work.range, id });
      } else {
        slot.frameId = -1; // CMA-ES replaces the worker's reference and start states
        slot.port.post({ ...work.msg, id });
      }
    }
  }

  /**
   * The batches [first, first + count) of one frame, on the next free
   * workers; each worker that takes one is sent the frame once. The frame's
   * arrays must not change until the promise settles.
   */
  runFrame(frame: FrameSamples, ranges: readonly (readonly [first: number, count: number])[]): Promise<RunResult[]> {
    const { seed, frame: f, keep, qposPrev, qpos, qvel, stepQuats, planted, starts, states, mean, std } = frame;
    const message: FrameMessage = { type: 'frame', frameId: this.nextFrame++, qposPrev, qpos, qvel, stepQuats, planted, starts, states, mean, std };
    return Promise.all(ranges.map(([first, count]) =>
      this.submit({ kind: 'range', frame: message, range: { type: 'range', frameId: message.frameId, seed, frame: f, first, count, keep } }) as Promise<RunResult>));
  }

  /** Runs one batch on the next free worker. */
  async run(msg: Omit<RunMessage, 'id' | 'type'>): Promise<RunResult> {
    return (await this.runFrame(msg, [[msg.first, msg.count]]))[0];
  }

  /** CMA-ES from one start state on the next free worker (Sampler.optimize). */
  optimize(msg: Omit<OptimizeMessage, 'id' | 'type'>): Promise<OptimizeResult> {
    return this.submit({ kind: 'optimize', msg: { ...msg, type: 'optimize', id: 0 } }) as Promise<OptimizeResult>;
  }

  private submit(work: Work): Promise<RunResult | OptimizeResult> {
    if (this.closed) return Promise.reject(new Error('sampler pool is closed'));
    return new Promise((resolve, reject) => {
      this.queue.push({ work, restarts: 0, resolve, reject });
      this.pump();
    });
  }

  /** Kills worker i, as if it had crashed, as soon as it is busy with a batch (tests of the replacement path). */
  crashWhenBusyForTest(i: number): void {
    const poll = (): void => {
      if (this.closed) return;
      if (this.slots[i].busy) this.replace(i, new Error('killed by test'));
      else setTimeout(poll, 0);
    };
    poll();
  }

  close(): void {
    this.failAll(new Error('sampler pool closed'));
  }
}
