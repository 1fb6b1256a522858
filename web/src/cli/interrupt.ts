// Ctrl-C for long CLI commands: the first stops gracefully (the command
// finishes what is in progress and writes it), the second quits at once.
export async function withGracefulStop<T>(
  message: string, log: (s: string) => void, body: (signal: AbortSignal) => Promise<T>,
): Promise<T> {
  const abort = new AbortController();
  const onSigint = (): void => {
    log(`\n${message} (Ctrl-C again to quit at once)…`);
    abort.abort();
    process.once('SIGINT', () => process.exit(130));
  };
  process.once('SIGINT', onSigint);
  try {
    return await body(abort.signal);
  } finally {
    process.removeListener('SIGINT', onSigint);
  }
}
