// Export: the tracked motion as .npz / .json / .bvh (written in the tracker
// worker) and a screenshot of the 3D view.
import type { SceneView } from '../view/scene';
import type { MotionFormat } from '../motion/types';
import { button, download } from './dom';

export const EXPORT_FORMATS: MotionFormat[] = ['npz', 'json', 'bvh'];

export class ExportPanel {
  private readonly buttons = EXPORT_FORMATS.map((f) => button(`export-${f}`));

  constructor(requestExport: (format: MotionFormat) => void, view: SceneView | null, onError: (m: string) => void) {
    this.buttons.forEach((b, i) => b.addEventListener('click', () => requestExport(EXPORT_FORMATS[i])));
    this.setAvailable(false);
    const shot = button('export-screenshot');
    shot.disabled = view === null;
    shot.addEventListener('click', () => {
      if (view === null) return;
      // Render now, then read the canvas in the same task (no preserveDrawingBuffer needed).
      view.renderNow();
      view.canvas.toBlob((blob) => {
        if (blob) download(blob, `mocon-${new Date().toISOString().replace(/[:.]/g, '-')}.png`, 'image/png');
        else onError('screenshot: the canvas could not be encoded as PNG');
      }, 'image/png');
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
