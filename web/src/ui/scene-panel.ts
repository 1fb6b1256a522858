// The scene panel: flat ground, a preset (stairs, box, slope) or a dropped
// terrain mesh (.obj, .glb, .gltf). A pick only asks for the scene; the panel
// changes what it shows once the tracker worker has built it (`applied`), so
// a mesh that fails to parse leaves the scene as it was (`failed`).
// Shared links carry presets only: a mesh file stays on this machine.
import { isPresetName, PRESET_NAMES, sceneSummary, type PresetName, type SceneInput } from '../scene/index';
import type { SceneSource } from '../workers/scene-request';
import { $, input, select } from './dom';

const FLAT = 'flat';
const FILE = 'file';

const valueOf = (s: SceneSource): string => (s.kind === 'flat' ? FLAT : s.kind === 'preset' ? s.name : FILE);

export class ScenePanel {
  /** the scene in use, what load and track requests carry (null: the flat ground) */
  scene: SceneInput | null = null;
  private source: SceneSource = { kind: 'flat' };
  /** the last mesh that loaded, so it can be picked again after a preset */
  private file: Extract<SceneSource, { kind: 'mesh' }> | null = null;
  private readonly select = select('scene-select');
  private readonly fileOption = document.createElement('option');
  private readonly status = $('scene-status');
  readonly picker = input('scene-picker');

  constructor(onPick: (source: SceneSource) => void) {
    this.select.replaceChildren(new Option('flat ground', FLAT), ...PRESET_NAMES.map((n) => new Option(n, n)));
    this.fileOption.value = FILE;
    this.fileOption.hidden = true;
    this.select.append(this.fileOption);
    this.select.addEventListener('change', () => {
      const v = this.select.value;
      const next: SceneSource | null = v === FLAT ? { kind: 'flat' } : isPresetName(v) ? { kind: 'preset', name: v } : this.file;
      this.select.value = valueOf(this.source); // the scene in use, until the worker has built the new one
      if (next) onPick(next);
    });
    this.refresh();
  }

  /** The preset a link carries (null: the flat ground, or a mesh file, which links do not carry). */
  get preset(): PresetName | null {
    return this.source.kind === 'preset' ? this.source.name : null;
  }

  get isFile(): boolean {
    return this.source.kind === 'mesh';
  }

  get label(): string {
    return this.source.kind === 'flat' ? 'flat ground' : this.source.name;
  }

  /** The worker built `scene` from `source`: it is the scene in use from now on. */
  applied(source: SceneSource, scene: SceneInput | null): void {
    this.source = source;
    this.scene = scene;
    if (source.kind === 'mesh') {
      this.file = source;
      this.fileOption.textContent = `mesh: ${source.name}`;
      this.fileOption.hidden = false;
    }
    this.refresh();
  }

  setEnabled(on: boolean): void {
    this.select.disabled = !on;
    this.picker.disabled = !on;
  }

  /** Shows the scene in use (also after a pick that failed). */
  refresh(): void {
    this.select.value = valueOf(this.source);
    this.status.textContent = sceneSummary(this.scene) + (this.isFile ? '; shared links use the flat ground (the mesh file stays on this machine)' : '');
  }
}
