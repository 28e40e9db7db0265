// The viewer layer that shows, for the current frame, the tracked points carried onto the rig (coloured by their
// residual: green fits, red does not) and the fitted rig points f(S_t) (white), with a line from each tracked point
// to its fitted point. three.js objects only; the numbers come from fit-points.ts. Owns GPU resources: dispose().
import * as THREE from 'three';
import { markerTexture } from '../viewer/point-cloud';
import { levelRgb } from './error-strip';

export class FitOverlay {
  readonly object = new THREE.Group();
  private readonly tracked: THREE.Points;
  private readonly fitted: THREE.Points;
  private readonly links: THREE.LineSegments;
  private readonly trackedPositions: Float32Array;
  private readonly trackedColors: Float32Array;
  private readonly fittedPositions: Float32Array;
  private readonly linkPositions: Float32Array;

  /** `size`: marker size in world units (about 1.5 % of the face's width reads well). */
  constructor(readonly pointCount: number, size: number) {
    this.object.name = 'fit-overlay';
    this.trackedPositions = new Float32Array(3 * pointCount);
    this.trackedColors = new Float32Array(3 * pointCount);
    this.fittedPositions = new Float32Array(3 * pointCount);
    this.linkPositions = new Float32Array(6 * pointCount);
    const trackedGeometry = new THREE.BufferGeometry();
    trackedGeometry.setAttribute('position', new THREE.BufferAttribute(this.trackedPositions, 3));
    trackedGeometry.setAttribute('color', new THREE.BufferAttribute(this.trackedColors, 3));
    this.tracked = new THREE.Points(
      trackedGeometry,
      new THREE.PointsMaterial({ size, vertexColors: true, map: markerTexture(), alphaTest: 0.5, depthTest: false, transparent: true }),
    );
    const fittedGeometry = new THREE.BufferGeometry();
    fittedGeometry.setAttribute('position', new THREE.BufferAttribute(this.fittedPositions, 3));
    this.fitted = new THREE.Points(
      fittedGeometry,
      new THREE.PointsMaterial({ size: size * 0.6, color: 0xffffff, map: markerTexture(), alphaTest: 0.5, depthTest: false, transparent: true }),
    );
    const linkGeometry = new THREE.BufferGeometry();
    linkGeometry.setAttribute('position', new THREE.BufferAttribute(this.linkPositions, 3));
    this.links = new THREE.LineSegments(linkGeometry, new THREE.LineBasicMaterial({ color: 0xffffff, transparent: true, opacity: 0.5, depthTest: false }));
    // Drawn over the face so points inside the lips or under the lids stay visible.
    for (const o of [this.links, this.fitted, this.tracked]) {
      o.renderOrder = 10;
      o.frustumCulled = false;
      this.object.add(o);
    }
    this.object.visible = false;
  }

  /** tracked, fitted: 3K world positions (NaN: missing, hidden); levels: K residual levels in [0, 1]. */
  update(tracked: ArrayLike<number>, fitted: ArrayLike<number>, levels: ArrayLike<number>): void {
    for (let i = 0; i < this.pointCount; i++) {
      const missing = Number.isNaN(tracked[3 * i]);
      for (let a = 0; a < 3; a++) {
        const f = fitted[3 * i + a];
        // A missing point is parked on its fitted point, where its zero-length link and marker vanish under it.
        const p = missing ? f : tracked[3 * i + a];
        this.trackedPositions[3 * i + a] = p;
        this.fittedPositions[3 * i + a] = f;
        this.linkPositions[6 * i + a] = p;
        this.linkPositions[6 * i + 3 + a] = f;
      }
      this.trackedColors.set(levelRgb(missing ? NaN : levels[i]), 3 * i);
    }
    for (const o of [this.tracked, this.fitted, this.links]) {
      for (const attribute of Object.values(o.geometry.attributes)) (attribute as THREE.BufferAttribute).needsUpdate = true;
    }
  }

  setVisible(visible: boolean): void {
    this.object.visible = visible;
  }

  dispose(): void {
    this.object.removeFromParent();
    for (const o of [this.tracked, this.fitted, this.links]) {
      o.geometry.dispose();
      (o.material as THREE.Material).dispose();
    }
  }
}
