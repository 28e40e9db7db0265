// A MediaPipe Face Landmarker JSON made from real geometry, since no real recording is in the shared data: the 3D
// landmarks of OpenFace_Test.csv seen through an orthographic 640 x 480 "camera" 400 mm wide. It has the JSON shape
// and the normalisation of a Face Landmarker result, NOT MediaPipe's 478-point topology: landmarks 33, 263, 1 and
// 152 are OpenFace's outer eye corners (36, 45), nose tip (30) and chin (8), as in MediaPipe; the others repeat or
// blend OpenFace points. Used by the tests and by scripts that write fixtures/openface-derived.mediapipe.json.
import { MEDIAPIPE_POINTS } from './read-mediapipe-json';

export const FIXTURE_IMAGE = { width: 640, height: 480, widthMm: 400 };

/** MediaPipe landmark index → [OpenFace point a, OpenFace point b, weight of b]. */
export function fixtureLandmarkSource(m: number): [number, number, number] {
  const anchors: Record<number, number> = { 33: 36, 263: 45, 1: 30, 152: 8 };
  if (anchors[m] !== undefined) return [anchors[m], anchors[m], 0];
  if (m < 68) return [m, m, 0];
  return [m % 68, (m * 5 + 1) % 68, ((m % 7) + 1) / 8];
}

/** Face Landmarker results for the given data rows of an OpenFace CSV; `noFace` rows get an empty faceLandmarks. */
export function mediapipeResultsFromOpenFace(csv: string, rows: number[], noFace: number[] = []): object {
  const lines = csv.trimEnd().split(/\r?\n/);
  const header = lines[0].split(',').map((c) => c.trim());
  const { width, height, widthMm } = FIXTURE_IMAGE;
  const frames = rows.map((row, t) => {
    const cells = lines[row].split(',').map(Number);
    const of = (axis: string, i: number) => cells[header.indexOf(`${axis}_${i}`)];
    const c = ['X', 'Y', 'Z'].map((a) => [...Array(68).keys()].reduce((s, i) => s + of(a, i), 0) / 68);
    const at = (a: number, b: number, w: number, axis: number) => {
      const name = 'XYZ'[axis];
      return of(name, a) * (1 - w) + of(name, b) * w - c[axis];
    };
    const landmarks = [...Array(MEDIAPIPE_POINTS).keys()].map((m) => {
      const [a, b, w] = fixtureLandmarkSource(m);
      return {
        x: round(0.5 + at(a, b, w, 0) / widthMm),
        y: round(0.5 + at(a, b, w, 1) / (widthMm * (height / width))),
        z: round(at(a, b, w, 2) / widthMm),
      };
    });
    return { timestampMs: Math.round((t * 1000) / 30), faceLandmarks: noFace.includes(row) ? [] : [landmarks] };
  });
  return { imageWidth: width, imageHeight: height, fps: 30, frames };
}

const round = (v: number) => Math.round(v * 1e7) / 1e7;
