// Files in (motions, body models): drag-and-drop anywhere on the page, or a file picker.
// Only hands the bytes on; parsing happens in the tracker worker, and the
// caller replaces the current motion only once that succeeded.
import type { ReadOptions } from '../motion/index';
import { READ_EXTENSIONS, type Axis, type LengthUnit } from '../motion/types';
import { $, input, select } from './dom';
import type { ShareRead } from './share-link';

export interface DroppedFile {
  name: string;
  bytes: Uint8Array;
}

export const MOTION_EXTENSIONS = READ_EXTENSIONS.map((e) => `.${e}`);

/** target null: the picker only (drops are handled by another call). */
export function installMotionInput(
  target: HTMLElement | null, picker: HTMLInputElement, onFile: (f: DroppedFile) => void, onError: (message: string) => void,
  accept: readonly string[] = MOTION_EXTENSIONS,
): void {
  picker.accept = accept.join(',');
  const take = async (files: FileList | null | undefined): Promise<void> => {
    const file = files?.[0];
    if (!file) return;
    if ((files?.length ?? 0) > 1) onError(`${files!.length} files dropped: using the first one, ${file.name}`);
    try {
      onFile({ name: file.name, bytes: new Uint8Array(await file.arrayBuffer()) });
    } catch (e) {
      onError(`${file.name}: cannot read the file (${e instanceof Error ? e.message : String(e)})`);
    }
  };

  picker.addEventListener('change', () => {
    void take(picker.files);
    picker.value = ''; // the same file can be picked again
  });
  if (target === null) return;

  let depth = 0; // dragenter/dragleave fire for every child crossed
  const hasFiles = (ev: DragEvent): boolean => ev.dataTransfer?.types.includes('Files') ?? false;
  target.addEventListener('dragenter', (ev) => {
    if (!hasFiles(ev)) return;
    ev.preventDefault();
    depth++;
    target.classList.add('dragging');
  });
  target.addEventListener('dragover', (ev) => {
    if (!hasFiles(ev)) return;
    ev.preventDefault();
    ev.dataTransfer!.dropEffect = 'copy';
  });
  target.addEventListener('dragleave', () => {
    depth = Math.max(0, depth - 1);
    if (depth === 0) target.classList.remove('dragging');
  });
  target.addEventListener('drop', (ev) => {
    ev.preventDefault();
    depth = 0;
    target.classList.remove('dragging');
    void take(ev.dataTransfer?.files);
  });
}

/**
 * How a dropped BVH is read: up axis and units (detected, or what the user
 * chose), its leading T-pose frames trimmed or kept, its foot contacts kept. The fields' choices in,
 * ReadOptions out; a link's reading in (ShareRead), the fields then show it.
 * After a load: how the file was read (notes, under a details line) and what
 * looks wrong with it (warnings, visible, each with its fix).
 */
export class ReadPanel {
  private readonly up = select('read-up');
  private readonly units = select('read-units');
  private readonly keep = input('read-keep-calibration');
  private readonly contacts = input('read-contacts');

  constructor(onChange: () => void) {
    for (const el of [this.up, this.units, this.keep, this.contacts]) el.addEventListener('change', onChange);
  }

  /** The read options of the fields ('auto': detected; 'rest': the rest-pose rule of links made before). */
  options(): ReadOptions {
    const up = this.up.value, units = this.units.value;
    return {
      bvh: {
        ...(up === 'rest' ? { upRule: 'rest' as const } : up !== 'auto' ? { upAxis: up as Axis } : {}),
        ...(units !== 'auto' ? { units: units as LengthUnit } : {}),
        ...(this.contacts.checked ? { contacts: true } : {}),
      },
      keepCalibration: this.keep.checked,
    };
  }

  /** Shows a link's reading in the fields (absent keys: as links made before them were read). */
  set(read: ShareRead | undefined): void {
    this.up.value = read?.up ?? 'rest';
    this.units.value = read?.units ?? 'auto';
    this.keep.checked = read?.calibration !== 'trim';
    this.contacts.checked = read?.contacts === true;
  }

  setEnabled(on: boolean): void {
    for (const el of [this.up, this.units, this.keep, this.contacts]) el.disabled = !on;
  }

  /** After a load: warnings visible (or none), notes under the details line. */
  show(notes: readonly string[], warnings: readonly string[]): void {
    const warn = $('motion-warning');
    warn.hidden = warnings.length === 0;
    warn.replaceChildren(...warnings.map((w) => Object.assign(document.createElement('li'), { textContent: w })));
    const details = $('motion-notes') as HTMLDetailsElement;
    details.hidden = notes.length === 0;
    $('motion-notes-summary').textContent = `How the file was read (${notes.length} note${notes.length === 1 ? '' : 's'})`;
    $('motion-notes-list').replaceChildren(...notes.map((n) => Object.assign(document.createElement('li'), { textContent: n })));
  }
}

/** The read options of a link's reading (absent keys: the rest-pose rule, calibration kept). */
export function linkReadOptions(read: ShareRead | undefined): ReadOptions {
  return {
    bvh: {
      ...(read?.up ? { upAxis: read.up } : { upRule: 'rest' as const }),
      ...(read?.units ? { units: read.units } : {}),
      ...(read?.contacts ? { contacts: true } : {}),
    },
    keepCalibration: read?.calibration !== 'trim',
  };
}
