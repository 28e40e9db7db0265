// Gathers what a solve needs from the app's loaded parts: the bound points of the correspondence map, in map order,
// give the rig vertices (→ RigSpace, eq. 3.4–3.5) and the columns of the performance (→ tracked points Ṽ), and their
// zones (→ per-zone neutral and realignment, eq. 3.24, 3.28–3.31). Unbound points are left out of the solve.
import type { CorrespondenceMap, VertexRef } from '../domain/correspondence';
import type { Performance } from '../domain/performance';
import type { RigSpace } from '../domain/rig-space';
import { buildRigSpace } from '../rig/rig-space-builder';
import type { Rig } from '../rig/rig-model';

export interface SolveInputs {
  space: RigSpace;
  /** Names of the K solved points, in solver order. */
  pointNames: string[];
  /** Frame-major 3·K·P positions of those points (NaN where missing). */
  positions: Float32Array;
  frameCount: number;
  fps: number;
  zoneIds: string[];
  /** Zone index of each solved point. */
  pointZone: Int32Array;
}

export function gatherSolveInputs(rig: Rig, performance: Performance, map: CorrespondenceMap): SolveInputs {
  const column = new Map(performance.pointNames.map((name, i) => [name, i]));
  const bound = map.points.filter((p): p is typeof p & { vertex: VertexRef } => p.vertex !== null);
  const missing = bound.filter((p) => !column.has(p.name));
  if (missing.length) {
    throw new Error(`solve: the map binds ${missing.length} point(s) that ${performance.source} does not have: ${missing.slice(0, 5).map((p) => p.name).join(', ')}`);
  }
  if (bound.length < 4) throw new Error(`solve: the map binds ${bound.length} point(s) of ${performance.source}; at least 4 are needed to align`);
  const k = bound.length;
  const kAll = performance.pointNames.length;
  const positions = new Float32Array(3 * k * performance.frameCount);
  for (let t = 0; t < performance.frameCount; t++) {
    bound.forEach((p, i) => {
      const src = (t * kAll + column.get(p.name)!) * 3;
      positions.set(performance.positions.subarray(src, src + 3), (t * k + i) * 3);
    });
  }
  const zoneIds = [...new Set(bound.map((p) => p.zone))];
  const zoneIndex = new Map(zoneIds.map((z, i) => [z, i]));
  return {
    space: buildRigSpace(rig, bound.map((p) => p.vertex)),
    pointNames: bound.map((p) => p.name),
    positions,
    frameCount: performance.frameCount,
    fps: performance.fps,
    zoneIds,
    pointZone: Int32Array.from(bound, (p) => zoneIndex.get(p.zone)!),
  };
}
