// The scripts' one argument parser: commander, as the mocon CLI uses it
// (web/src/cli/main.ts), strict: an unknown option, a missing value or a
// stray argument is an Error naming it, and nothing runs.
import { Command, CommanderError } from 'commander';

/** A script's command: `name` as usage and messages show it. */
export function scriptCommand(name: string, description: string): Command {
  return new Command(name)
    .description(description)
    .exitOverride()
    .allowExcessArguments(false)
    .configureOutput({ writeErr: () => {} });
}

/**
 * The options of argv (the arguments after the script's path). Throws an
 * Error with commander's message ("unknown option '--x'") on bad input; on
 * --help prints the usage and exits 0.
 */
export function parseScriptArgs<T extends object>(cmd: Command, argv: readonly string[]): T {
  try {
    cmd.parse([...argv], { from: 'user' });
  } catch (e) {
    if (e instanceof CommanderError) {
      if (e.code === 'commander.helpDisplayed' || e.code === 'commander.help') process.exit(0);
      throw new Error(e.message.replace(/^error: /, ''));
    }
    throw e;
  }
  return cmd.opts() as T;
}
