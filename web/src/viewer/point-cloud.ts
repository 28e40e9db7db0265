// The performance's tracked points as a 3D point cloud in the viewer: one round marker per point, coloured by zone,
// placed beside the rig or over it by a placement matrix (performance metres → rig world), moved to a frame of the
// performance in the render loop. Owns GPU resources: dispose().
import * as THREE from 'three';
import type { Performance } from '../domain/performance';

/** Zone colours shared by the cloud, the rig markers and the editor's list. */
export const ZONE_COLORS: Record<string, number> = {
  browL: 0xf2c14e,
  browR: 0xf2c14e,
  eyeL: 0x5bc0eb,
  eyeR: 0x5bc0eb,
  irisL: 0x3a86ff,
  irisR: 0x3a86ff,
  forehead: 0xc3a6ff,
  jaw: 0xff8c61,
  nose: 0x9bc53d,
  innerLips: 0xff5d8f,
  outerLips: 0xe55934,
  cheeks: 0x7fd1b9,
};
export const OTHER_ZONE_COLOR = 0xd0d0d0;
/** Diameter of a tracked point's marker, CSS pixels. */
export const POINT_PX = 8;
const MISSING_COLOR = new THREE.Color(0x555555);

export function zoneColor(zone: string): number {
  return ZONE_COLORS[zone] ?? OTHER_ZONE_COLOR;
}

let discTexture: THREE.DataTexture | null = null;

/** A soft-edged white disc, so points are round rather than square. Made once, in memory (no file to fetch). */
export function markerTexture(): THREE.DataTexture {
  if (discTexture) return discTexture;
  const size = 32;
  const data = new Uint8Array(size * size * 4);
  for (let y = 0; y < size; y++) {
    for (let x = 0; x < size; x++) {
      const r = Math.hypot(x + 0.5 - size / 2, y + 0.5 - size / 2) / (size / 2);
      const o = (y * size + x) * 4;
      const ring = r > 0.72 && r <= 1 ? 0.35 : 1; // a darker rim keeps a point readable over a light skin
      data.set([255 * ring, 255 * ring, 255 * ring, r <= 1 ? 255 : 0], o);
    }
  }
  discTexture = new THREE.DataTexture(data, size, size);
  discTexture.needsUpdate = true;
  return discTexture;
}

export class TrackedPointCloud {
  /** Its matrix is the placement; the points inside are in performance metres. */
  readonly object = new THREE.Group();
  readonly points: THREE.Points;
  private readonly selection: THREE.Points;
  private readonly positions: Float32Array;
  private readonly colors: Float32Array;
  private readonly zoneColors: THREE.Color[];
  private frame = -1;
  private selected = -1;

  constructor(
    readonly performance: Performance,
    private readonly neutral: ArrayLike<number>,
    zoneOfPoint: string[],
  ) {
    const k = performance.pointNames.length;
    this.positions = new Float32Array(k * 3);
    this.colors = new Float32Array(k * 3);
    this.zoneColors = zoneOfPoint.map((z) => new THREE.Color(zoneColor(z)));
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(this.positions, 3));
    geometry.setAttribute('color', new THREE.BufferAttribute(this.colors, 3));
    // Sizes in CSS pixels, whatever the distance: a marker must stay clickable when zoomed out.
    const material = new THREE.PointsMaterial({ size: POINT_PX, vertexColors: true, map: markerTexture(), alphaTest: 0.5, sizeAttenuation: false, depthTest: false });
    this.points = new THREE.Points(geometry, material);
    this.points.frustumCulled = false;
    this.points.renderOrder = 10;
    this.points.name = 'tracked-points';

