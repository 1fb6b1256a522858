// The scripts' argument parser (scripts/args.ts): strict, errors that name the argument.
import { describe, expect, it } from 'vitest';

import { parseScriptArgs, scriptCommand } from '../../scripts/args';

const command = () => scriptCommand('npx tsx scripts/x.ts', 'a test script').option('--samples <n>', 'samples', '1000').option('--quick', 'quick').option('--no-target-velocity', 'no target velocity');

describe('parseScriptArgs', () => {
  it('gives the options camel-cased, with their defaults', () => {
    expect(parseScriptArgs(command(), [])).toEqual({ samples: '1000', targetVelocity: true });
    expect(parseScriptArgs(command(), ['--samples', '50', '--quick', '--no-target-velocity'])).toEqual({ samples: '50', quick: true, targetVelocity: false });
    expect(parseScriptArgs(command(), ['--samples=60'])).toEqual({ samples: '60', targetVelocity: true });
  });

  it.each([
    [['--sample', '5'], /^unknown option '--sample'/],
    [['--samples'], /^option '--samples <n>' argument missing/],
    [['stray'], /^too many arguments/],
    [['--quick=1'], /^unknown option '--quick=1'/],
  ])('refuses %j naming what is wrong', (argv, message) => {
    expect(() => parseScriptArgs(command(), argv)).toThrow(message);
  });
});
