// The solved slider curves of a take, as stored in a glissoir.curves JSON file (docs/formats-curves.md): one value
// per slider per frame, the correction keys the artist set, and how the solve was made. Free of React and three.js.

export const CURVES_FORMAT = 'glissoir.curves';
export const CURVES_VERSION = 1;

export interface CurveTrack {
  name: string;
  min: number;
  max: number;
  /** One value per frame. */
  values: Float64Array;
}

/** A correction keyframe (thesis §3.4): slider values set by the artist at a frame. */
export interface CorrectionKeyRecord {
  frame: number;
  /** Slider name -> value; sliders not listed keep their automatic value at that frame. */
  values: Record<string, number>;
}

/** How the curves were made: settings and energies (eq. 3.7), as the CLI's solve reports them. */
export interface SolveRecord {
  neutral?: string;
  method?: string;
  realign?: number;
  realignMode?: string;
  smooth?: number;
  /** With smoothing: the two-sided sweeps after the causal pass (0 = causal only). */
  smoothSweeps?: number;
  /** With smoothing: the temporal model ('coupled' | 'directional' | 'global', core/temporal.h). */
  temporal?: string;
  sparsity?: number;
  zoneWeights?: Record<string, number>;
  /** Sum over frames of the squared distances to the fixed target (eq. 3.17), in rig units squared. */
  energyFixed?: number;
  /** The same against the realigned target (eq. 3.30). */
  energyRealigned?: number;
  seconds?: number;
  solver?: string;
  /** The CLI's: how its keys reached similar frames ('offset' | 'blend'; the app records it in `corrections.mode`). */
  correctionMode?: string;
  [extra: string]: unknown;
}

export interface CurvesDocument {
  fps: number;
  frameCount: number;
  /** Time of frame 0 in seconds (default 0). */
  startTime: number;
  sliders: CurveTrack[];
  corrections: CorrectionKeyRecord[];
  solve: SolveRecord;
  /** Per frame the actor's head rotation relative to the neutral, quaternion x, y, z, w in rig space ([4 t + c]). */
  head?: Float64Array;
}

/** Builds a document from slider-major values (slider j, frame t at [j * P + t]), clamping nothing. */
export function curvesFromSliderMajor(
  names: string[],
  ranges: [number, number][],
  values: Float64Array,
  frameCount: number,
  fps: number,
  extra: { startTime?: number; corrections?: CorrectionKeyRecord[]; solve?: SolveRecord; head?: Float64Array } = {},
): CurvesDocument {
  return {
    fps,
    frameCount,
    startTime: extra.startTime ?? 0,
    sliders: names.map((name, j) => ({
      name,
      min: ranges[j][0],
      max: ranges[j][1],
      values: values.slice(j * frameCount, (j + 1) * frameCount),
    })),
    corrections: extra.corrections ?? [],
    solve: extra.solve ?? {},
    ...(extra.head ? { head: extra.head } : {}),
  };
}