    const selGeometry = new THREE.BufferGeometry();
    selGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3), 3));
    this.selection = new THREE.Points(selGeometry, new THREE.PointsMaterial({ size: POINT_PX * 2, sizeAttenuation: false, color: 0xffffff, map: markerTexture(), alphaTest: 0.5, depthTest: false, transparent: true, opacity: 0.9 }));
    this.selection.visible = false;
    this.selection.frustumCulled = false;
    this.selection.renderOrder = 9;
    this.object.add(this.points, this.selection);
    this.object.matrixAutoUpdate = false;
    this.setFrame(0);
  }

  /** Places the cloud in the rig's world (performance metres → world). */
  setPlacement(matrix: THREE.Matrix4): void {
    this.object.matrix.copy(matrix);
    this.object.matrixWorldNeedsUpdate = true;
    this.placementScale = new THREE.Vector3().setFromMatrixScale(matrix).x || 1;
  }

  /** World units per performance unit in the current placement (a raycast threshold is in performance units). */
  placementScale = 1;

  setZones(zoneOfPoint: string[]): void {
    zoneOfPoint.forEach((z, i) => this.zoneColors[i]?.setHex(zoneColor(z)));
    this.frame = -1;
  }

  /** Moves the points to a frame; a point missing there is drawn grey at its neutral position. */
  setFrame(frame: number): void {
    const p = this.performance;
    const t = Math.max(0, Math.min(p.frameCount - 1, Math.round(frame)));
    if (t === this.frame) return;
    this.frame = t;
    const k = p.pointNames.length;
    for (let i = 0; i < k; i++) {
      const o = (t * k + i) * 3;
      const missing = Number.isNaN(p.positions[o]);
      for (let a = 0; a < 3; a++) this.positions[i * 3 + a] = missing ? this.neutral[i * 3 + a] : p.positions[o + a];
      (missing ? MISSING_COLOR : this.zoneColors[i]).toArray(this.colors, i * 3);
    }
    this.points.geometry.attributes.position.needsUpdate = true;
    this.points.geometry.attributes.color.needsUpdate = true;
    this.updateSelection();
  }

  /** Draws the current frame again: its positions changed in place (live mode's one-frame performance). */
  refresh(): void {
    const t = this.frame;
    this.frame = -1;
    this.setFrame(Math.max(0, t));
  }

  select(point: number): void {
    this.selected = point;
    this.updateSelection();
  }

  /** World position of point i as drawn now. */
  worldPosition(i: number, out = new THREE.Vector3()): THREE.Vector3 {
    this.object.updateMatrixWorld();
    return out.fromArray(this.positions, i * 3).applyMatrix4(this.object.matrixWorld);
  }

  private updateSelection(): void {
    this.selection.visible = this.selected >= 0;
    if (this.selected < 0) return;
    const attribute = this.selection.geometry.attributes.position as THREE.BufferAttribute;
    attribute.setXYZ(0, this.positions[this.selected * 3], this.positions[this.selected * 3 + 1], this.positions[this.selected * 3 + 2]);
    attribute.needsUpdate = true;
  }

  dispose(): void {
    this.object.removeFromParent();
    this.points.geometry.dispose();
    (this.points.material as THREE.Material).dispose();
    this.selection.geometry.dispose();
    (this.selection.material as THREE.Material).dispose();
  }
}

/** Placement beside the rig: the cloud's neutral scaled to 0.6 of the face's height, set to the face's right (+X). */
export function besidePlacement(neutral: ArrayLike<number>, face: THREE.Box3): THREE.Matrix4 {
  const box = new THREE.Box3();
  const p = new THREE.Vector3();
  for (let i = 0; i < neutral.length / 3; i++) {
    if (Number.isFinite(neutral[i * 3])) box.expandByPoint(p.set(neutral[i * 3], neutral[i * 3 + 1], neutral[i * 3 + 2]));
  }
  if (box.isEmpty() || face.isEmpty()) return new THREE.Matrix4();
  const faceSize = face.getSize(new THREE.Vector3());
  const cloudSize = box.getSize(new THREE.Vector3());
  const scale = (faceSize.y * 0.6) / Math.max(cloudSize.y, 1e-9);
  // Its left edge a fifth of the face's width to the right of the face, at the face's height and front.
  const faceCentre = face.getCenter(new THREE.Vector3());
  const target = new THREE.Vector3(face.max.x + faceSize.x * 0.2 + (cloudSize.x * scale) / 2, faceCentre.y, face.max.z);
  const centre = box.getCenter(new THREE.Vector3()).multiplyScalar(scale);
  return new THREE.Matrix4().makeScale(scale, scale, scale).setPosition(target.sub(centre));
}

/** Placement over the rig from a similarity fit (dst ≈ s R src + t, R column-major). */
export function similarityPlacement(fit: { rotation: ArrayLike<number>; scale: number; translation: ArrayLike<number> }): THREE.Matrix4 {
  const r = fit.rotation;
  const s = fit.scale;
  const t = fit.translation;
  return new THREE.Matrix4().set(
    s * r[0], s * r[3], s * r[6], t[0],
    s * r[1], s * r[4], s * r[7], t[1],
    s * r[2], s * r[5], s * r[8], t[2],
    0, 0, 0, 1,
  );
}
