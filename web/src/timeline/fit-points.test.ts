import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { parseMap } from '../correspondence/map-io';
import { importPerformance } from '../performance/import-performance';
import { loadRig } from '../rig/load-rig';
import { loadGlissoirNode } from '../solver/wasm-node';
import { readShared } from '../export/test-fixtures';
import { evaluateRigSpace, fixedTarget } from './fit-points';
import { gatherSolveInputs } from './solve-inputs';
import { readArrayBuffer } from '../node/read-array-buffer';

const PUBLIC_RIGS = join(__dirname, '..', '..', '..', 'public', 'rigs');
const bytes = readArrayBuffer;

describe('fit points on the main thread', () => {
  it('f(S) and the fixed target equal the solver core’s evaluate and targets on the demo take', async () => {
    const { rig } = await loadRig(readShared('facecap.glb'), 'facecap.glb');
    const performance = importPerformance(bytes(join(PUBLIC_RIGS, 'facecap-track-97.csv')), 'facecap-track-97.csv');
    const map = parseMap(readFileSync(join(PUBLIC_RIGS, 'facecap97-facecap.map.json'), 'utf8'), 'facecap97-facecap.map.json');
    const inputs = gatherSolveInputs(rig, performance, map);
    const session = (await loadGlissoirNode()).createSession();
    session.setRigSpace(inputs.space);
    session.setZones(inputs.pointZone, inputs.zoneIds);
    session.setPerformance(inputs.space.pointCount, inputs.frameCount, inputs.positions);
    const neutral = session.estimateNeutral('rbf-zones');
    session.setSolveSettings({ method: 'fast', realign: 1 });
    session.solveRange(0, inputs.frameCount);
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
