// Types of the build outputs and raw files imported through vite.config.ts aliases.
declare module '@wasm/mocon_core.js' {
  import type { CoreFactory } from './engine/core';
  const createMoconCore: CoreFactory;
  export default createMoconCore;
}
declare module '*?url' {
  const url: string;
  export default url;
}
declare module '*?raw' {
  const text: string;
  export default text;
}
