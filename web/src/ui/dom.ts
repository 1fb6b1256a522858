// Small DOM helpers shared by the panels.

export function $(id: string): HTMLElement {
  const el = document.getElementById(id);
  if (el === null) throw new Error(`page structure: no element #${id}`);
  return el;
}

export const input = (id: string): HTMLInputElement => $(id) as HTMLInputElement;
export const button = (id: string): HTMLButtonElement => $(id) as HTMLButtonElement;
export const select = (id: string): HTMLSelectElement => $(id) as HTMLSelectElement;

export const fmt = (v: number, digits = 0): string =>
  v.toLocaleString('en-US', { minimumFractionDigits: digits, maximumFractionDigits: digits });

export const errorText = (e: unknown): string => (e instanceof Error ? e.message : String(e));

/**
 * A list of readable messages (bad file, bad link, worker failure) in one
 * alert region; each can be dismissed, and the region hides when empty.
 */
export class MessageList {
  constructor(private readonly el: HTMLElement) {
    el.hidden = true;
  }

  show(text: string): void {
    const li = document.createElement('li');
    const span = document.createElement('span');
    span.textContent = text;
    const close = document.createElement('button');
    close.type = 'button';
    close.textContent = '×';
    close.title = 'dismiss';
    close.addEventListener('click', () => {
      li.remove();
      this.el.hidden = this.el.childElementCount === 0;
    });
    li.append(span, close);
    this.el.append(li);
    this.el.hidden = false;
  }

  clear(): void {
    this.el.replaceChildren();
    this.el.hidden = true;
  }
}

/** Saves bytes as a file through a temporary object URL. */
export function download(bytes: Uint8Array | Blob, name: string, type = 'application/octet-stream'): void {
  const blob = bytes instanceof Blob ? bytes : new Blob([bytes as Uint8Array<ArrayBuffer>], { type });
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}
