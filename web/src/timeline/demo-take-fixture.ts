// Test fixture: the demo take the app opens with (facecap's own 97-point track, public/rigs/facecap-track-97.csv,
// bound to facecap by public/rigs/facecap97-facecap.map.json) as the solver's inputs, and solved by the fast method
// as the worker does.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { parseMap } from '../correspondence/map-io';
import type { CorrespondenceMap } from '../domain/correspondence';
import type { Performance } from '../domain/performance';
import { readShared } from '../export/test-fixtures';
import { readArrayBuffer } from '../node/read-array-buffer';
import { importPerformance } from '../performance/import-performance';
import { loadRig } from '../rig/load-rig';
import type { Rig } from '../rig/rig-model';
import type { NeutralMethod, SolverSession } from '../solver/glissoir-api';
import { loadGlissoirNode } from '../solver/wasm-node';
import { gatherSolveInputs, type SolveInputs } from './solve-inputs';

const PUBLIC_RIGS = join(__dirname, '..', '..', '..', 'public', 'rigs');
export const DEMO_TRACK = 'facecap-track-97.csv';
export const DEMO_MAP = 'facecap97-facecap.map.json';

export interface DemoTake {
  rig: Rig;
  performance: Performance;
  map: CorrespondenceMap;
  inputs: SolveInputs;
}

export async function loadDemoTake(): Promise<DemoTake> {
  const { rig } = await loadRig(readShared('facecap.glb'), 'facecap.glb');
  const performance = importPerformance(readArrayBuffer(join(PUBLIC_RIGS, DEMO_TRACK)), DEMO_TRACK);
  const map = parseMap(readFileSync(join(PUBLIC_RIGS, DEMO_MAP), 'utf8'), DEMO_MAP);
  return { rig, performance, map, inputs: gatherSolveInputs(rig, performance, map) };
}

/** A session holding `inputs`, solved over every frame (fast method, realigned); returns the neutral it estimated. */
export async function solvedSession(inputs: SolveInputs, neutralMethod: NeutralMethod = 'rbf-zones') {
  const session: SolverSession = (await loadGlissoirNode()).createSession();
  session.setRigSpace(inputs.space);
  session.setZones(inputs.pointZone, inputs.zoneIds);
  session.setPerformance(inputs.space.pointCount, inputs.frameCount, inputs.positions);
  const neutral = session.estimateNeutral(neutralMethod);
  session.setSolveSettings({ method: 'fast', realign: 1 });
  session.solveRange(0, inputs.frameCount);
  return { session, neutral };
}
