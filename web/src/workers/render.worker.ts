// Render worker: draws the 3D view into the page's canvas, handed over as an
// OffscreenCanvas, and parses dropped scene meshes with three.js's loaders
// (web/src/view/host.ts does the work). In: ViewCommand; out: ViewEvent.
import type { ViewCommand, ViewEvent } from '../view/commands';
import { ViewHost } from '../view/host';

const host = new ViewHost((e: ViewEvent, transfer: Transferable[] = []) => postMessage(e, transfer));
onmessage = (ev: MessageEvent<ViewCommand>) => host.handle(ev.data);
