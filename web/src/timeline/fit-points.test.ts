import { describe, expect, it } from 'vitest';
import { loadDemoTake, solvedSession } from './demo-take-fixture';
import { evaluateRigSpace, fixedTarget } from './fit-points';

describe('fit points on the main thread', () => {
  it('f(S) and the fixed target equal the solver core’s evaluate and targets on the demo take', async () => {
    const { inputs } = await loadDemoTake();
    const { session, neutral } = await solvedSession(inputs);
    const curves = session.curves();
    const n = session.sliderCount;
    const p = session.frameCount;
    const k3 = 3 * inputs.space.pointCount;
    let worstFit = 0;
    let worstTarget = 0;
    for (const t of [0, 77, 120, 250, 334]) {
      const values = Float64Array.from({ length: n }, (_, j) => curves[j * p + t]);
      const ours = evaluateRigSpace(inputs.space, values);
      const theirs = session.evaluate(values);
      for (let c = 0; c < k3; c++) worstFit = Math.max(worstFit, Math.abs(ours[c] - theirs[c]));
      const target = fixedTarget(inputs.space, { ...neutral, pointZone: inputs.pointZone }, inputs.positions.subarray(t * k3, (t + 1) * k3));
      const reference = session.targets(t);
      for (let c = 0; c < k3; c++) if (!Number.isNaN(reference[c])) worstTarget = Math.max(worstTarget, Math.abs(target[c] - reference[c]));
    }
    session.dispose();
    expect(worstFit).toBeLessThan(1e-9);
    expect(worstTarget).toBeLessThan(1e-6);
  });
});
