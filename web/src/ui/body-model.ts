// The body panel: an SMPL-format model file (dropped anywhere or picked) and
// its betas give a shape-specific character and a skinned mesh. The file is
// read in this page and handed to the tracker worker only; it is never sent
// anywhere else, and never put into a shared link.
import { $, button, input } from './dom';

export const MAX_BETAS = 300;

export class BetasError extends Error {
  constructor(message: string) {
    super(`betas: ${message}`);
    this.name = 'BetasError';
  }
}

/** "0.5, -1 2" → [0.5, -1, 2]; empty → [] (the mean shape). */
export function parseBetas(text: string): number[] {
  const parts = text.trim() === '' ? [] : text.trim().split(/[\s,;]+/);
  if (parts.length > MAX_BETAS) throw new BetasError(`at most ${MAX_BETAS} numbers, got ${parts.length}`);
  return parts.map((p, i) => {
    const x = Number(p);
    if (!Number.isFinite(x)) throw new BetasError(`number ${i + 1} is '${p}', expected a finite number`);
    return x;
  });
}

export interface ActiveBody {
  name: string;
  betas: number[];
  joints: number[];
}

export class BodyPanel {
  /** null: the default neutral character */
  active: ActiveBody | null = null;
  private readonly name = $('body-name');
  private readonly betas = input('body-betas');
  private readonly mesh = input('body-mesh');
  private readonly reset = button('body-default');
  readonly picker = input('body-picker');

  constructor(handlers: { onBetas: (betas: number[]) => void; onMesh: (on: boolean) => void; onDefault: () => void; onError: (m: string) => void }) {
    this.betas.addEventListener('change', () => {
      if (this.active === null) return; // kept for the next model
      try {
        handlers.onBetas(parseBetas(this.betas.value));
      } catch (e) {
        handlers.onError(`${(e as Error).message}; the body stays as it was`);
      }
    });
    this.mesh.addEventListener('change', () => handlers.onMesh(this.mesh.checked));
    this.reset.addEventListener('click', () => handlers.onDefault());
    this.show(null, 0, false);
  }

  /** The betas typed so far; throws BetasError naming the bad number. */
  readBetas(): number[] {
    return parseBetas(this.betas.value);
  }

  get meshOn(): boolean {
    return this.mesh.checked;
  }

  show(body: ActiveBody | null, vertices: number, hasMesh: boolean): void {
    this.active = body;
    this.name.textContent = body === null
      ? 'default (neutral mean shape)'
      : `${body.name}, ${body.betas.length ? `betas ${body.betas.join(', ')}` : 'mean shape'}${hasMesh ? `, mesh of ${vertices} vertices` : ', no mesh in the file'}`;
    this.mesh.disabled = !hasMesh;
    this.reset.disabled = body === null;
  }

  setEnabled(on: boolean): void {
    this.betas.disabled = !on;
    this.picker.disabled = !on;
    this.reset.disabled = !on || this.active === null;
  }
}
