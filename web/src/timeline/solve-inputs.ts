// Gathers what a solve needs from the app's loaded parts: the solver's points (retargetPoints: the
// map's bound points in map order, with zones, small zones merged) and the RigSpace over their rig vertices
// (eq. 3.4–3.5, web/src/rig/rig-space-builder.ts).
import type { CorrespondenceMap } from '../domain/correspondence';
import type { Performance } from '../domain/performance';
import type { RigSpace } from '../domain/rig-space';
import { buildRigSpace } from '../rig/rig-space-builder';
import type { Rig } from '../rig/rig-model';
import { retargetPoints } from '../solver/retarget-input';

export interface SolveInputs {
  space: RigSpace;
  /** Names of the K solved points, in solver order. */
  pointNames: string[];
  /** Frame-major 3·K·P positions of those points (NaN where missing). */
  positions: Float32Array;
  frameCount: number;
  /** The points are a camera's (RetargetPoints.camera): the solve weighs their depth. */
  camera: boolean;
  fps: number;
  zoneIds: string[];
  /** Each zone's weight as the map gives it (RetargetPoints.zoneWeights; the settings override it: solveZoneWeights). */
  zoneWeights: Float64Array;
  /** Zone index of each solved point. */
  pointZone: Int32Array;
  notes: string[];
}

export function gatherSolveInputs(rig: Rig, performance: Performance, map: CorrespondenceMap, mapFile = 'the correspondence map'): SolveInputs {
  const points = retargetPoints(performance, map, mapFile);
  return {
    space: buildRigSpace(rig, points.vertices),
    pointNames: points.names,
    positions: points.positions,
    frameCount: points.frameCount,
    camera: points.camera,
    fps: performance.fps,
    zoneIds: points.zoneNames,
    zoneWeights: points.zoneWeights,
    pointZone: points.pointZone,
    notes: points.notes,
  };
}
