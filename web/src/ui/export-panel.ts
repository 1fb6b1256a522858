// Export: the tracked motion as .npz / .json / .bvh (written in the tracker
// worker) and a screenshot of the 3D view.
import type { MotionFormat } from '../motion/types';
import { button, download, errorText } from './dom';

export const EXPORT_FORMATS: MotionFormat[] = ['npz', 'json', 'bvh'];

export class ExportPanel {
  private readonly buttons = EXPORT_FORMATS.map((f) => button(`export-${f}`));

  /** screenshot: a PNG of the 3D view as it is now; null when there is no view */
  constructor(requestExport: (format: MotionFormat) => void, screenshot: (() => Promise<Blob>) | null, onError: (m: string) => void) {
    this.buttons.forEach((b, i) => b.addEventListener('click', () => requestExport(EXPORT_FORMATS[i])));
    this.setAvailable(false);
    const shot = button('export-screenshot');
    shot.disabled = screenshot === null;
    shot.addEventListener('click', () => {
      screenshot?.().then(
        (png) => download(png, `mocon-${new Date().toISOString().replace(/[:.]/g, '-')}.png`, 'image/png'),
        (e: unknown) => onError(`screenshot: ${errorText(e)}`),
      );
    });
  }

  setAvailable(on: boolean): void {
    for (const b of this.buttons) {
      b.disabled = !on;
      b.title = on ? '' : 'track a motion first';
    }
  }

  /** A file the worker wrote. */
  save(name: string, bytes: Uint8Array): void {
    download(bytes, name);
  }
}
