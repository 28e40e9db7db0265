// A key's reach per frame (1 = the key reaches the frame) as the [first, last] runs the timeline draws.
export function reachRuns(reached: ArrayLike<number>): [number, number][] {
  const runs: [number, number][] = [];
  let start = -1;
  for (let t = 0; t <= reached.length; t++) {
    const on = t < reached.length && reached[t] !== 0;
    if (on && start < 0) start = t;
    if (!on && start >= 0) {
      runs.push([start, t - 1]);
      start = -1;
    }
  }
  return runs;
}
