// Where a performance point falls on its video's picture: the pinhole camera of PerformanceCamera (at the origin,
// looking down −Z, Y up; Face Mesh fits its face geometry's pose for that camera), in [0, 1] of the image's width
// and height (x right, y down). Ratios only, so the points' unit does not matter. Framework-free.
import type { PerformanceCamera } from '../domain/performance';

/** The image position of (x, y, z), or null behind the camera or for a missing point. */
export function projectToImage(camera: PerformanceCamera, x: number, y: number, z: number): [number, number] | null {
  if (!(z < 0)) return null; // NaN (missing) or behind the camera
  const f = 1 / Math.tan((camera.verticalFovDegrees * Math.PI) / 360);
  const aspect = camera.imageWidth / camera.imageHeight;
  return [0.5 + (0.5 * f * x) / (-z * aspect), 0.5 - (0.5 * f * y) / -z];
}
