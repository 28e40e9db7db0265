// Live mode's tracked points in the viewer (docs/tracking.md "Live"): while live, the newest camera frame's 468
// points are drawn where the offline take's are (viewer/point-cloud.ts, the correspondence panel's placement: beside
// the rig, or over it by the similarity that brings the bound points onto their vertices), in place of the open
// take's, which come back when live mode ends. The placement is fitted once, on the first frame with a face (its
// points, as a take's neutral places the take's cloud); each later frame only moves the points.
import * as THREE from 'three';
import type { CorrespondenceMap } from '../domain/correspondence';
import type { Performance } from '../domain/performance';
import { correspondenceStore } from '../store/correspondence-store';
import { FACE_MESH_POINTS } from '../tracking/tracker-protocol';
import { besidePlacement, similarityPlacement, TrackedPointCloud } from '../viewer/point-cloud';
import { appController } from './app-controller';
import { correspondenceController } from './correspondence-controller';

export class LiveViewerPoints {
  private cloud: TrackedPointCloud | null = null;
  private readonly frame: Performance;
  private placed: 'beside' | 'over' | null = null;
  private run = 0;
  /** Live frames drawn in the viewer so far (the test hook's). */
  framesDrawn = 0;

  constructor(private readonly map: CorrespondenceMap) {
    this.frame = {
      source: 'live',
      pointNames: Array.from({ length: FACE_MESH_POINTS }, (_, i) => `P${i}`),
      fps: 30,
      frameCount: 1,
      positions: new Float32Array(FACE_MESH_POINTS * 3).fill(NaN),
      frameNumbers: Int32Array.of(0),
      times: Float64Array.of(0),
      layout: 'mediapipe-468',
    };
  }

  /** The newest frame's points (468 × 3, metres, the camera's space), or null: no face in it (the points hide). */
  update(points: Float32Array | null): void {
    const viewer = appController.viewer;
    if (!viewer) return;
    if (!points) {
      if (this.cloud) this.cloud.object.visible = false;
      viewer.requestRender();
      return;
    }
    this.frame.positions.set(points);
    if (!this.cloud) {
      const zones = new Map(this.map.points.map((p) => [p.name, p.zone]));
      this.cloud = new TrackedPointCloud(this.frame, Float32Array.from(points), this.frame.pointNames.map((n) => zones.get(n) ?? ''));
      this.cloud.object.name = 'live-points';
      viewer.overlay.add(this.cloud.object);
      correspondenceController.showTakePoints(false);
    }
    const wanted = correspondenceStore.getState().placement;
    if (this.placed !== wanted) this.place(wanted, points);
    this.cloud.object.visible = true;
    this.cloud.refresh();
    this.framesDrawn++;
    viewer.requestRender();
  }

  /** Places the cloud as the take's is placed, from this frame's points. */
  private place(placement: 'beside' | 'over', points: Float32Array): void {
    const viewer = appController.viewer;
    const cloud = this.cloud;
    if (!viewer || !cloud) return;
    this.placed = placement;
    cloud.setPlacement(besidePlacement(points, viewer.faceBox()));
    const rig = correspondenceController.rig;
    const solver = appController.solver;
    if (placement !== 'over' || !rig || !solver) return;
    // Over the rig: the similarity from the bound points to their vertices (correspondence-controller's align).
    const src: number[] = [];
    const dst: number[] = [];
    for (const p of this.map.points) {
      const i = /^P(\d+)$/.exec(p.name) ? Number(p.name.slice(1)) : -1;
      const at = p.vertex && i >= 0 && i < FACE_MESH_POINTS ? rig.worldPosition(p.vertex) : null;
      if (!at || !Number.isFinite(points[i * 3])) continue;
      src.push(points[i * 3], points[i * 3 + 1], points[i * 3 + 2]);
      dst.push(at.x, at.y, at.z);
    }
    if (src.length < 9) return;
    const run = this.run;
    void solver
      .request('fitSimilarity', { src: Float64Array.from(src), dst: Float64Array.from(dst), allowScale: true })
      .then((fit) => {
        if (run !== this.run || !fit || this.cloud !== cloud) return;
        cloud.setPlacement(similarityPlacement(fit));
        viewer.requestRender();
      })
      .catch(() => {});
  }

  /** Where point i is drawn now (world), for the test hook; null before the first frame with a face. */
  worldPosition(i: number): THREE.Vector3 | null {
    return this.cloud && this.cloud.object.visible ? this.cloud.worldPosition(i) : null;
  }

  /** Live mode ended: the live points go, the take's come back. */
  dispose(): void {
    this.run++;
    if (this.cloud) {
      this.cloud.dispose();
      this.cloud = null;
      correspondenceController.showTakePoints(true);
      appController.viewer?.requestRender();
    }
  }
}
