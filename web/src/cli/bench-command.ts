export async function benchCommand(): Promise<number> {
  throw new Error('bench: not written yet');
}
