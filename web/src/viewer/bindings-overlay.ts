// The bindings drawn in the viewer: a marker on each bound rig vertex (zone colour), and a line from a tracked point
// to its vertex — for the selected and the hovered point always, for every bound point when "all links" is on (useful with the cloud
// over the face, where the lines show how far each point is from its vertex). Updated in the render loop, because
// the rig may be posed (sliders) and the cloud moves with the timeline. Owns GPU resources: dispose().
import * as THREE from 'three';
import type { PointBinding } from '../domain/correspondence';
import { markerTexture, POINT_PX, zoneColor, type TrackedPointCloud } from './point-cloud';
import type { RigVertices } from './rig-vertices';

const scratch = new THREE.Vector3();
const scratchB = new THREE.Vector3();

export class BindingsOverlay {
  readonly object = new THREE.Group();
  private readonly markers: THREE.Points;
  private readonly lines: THREE.LineSegments;
  private capacity = 0;

  constructor() {
    this.markers = new THREE.Points(new THREE.BufferGeometry(), new THREE.PointsMaterial({ size: POINT_PX - 2, sizeAttenuation: false, vertexColors: true, map: markerTexture(), alphaTest: 0.5, depthTest: false }));
    this.markers.frustumCulled = false;
    this.markers.renderOrder = 11;
    this.markers.name = 'bound-vertices';
    this.lines = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0xffffff, transparent: true, opacity: 0.55, depthTest: false }));
    this.lines.frustumCulled = false;
    this.lines.renderOrder = 12;
    this.object.add(this.markers, this.lines);
  }

  private ensureCapacity(k: number): void {
    if (k <= this.capacity) return;
    this.capacity = k;
    this.markers.geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(k * 3), 3));
    this.markers.geometry.setAttribute('color', new THREE.BufferAttribute(new Float32Array(k * 3), 3));
    this.lines.geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(k * 6), 3));
  }

  /** Redraws markers and lines for the map's points (in performance order, as the cloud). */
  update(points: PointBinding[], rig: RigVertices, cloud: TrackedPointCloud | null, options: { selected: number; hovered: number; allLinks: boolean }): void {
    this.ensureCapacity(points.length);
    const mPos = this.markers.geometry.attributes.position as THREE.BufferAttribute;
    const mCol = this.markers.geometry.attributes.color as THREE.BufferAttribute;
    const lPos = this.lines.geometry.attributes.position as THREE.BufferAttribute;
    const color = new THREE.Color();
    let m = 0;
    let l = 0;
    points.forEach((p, i) => {
      if (!p.vertex) return;
      const at = rig.worldPosition(p.vertex, scratch);
      if (!at) return;
      color.setHex(i === options.selected ? 0xffffff : zoneColor(p.zone));
      mPos.setXYZ(m, at.x, at.y, at.z);
      mCol.setXYZ(m, color.r, color.g, color.b);
      m++;
      if (cloud && (options.allLinks || i === options.selected || i === options.hovered)) {
        const from = cloud.worldPosition(i, scratchB);
        lPos.setXYZ(l * 2, from.x, from.y, from.z);
        lPos.setXYZ(l * 2 + 1, at.x, at.y, at.z);
        l++;
      }
    });
    this.markers.geometry.setDrawRange(0, m);
    this.lines.geometry.setDrawRange(0, l * 2);
    mPos.needsUpdate = true;
    mCol.needsUpdate = true;
    lPos.needsUpdate = true;
  }

  dispose(): void {
    this.object.removeFromParent();
    this.markers.geometry.dispose();
    (this.markers.material as THREE.Material).dispose();
    this.lines.geometry.dispose();
    (this.lines.material as THREE.Material).dispose();
  }
}
