// `mocon` command-line entry: a thin registry of commands, one file each.
import { Command } from 'commander';

import { registerBatch } from './batch';
import { registerBatchReport } from './batch-report';
import { registerConvert } from './convert';
import { registerPerturb } from './perturb';
import { registerPseudoGt } from './pseudo-gt';
import { registerRefine } from './refine';
import { registerTrack } from './track';

export function buildProgram(): Command {
  const program = new Command('mocon')
    .description('MoCon Web: physics-based motion capture tools')
    .exitOverride()
    .configureOutput({ writeErr: (s) => process.stderr.write(s) });
  registerConvert(program);
  registerPerturb(program);
  registerTrack(program);
  registerRefine(program);
  registerBatch(program);
  registerBatchReport(program);
  registerPseudoGt(program);
  return program;
}

/** Runs the CLI; resolves to the process exit code. */
export async function main(argv: string[]): Promise<number> {
  try {
    await buildProgram().parseAsync(argv);
    // an action's own exit code (track: 3 when tracking failed; batch: 130/143 when stopped)
    return typeof process.exitCode === 'number' ? process.exitCode : 0;
  } catch (e) {
    const err = e as { code?: string; exitCode?: number; message?: string };
    if (err.code?.startsWith('commander.')) return err.exitCode ?? 1;  // commander already printed it
    process.stderr.write(`mocon: error: ${err.message ?? String(e)}\n`);
    return 1;
  }
}
