// Node worker_thread entry of the sampler: TypeScript through tsx, then the
// shared host (the main thread's tsx hooks are not inherited by workers).
import { register } from 'tsx/esm/api';

register();
await import(new URL('./sampler-node.ts', import.meta.url).href);
