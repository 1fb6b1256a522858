// The tracking methods the evaluation compares (Gaussian sampling, online
// CMA-ES per frame, the learned prior), in one place.
// Each is a way of sampling one frame t → t + 1 for the same tracker
// (tracker.ts: selection of the K best end states, rollback, retries):
//   gaussian  SAMCON (Liu et al. 2010): N samples around the reference, DEFAULT_STD
//   cmaes     online CMA-ES per frame (Liu et al. 2015 style): CMA-ES runs from
//             the saved start states on the frame's tracking cost (cmaesPlan)
//   prior     the learned prior (Neural MoCon): N samples from μ, σ of the network
// Host-neutral; methods-node.ts loads the prior in Node.
import { RECORD } from '../engine/core';
import { gaussianAroundReference, mixtureSampler, type FrameSampler, type TrackHooks } from './tracker';

export const METHOD_NAMES = ['gaussian', 'cmaes', 'prior'] as const;
export type MethodName = (typeof METHOD_NAMES)[number];

export const METHOD_LABELS: Record<MethodName, string> = {
  gaussian: 'Gaussian sampling (SAMCON, Liu et al. 2010)',
  cmaes: 'online CMA-ES per frame (Liu et al. 2015 style)',
  prior: 'learned prior (Neural MoCon)',
};

/** What a method gives the tracker. */
export type MethodHooks = Pick<TrackHooks, 'distribution' | 'sampler'>;

/**
 * CMA-ES of one run (Neural MoCon, Huang et al., CVPR 2022, supplementary Sec. 1.2: population 6; the pseudo ground truth's
 * initial step 0.1 rad, web/src/prior/pseudo-gt.ts) and the fewest
 * generations a run is given before the number of runs is cut.
 */
export const CMAES = { population: 6, sigma0: 0.1, minGenerations: 2 } as const;

export interface CmaesPlan {
  /** CMA-ES runs this frame; run r starts from saved state r mod k (best first) */
  runs: number;
  generations: number;
  /** rollouts simulated: runs × (population × generations + 1) ≤ the budget */
  rollouts: number;
}

/**
 * How a frame's budget of N rollouts and K saved states map onto CMA-ES runs.
 * Each run yields one end state (its best sample, simulated once more for the
 * record: population × generations + 1 rollouts), and the tracker keeps up to
 * K end states, so there are K runs (run r from start state r mod k, as the
 * sampler's sample s starts from state s mod k) and the budget is split
 * evenly: generations = ⌊(⌊N / K⌋ − 1) / population⌋. When that leaves fewer
 * than `minGenerations`, the runs are cut instead so each has that many (the
 * best start states first). N = 1000, K = 20: 20 runs of 8 generations, 980
 * rollouts; N = 250: 19 runs of 2, 247; N = 100: 7 runs of 2, 91.
 */
export function cmaesPlan(samples: number, saved: number, population: number = CMAES.population, minGenerations: number = CMAES.minGenerations): CmaesPlan {
  if (!(Number.isInteger(samples) && Number.isInteger(saved) && saved >= 1 && Number.isInteger(population) && population >= 2 && Number.isInteger(minGenerations) && minGenerations >= 1)) {
    throw new Error(`cmaes: expected integers samples, saved >= 1, population >= 2, minGenerations >= 1; got ${samples}, ${saved}, ${population}, ${minGenerations}`);
  }
  const perRunMin = population * minGenerations + 1;
  if (samples < perRunMin) throw new Error(`cmaes: ${samples} samples per frame cannot pay for one CMA-ES run of ${minGenerations} generations of ${population} (${perRunMin} rollouts)`);
  const runs = Math.min(saved, Math.floor(samples / perRunMin));
  const generations = Math.floor((Math.floor(samples / runs) - 1) / population);
  return { runs, generations, rollouts: runs * (population * generations + 1) };
}

/** Seed of CMA-ES run r of a frame (the frame and attempt are in `seed` and `frame` already). */
export function cmaesRunSeed(seed: number, run: number): number {
  return (seed ^ Math.imul(run + 1, 0x9e3779b1)) >>> 0;
}

