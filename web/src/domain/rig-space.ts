// The thesis' RigMorph space (METHOD.md "RigMorph", eq. 3.4–3.5) in the flat typed-array form the solver takes.
// For K corresponding rig points and N sliders: slider j has states B[j][0] < … < B[j][L_j] (stateValues) and, at
// each state, the positions of the K points with only slider j moved (statePositions). Neutral_rig is `neutral`.
// Free of React and three.js; produced by web/src/rig/, consumed by the WASM solver.

export interface RigSpace {
  /** Slider names, N of them, in solver order. */
  sliderNames: string[];
  /** K: number of corresponding points. */
  pointCount: number;
  /** N + 1 prefix offsets into the state arrays: slider j owns states [stateOffsets[j], stateOffsets[j+1]). */
  stateOffsets: Int32Array;
  /** B: every slider's state values, strictly increasing within a slider. Its range is [first, last]. */
  stateValues: Float64Array;
  /** A: for each state (in stateValues order), 3K coordinates (x, y, z per point). */
  statePositions: Float64Array;
  /** Neutral_rig: 3K coordinates of the points with every slider at rest. */
  neutral: Float64Array;
  /** Rest value of each slider (N); one of its states. */
  restValues: Float64Array;
}

export function sliderCount(space: RigSpace): number {
  return space.sliderNames.length;
}

/** Range [min, max] of slider j: its first and last state. */
export function sliderRange(space: RigSpace, j: number): [number, number] {
  return [space.stateValues[space.stateOffsets[j]], space.stateValues[space.stateOffsets[j + 1] - 1]];
}
