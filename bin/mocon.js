#!/usr/bin/env node
// `mocon` launcher: TypeScript sources run through tsx, no build step.
import { register } from 'tsx/esm/api';

register();
const { main } = await import('../web/src/cli/main.ts');
process.exitCode = await main(process.argv);
