// `mocon batch-report DIR`: one table from the sidecars of a batch directory
// (all shards, all machines): success rate, metrics, throughput.
import { existsSync, statSync } from 'node:fs';

import type { Command } from 'commander';

import { readManifest } from '../batch/manifest';
import { batchReport, formatReport } from '../batch/report';

export function registerBatchReport(program: Command): void {
  program
    .command('batch-report')
    .description('merge the sidecars of a `mocon batch` output directory into one report (Markdown, or JSON)')
    .argument('<dir>', 'the --out directory of `mocon batch`')
    .option('--manifest <file>', 'also list the inputs of this manifest that have no result yet')
    .option('--json', 'print the report as JSON (every sidecar included)')
    .action((dir: string, o: { manifest?: string; json?: boolean }) => {
      if (!existsSync(dir) || !statSync(dir).isDirectory()) throw new Error(`batch-report: ${dir} is not a directory`);
      const r = batchReport(dir, o.manifest ? readManifest(o.manifest) : null);
      if (r.items.length === 0 && r.unreadable.length === 0) throw new Error(`batch-report: ${dir} holds no sidecar (*.meta.json); run \`mocon batch … --out ${dir}\` first`);
      process.stdout.write(o.json ? JSON.stringify(r, null, 1) + '\n' : formatReport(r));
    });
}
