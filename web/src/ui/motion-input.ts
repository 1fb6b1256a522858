// Files in (motions, body models): drag-and-drop anywhere on the page, or a file picker.
// Only hands the bytes on; parsing happens in the tracker worker, and the
// caller replaces the current motion only once that succeeded.

export interface DroppedFile {
  name: string;
  bytes: Uint8Array;
}

export const MOTION_EXTENSIONS = ['.npz', '.json', '.bvh'];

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
