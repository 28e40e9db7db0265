// Face Landmarker's normalised landmarks unprojected through a pinhole camera (docs/formats.md, docs/tracking.md
// "Tracker modes"). A landmark is (x, y) in [0, 1] of the picture — where the camera saw it — and z, its depth
// relative to the face on x's scale (a weak-perspective depth). Through a camera of vertical field of view φ, the
// focal length in pixels is f = (H/2) / tan(φ/2); a face whose outer eye corners (33, 263) are e pixels apart in the
// landmarks' own 3D (rotation-invariant) and 90 mm apart in reality is at the distance Z0 = f · 90 mm / e, where a
// pixel spans Z0 / f. Each point is then at the depth Z = Z0 + z·W · Z0/f and, by the pinhole model, at
// X = u · Z / f, Y = v · Z / f (u, v: pixels from the picture's centre). The result is the camera's space in
// centimetres, Y up, the camera at the origin looking down −Z (as Face Mesh's face geometry). Framework-free.

/** The landmarks of the outer eye corners, and an average adult's outer canthal width (the scale assumed). */
export const OUTER_EYE_CORNERS: [number, number] = [33, 263];
export const OUTER_CANTHAL_WIDTH_M = 0.09;

/** positions: P × K × 3 normalised (x, y, z), NaN where missing; returns P × K × 3 centimetres. */
export function unprojectLandmarks(normalised: Float64Array, K: number, width: number, height: number, verticalFovDegrees: number): Float64Array {
  const P = normalised.length / (K * 3);
  const f = height / 2 / Math.tan((verticalFovDegrees * Math.PI) / 360);
  const eyeCm = OUTER_CANTHAL_WIDTH_M * 100;
  const out = new Float64Array(normalised.length).fill(Number.NaN);
  const [a, b] = OUTER_EYE_CORNERS;
  for (let t = 0; t < P; t++) {
    const base = t * K * 3;
    const ia = base + a * 3;
    const ib = base + b * 3;
    const e = Math.hypot((normalised[ia] - normalised[ib]) * width, (normalised[ia + 1] - normalised[ib + 1]) * height, (normalised[ia + 2] - normalised[ib + 2]) * width);
    if (!(e > 0)) continue; // a frame without a face (NaN) stays missing
    const z0 = (f * eyeCm) / e;
    const perPixel = z0 / f;
    for (let k = 0; k < K; k++) {
      const i = base + k * 3;
      const u = (normalised[i] - 0.5) * width;
      const v = (normalised[i + 1] - 0.5) * height;
      const depth = z0 + normalised[i + 2] * width * perPixel;
      out[i] = (u * depth) / f;
      out[i + 1] = (-v * depth) / f;
      out[i + 2] = -depth;
    }
  }
  return out;
}
