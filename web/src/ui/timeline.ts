// Timeline: play/pause, scrub, speed, loop, frame counter, failure marks and
// keyboard shortcuts (space: play/pause; ←/→: one frame, with Shift ten;
// Home/End). Time advances from the scene's frame loop (tick), 30 frames/s × speed.
import { $, button, input, select } from './dom';

export class Timeline {
  /** frames of what is shown (reference or result) */
  length = 0;
  playing = false;
  private position = 0; // fractional frame
  private readonly listeners: ((frame: number) => void)[] = [];
  private readonly play = button('tl-play');
  private readonly scrub = input('tl-scrub');
  private readonly speed = select('tl-speed');
  private readonly loop = input('tl-loop');
  private readonly counter = $('tl-frame');
  private readonly marks = $('tl-marks');
  private shown = -1;

  constructor(private readonly fps = 30) {
    this.play.addEventListener('click', () => this.toggle());
    this.scrub.addEventListener('input', () => this.seek(Number(this.scrub.value)));
    window.addEventListener('keydown', (ev) => {
      const t = ev.target as HTMLElement | null;
      if (t && (t.tagName === 'INPUT' && t !== this.scrub || t.tagName === 'TEXTAREA' || t.tagName === 'SELECT')) return;
      if (ev.key === ' ') {
        ev.preventDefault();
        this.toggle();
      } else if (ev.key === 'ArrowRight' || ev.key === 'ArrowLeft') {
        ev.preventDefault();
        this.pause();
        this.seek(this.frame + (ev.key === 'ArrowRight' ? 1 : -1) * (ev.shiftKey ? 10 : 1));
      } else if (ev.key === 'Home') this.seek(0);
      else if (ev.key === 'End') this.seek(this.length - 1);
    });
    this.setLength(0);
  }

  get frame(): number {
    return Math.floor(this.position);
  }

  onFrame(cb: (frame: number) => void): void {
    this.listeners.push(cb);
  }

  /** A new clip: its length and failed frames; keeps playing if it was. */
  setLength(frames: number, failed: number[] = []): void {
    this.length = frames;
    this.scrub.max = String(Math.max(0, frames - 1));
    this.scrub.disabled = frames < 2;
    this.play.disabled = frames < 2;
    this.marks.replaceChildren(...failed.map((f) => {
      const m = document.createElement('span');
      m.className = 'tl-fail';
      m.style.left = `${(100 * f) / Math.max(1, frames - 1)}%`;
      m.title = `tracking failed at frame ${f}`;
      return m;
    }));
    this.marks.title = failed.length ? `${failed.length} failed frames` : '';
    this.position = 0;
    this.shown = -1;
    this.emit();
  }

  seek(frame: number): void {
    if (this.length === 0) return;
    this.position = Math.min(this.length - 1, Math.max(0, Math.round(frame)));
    this.emit();
  }

  toggle(): void {
    if (this.playing) this.pause();
    else this.start();
  }

  start(): void {
    if (this.length < 2) return;
    if (this.frame >= this.length - 1) this.position = 0;
    this.playing = true;
    this.play.textContent = 'Pause';
    this.play.setAttribute('aria-pressed', 'true');
  }

  pause(): void {
    this.playing = false;
    this.play.textContent = 'Play';
    this.play.setAttribute('aria-pressed', 'false');
  }

  /** Advances by dt seconds of wall time when playing. */
  tick(dt: number): void {
    if (!this.playing || this.length < 2) return;
    const next = advance(this.position, dt * this.fps * Number(this.speed.value), this.length, this.loop.checked);
    this.position = next.position;
    if (next.ended) this.pause();
    this.emit();
  }

  private emit(): void {
    const f = this.frame;
    if (f === this.shown) return;
    this.shown = f;
    this.scrub.value = String(f);
    this.counter.textContent = this.length === 0 ? '– / –' : `${f + 1} / ${this.length}`;
    for (const cb of this.listeners) cb(f);
  }
}

/**
 * One step of playback: `frames` (fractional) on from `position` in a clip of
 * `length` frames. Past the end it wraps when looping, else it stops on the
 * last frame (ended).
 */
export function advance(position: number, frames: number, length: number, loop: boolean): { position: number; ended: boolean } {
  const p = position + frames;
  if (p < length) return { position: p, ended: false };
  return loop ? { position: p % length, ended: false } : { position: length - 1, ended: true };
}
