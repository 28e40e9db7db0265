// Puts a performance, a correspondence map and a rig space into the solver's order: the points the map binds,
// in map order, with their zones. Platform-free (no WASM, no three.js): the CLI and the app both call it.
import type { CorrespondenceMap, VertexRef } from '../domain/correspondence';
import type { Performance } from '../domain/performance';

export interface RetargetPoints {
  /** Names of the bound points, in solver order (the map's order, unbound points left out). */
  names: string[];
  /** Their rig vertices, for buildRigSpace. */
  vertices: VertexRef[];
  /** Frame-major 3K x P positions in solver order (NaN = missing). */
  positions: Float32Array;
  frameCount: number;
  /** The points are in one camera's frame, at the origin (a video tracker's take: Performance.camera): the solve
   * weighs their depth by SolveSettings.depthWeight. */
  camera: boolean;
  /** Zone of each point (index into zoneNames). */
  pointZone: Int32Array;
  zoneNames: string[];
  /** Each zone's weight as the map gives it (Zone.weight, 1 when absent; a merged zone: its zones' mean), before the
   *  solve settings' overrides (solveZoneWeights). */
  zoneWeights: Float64Array;
  /** What was adjusted (unbound points, small zones merged). */
  notes: string[];
}

/** A zone needs three points for its alignment (eq. 3.24); smaller ones are merged. */
export const MIN_ZONE_POINTS = 3;

export class RetargetInputError extends Error {}

/**
 * Matches the map's bound points to the performance's points by name. Errors name the files and the points:
 * a map point missing from the performance, no bound point at all.
 */
export function retargetPoints(
  performance: Performance,
  map: CorrespondenceMap,
  mapFile: string,
): RetargetPoints {
  const index = new Map(performance.pointNames.map((n, i) => [n, i]));
  const bound = map.points.filter((p) => p.vertex !== null);
  const notes: string[] = [];
  const unbound = map.points.length - bound.length;
  if (unbound > 0) notes.push(`${mapFile}: ${unbound} unbound point(s) left out`);
  if (bound.length < MIN_ZONE_POINTS)
    throw new RetargetInputError(`${mapFile}: ${bound.length} bound point(s); the solver needs at least ${MIN_ZONE_POINTS}`);
  const missing = bound.filter((p) => !index.has(p.name)).map((p) => p.name);
  if (missing.length > 0) {
    const shown = missing.slice(0, 8).map((n) => `"${n}"`).join(', ');
    throw new RetargetInputError(
      `${mapFile}: ${missing.length} point(s) of the map are not in the performance ${performance.source}: ${shown}${missing.length > 8 ? ', …' : ''}`,
    );
  }
  const k = bound.length;
  const p = performance.frameCount;
  const kIn = performance.pointNames.length;
  const positions = new Float32Array(3 * k * p);
  const source = bound.map((b) => index.get(b.name)!);
  for (let t = 0; t < p; t++) {
    for (let i = 0; i < k; i++) {
      const from = (t * kIn + source[i]) * 3;
      const to = (t * k + i) * 3;
      positions[to] = performance.positions[from];
      positions[to + 1] = performance.positions[from + 1];
      positions[to + 2] = performance.positions[from + 2];
    }
  }

  // Zones in the map's zone order; those with fewer than 3 bound points go to one "merged" zone, itself folded
  // into the largest zone if still too small.
  const counts = new Map<string, number>();
  for (const b of bound) counts.set(b.zone, (counts.get(b.zone) ?? 0) + 1);
  const order = [...map.zones.map((z) => z.id), ...[...counts.keys()].filter((z) => !map.zones.some((m) => m.id === z))];
  const small = order.filter((z) => (counts.get(z) ?? 0) > 0 && counts.get(z)! < MIN_ZONE_POINTS);
  const kept = order.filter((z) => (counts.get(z) ?? 0) >= MIN_ZONE_POINTS);
  const smallTotal = small.reduce((n, z) => n + counts.get(z)!, 0);
  let target: string | null = null;
  if (small.length > 0) {
    if (smallTotal >= MIN_ZONE_POINTS || kept.length === 0) {
      target = small.join('+');
      kept.push(target);
    } else {
      target = kept.reduce((a, b) => (counts.get(b)! > counts.get(a)! ? b : a));
    }
    notes.push(`zones with fewer than ${MIN_ZONE_POINTS} points (${small.join(', ')}) merged into "${target}"`);
  }
  const zoneIndex = new Map(kept.map((z, i) => [z, i]));
  const mapWeight = (z: string) => map.zones.find((m) => m.id === z)?.weight ?? 1;
  const zoneWeights = Float64Array.from(kept, (z) => {
    const parts = z === target && small.length > 0 && !counts.has(z) ? small : [z];
    return parts.reduce((sum, part) => sum + mapWeight(part), 0) / parts.length;
  });
  const pointZone = Int32Array.from(bound.map((b) => zoneIndex.get(small.includes(b.zone) ? target! : b.zone)!));
  return {
    names: bound.map((b) => b.name),
    vertices: bound.map((b) => b.vertex!),
    positions,
    frameCount: p,
    camera: performance.camera !== undefined,
    pointZone,
    zoneNames: kept,
    zoneWeights,
    notes,
  };
}

/**
 * The weight of each of the points' zones in the solve: the solve settings' (the user's, `--zone-weight`) where they
 * name the zone, else the map's (RetargetPoints.zoneWeights), else 1. The app, the CLI and live mode all weigh the
 * zones through this.
 */
export function solveZoneWeights(points: Pick<RetargetPoints, 'zoneNames'> & { zoneWeights?: ArrayLike<number> }, overrides: Readonly<Record<string, number>> = {}): Float64Array {
  return Float64Array.from(points.zoneNames, (z, i) => overrides[z] ?? points.zoneWeights?.[i] ?? 1);
}
