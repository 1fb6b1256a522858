// Camera controls across the thread boundary: the page forwards the canvas'
// pointer and wheel events (the fields OrbitControls reads), and in the
// render worker a stand-in element replays them to OrbitControls, which
// runs there beside the camera; the cursor it sets ("grab", "grabbing")
// goes back to the page. So the page needs no three.js at all.

/** The fields of a pointer or wheel event that OrbitControls reads. */
export interface ForwardedEvent {
  type: 'pointerdown' | 'pointermove' | 'pointerup' | 'pointercancel' | 'wheel';
  pointerId: number;
  pointerType: string;
  button: number;
  clientX: number;
  clientY: number;
  pageX: number;
  pageY: number;
  ctrlKey: boolean;
  metaKey: boolean;
  shiftKey: boolean;
  deltaY: number;
  deltaMode: number;
}

const FORWARDED = ['pointerdown', 'pointermove', 'pointerup', 'pointercancel', 'wheel'] as const;

/**
 * Page side: sends the canvas' pointer and wheel events to `send`. The page
 * keeps what only it can do: pointer capture (a drag may leave the canvas),
 * and no page scroll or context menu over the view.
 */
export function forwardPointerEvents(canvas: HTMLCanvasElement, send: (e: ForwardedEvent) => void): () => void {
  const onEvent = (ev: Event): void => {
    const e = ev as PointerEvent & WheelEvent;
    if (e.type === 'wheel') e.preventDefault();
    if (e.type === 'pointerdown') canvas.setPointerCapture(e.pointerId);
    send({
      type: e.type as ForwardedEvent['type'],
      pointerId: e.pointerId ?? 0, pointerType: e.pointerType ?? 'mouse', button: e.button,
      clientX: e.clientX, clientY: e.clientY, pageX: e.pageX, pageY: e.pageY,
      ctrlKey: e.ctrlKey, metaKey: e.metaKey, shiftKey: e.shiftKey, deltaY: e.deltaY ?? 0, deltaMode: e.deltaMode ?? 0,
    });
  };
  const noMenu = (ev: Event): void => ev.preventDefault();
  for (const t of FORWARDED) canvas.addEventListener(t, onEvent, { passive: false });
  canvas.addEventListener('contextmenu', noMenu);
  return () => {
    for (const t of FORWARDED) canvas.removeEventListener(t, onEvent);
    canvas.removeEventListener('contextmenu', noMenu);
  };
}

type Listener = (e: ForwardedEvent & { preventDefault(): void }) => void;

/**
 * Worker side: what OrbitControls uses of its DOM element (listeners on it
 * and on its document, its size, style, pointer capture), fed by dispatch().
 * Capture and style act on the page's element, so here they do nothing.
 */
export class PointerProxy {
  /** onCursor: the page's canvas shows this cursor */
  constructor(private readonly onCursor: (cursor: string) => void = () => {}) {}

  /** what the controls set on their element's style: the cursor reaches the page, the rest is the page's own CSS */
  readonly style = ((proxy: PointerProxy) => ({
    touchAction: 'none',
    get cursor(): string {
      return proxy.cursor;
    },
    set cursor(c: string) {
      if (c === proxy.cursor) return;
      proxy.cursor = c;
      proxy.onCursor(c);
    },
  }))(this);

  private cursor = 'auto';
  clientWidth = 1;
  clientHeight = 1;
  private readonly listeners = new Map<string, Set<Listener>>();

  /** the element's document: window-wide moves and releases arrive on the same element here */
  get ownerDocument(): PointerProxy {
    return this;
  }

  addEventListener(type: string, listener: Listener): void {
    let set = this.listeners.get(type);
    if (!set) this.listeners.set(type, (set = new Set()));
    set.add(listener);
  }

  removeEventListener(type: string, listener: Listener): void {
    this.listeners.get(type)?.delete(listener);
  }

  dispatch(e: ForwardedEvent): void {
    const event = { ...e, preventDefault: () => {} };
    for (const l of this.listeners.get(e.type) ?? []) l(event);
  }

  setSize(width: number, height: number): void {
    this.clientWidth = width;
    this.clientHeight = height;
  }

  getBoundingClientRect(): { left: number; top: number; width: number; height: number } {
    return { left: 0, top: 0, width: this.clientWidth, height: this.clientHeight };
  }

  setPointerCapture(): void {}
  releasePointerCapture(): void {}
}
