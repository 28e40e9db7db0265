// Auto-suggest (beyond the thesis): once MIN_ANCHORS points are bound by hand (eye corners, nose tip, mouth corners),
// align the performance's neutral to the rig with a similarity Procrustes fitted on those anchors (Umeyama; the
// same fit as METHOD.md §3.3.1 step 1, but on the anchors only, since only they are known to correspond) and propose
// for every unbound point the nearest candidate rig vertex to its aligned position. Free of React and three.js: the
// fit is injected (the WASM solver's fitSimilarity, through the worker in the app or directly under Node), and the
// rig is seen only as candidate vertices with rest positions.
import type { VertexRef } from '../domain/correspondence';
import type { EditableMap } from './map-editor';

export const MIN_ANCHORS = 5;

export interface SimilarityFit {
  /** 3x3 rotation, column-major: R(r, c) = rotation[r + 3c]. */
  rotation: ArrayLike<number>;
  scale: number;
  translation: ArrayLike<number>;
}

/** dst ≈ s R src + t, fitted on K point pairs (xyz triples). Null when undefined (degenerate anchors). */
export type FitSimilarity = (src: Float64Array, dst: Float64Array) => Promise<SimilarityFit | null>;

export interface CandidateVertices {
  refs: VertexRef[];
  /** 3M rest positions in rig (world) space, in refs' order. */
  positions: Float64Array;
}

export interface SuggestedBinding {
  name: string;
  vertex: VertexRef;
  /** Distance from the aligned tracked point to the proposed vertex, in rig units. */
  distance: number;
}

export interface Suggestion {
  fit: SimilarityFit;
  anchors: string[];
  /** RMS distance between the aligned anchors and their bound vertices, in rig units. */
  anchorRms: number;
  bindings: SuggestedBinding[];
}

export class AutoSuggestError extends Error {}

/** Applies x → s R x + t to one point. */
export function applySimilarity(fit: SimilarityFit, x: number, y: number, z: number, out: number[] = [0, 0, 0]): number[] {
  const r = fit.rotation;
  const s = fit.scale;
  out[0] = s * (r[0] * x + r[3] * y + r[6] * z) + fit.translation[0];
  out[1] = s * (r[1] * x + r[4] * y + r[7] * z) + fit.translation[1];
  out[2] = s * (r[2] * x + r[5] * y + r[8] * z) + fit.translation[2];
  return out;
}

/**
 * Proposes a vertex for every unbound point of the map.
 * - neutral: 3K performance neutral, in the map's point order (see neutral.ts).
 * - positionOf: rest position of a bound vertex in rig space, or null if the rig has no such vertex.
 */
export async function suggestBindings(
  map: EditableMap,
  neutral: ArrayLike<number>,
  candidates: CandidateVertices,
  positionOf: (ref: VertexRef) => ArrayLike<number> | null,
  fit: FitSimilarity,
): Promise<Suggestion> {
  const anchors: number[] = [];
  const rigAnchor: ArrayLike<number>[] = [];
  map.points.forEach((p, i) => {
    if (!p.vertex || !Number.isFinite(neutral[i * 3])) return;
    const position = positionOf(p.vertex);
    if (!position) throw new AutoSuggestError(`auto-suggest: point ${p.name} is bound to ${p.vertex.mesh}/${p.vertex.primitive}/${p.vertex.vertex}, which this rig does not have`);
    anchors.push(i);
    rigAnchor.push(position);
  });
  if (anchors.length < MIN_ANCHORS) {
    throw new AutoSuggestError(`auto-suggest needs at least ${MIN_ANCHORS} bound points (eye corners, nose tip, mouth corners); ${anchors.length} are bound`);
  }
  if (candidates.refs.length === 0) throw new AutoSuggestError('auto-suggest: the rig offers no candidate vertices');
  const src = new Float64Array(anchors.length * 3);
  const dst = new Float64Array(anchors.length * 3);
  anchors.forEach((i, a) => {
    for (let c = 0; c < 3; c++) {
      src[a * 3 + c] = neutral[i * 3 + c];
      dst[a * 3 + c] = rigAnchor[a][c];
    }
  });
  const similarity = await fit(src, dst);
  if (!similarity) throw new AutoSuggestError('auto-suggest: the bound points are collinear or coincide, so no alignment is defined; bind points that span the face');

  const aligned = [0, 0, 0];
  let squared = 0;
  anchors.forEach((i, a) => {
    applySimilarity(similarity, neutral[i * 3], neutral[i * 3 + 1], neutral[i * 3 + 2], aligned);
    for (let c = 0; c < 3; c++) squared += (aligned[c] - dst[a * 3 + c]) ** 2;
  });

  const bindings: SuggestedBinding[] = [];
  map.points.forEach((p, i) => {
    if (p.vertex || !Number.isFinite(neutral[i * 3])) return;
    applySimilarity(similarity, neutral[i * 3], neutral[i * 3 + 1], neutral[i * 3 + 2], aligned);
    const nearest = nearestCandidate(candidates.positions, aligned);
    bindings.push({ name: p.name, vertex: { ...candidates.refs[nearest.index] }, distance: Math.sqrt(nearest.squared) });
  });
  return {
    fit: similarity,
    anchors: anchors.map((i) => map.points[i].name),
    anchorRms: Math.sqrt(squared / anchors.length),
    bindings,
  };
}

function nearestCandidate(positions: Float64Array, p: number[]): { index: number; squared: number } {
  let best = -1;
  let bestSquared = Infinity;
  for (let m = 0; m < positions.length / 3; m++) {
    const dx = positions[m * 3] - p[0];
    const dy = positions[m * 3 + 1] - p[1];
    const dz = positions[m * 3 + 2] - p[2];
    const d = dx * dx + dy * dy + dz * dz;
    if (d < bestSquared) {
      bestSquared = d;
      best = m;
    }
  }
  return { index: best, squared: bestSquared };
}