/**
 * Online CMA-ES per frame as the tracker's FrameSampler: cmaesPlan's runs on
 * the worker pool (one run per job, so the worker count cannot change a
 * result), each run's best end state a candidate whose parent is its start
 * state; the tracker keeps the K best. The progress costs are the runs' best
 * costs (CMA-ES does not report the cost of every rollout).
 */
export function cmaesSampler(options: Partial<typeof CMAES> = {}): FrameSampler {
  const o = { ...CMAES, ...options };
  return async ({ pool, base, samples }) => {
    const plan = cmaesPlan(samples, base.keep, o.population, o.minGenerations);
    const S = pool.stateSize;
    const results = await Promise.all(Array.from({ length: plan.runs }, (_, r) => {
      const start = r % base.starts;
      return pool.optimize({
        seed: cmaesRunSeed(base.seed, r), frame: base.frame,
        qposPrev: base.qposPrev, qpos: base.qpos, qvel: base.qvel, stepQuats: base.stepQuats, planted: base.planted,
        state: base.states.slice(start * S, (start + 1) * S),
        generations: plan.generations, population: o.population, sigma0: o.sigma0,
      });
    }));
    const records = results.map((res, r) => {
      const rec = res.record.slice();
      rec[RECORD.sample] = r; // ties in the selection are broken by this id
      rec[RECORD.start] = r % base.starts; // the worker saw a single start state
      return rec;
    });
    return {
      records,
      costs: Float64Array.from(records, (rec) => rec[RECORD.cost]),
      evaluated: results.reduce((a, res) => a + res.evaluations, 0),
    };
  };
}

/**
 * The tracker hooks of a method; `prior` needs the prior's Distribution
 * (web/src/prior/distribution.ts). `defensive` (prior only, 0 ≤ share < 1):
 * that share of every frame's samples is drawn from the reference-centred
 * Gaussian instead (a defensive mixture), so a wrong prior costs at most
 * the rest of the budget.
 */
export function methodHooks(name: MethodName, prior?: TrackHooks['distribution'], defensive = 0): MethodHooks {
  if (defensive !== 0 && name !== 'prior') throw new Error(`method ${name}: a defensive share applies to the prior only`);
  if (!(defensive >= 0 && defensive < 1)) throw new Error(`defensive share: a number in [0, 1) expected, got ${defensive}`);
  if (name === 'gaussian') return { distribution: gaussianAroundReference() };
  if (name === 'cmaes') return { sampler: cmaesSampler() };
  if (!prior) throw new Error('method prior: no prior model was loaded');
  if (defensive === 0) return { distribution: prior };
  return { sampler: mixtureSampler([{ distribution: prior, share: 1 - defensive }, { distribution: gaussianAroundReference(), share: defensive }]) };
}

export interface MethodSpec {
  name: MethodName;
  /** sample budgets N per frame */
  budgets: number[];
}

function parseBudgets(text: string, what: string, sep: string): number[] {
  const budgets = text.split(sep).map((s) => Number(s.trim()));
  if (text.trim() === '' || budgets.some((b) => !Number.isInteger(b) || b < 1)) {
    throw new Error(`${what}: expected positive integers separated by '${sep}', got '${text}'`);
  }
  return [...new Set(budgets)];
}

/**
 * `--methods` of npm run eval: `gaussian,cmaes,prior` (each with the budgets
 * of `--samples`) or with budgets of its own, `gaussian=1000,prior=1000/250/100`.
 */
export function parseMethods(text: string, defaultBudgets: string): MethodSpec[] {
  const specs: MethodSpec[] = [];
  for (const part of text.split(',').map((s) => s.trim())) {
    const [name, budgets, extra] = part.split('=');
    if (!(METHOD_NAMES as readonly string[]).includes(name) || extra !== undefined) {
      throw new Error(`--methods: unknown method '${part}' (expected ${METHOD_NAMES.join(', ')}, optionally =N/N/…)`);
    }
    if (specs.some((s) => s.name === name)) throw new Error(`--methods: ${name} is listed twice`);
    specs.push({
      name: name as MethodName,
      budgets: budgets === undefined ? parseBudgets(defaultBudgets, '--samples', ',') : parseBudgets(budgets, `--methods ${name}=`, '/'),
    });
  }
  return specs;
}
