// Rig vertices as the correspondence map addresses them (VertexRef: glTF mesh name or "#<index>", primitive,
// vertex; web/src/domain/correspondence.ts), found from three.js objects through gltf.parser.associations — the
// same rule as web/src/rig/build-rig.ts, so a map means the same vertex in the app, the CLI and the solver.
// Positions are the mesh as currently posed (morphs and skinning applied by three.js' getVertexPosition), in world
// space.
import * as THREE from 'three';
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import type { VertexRef } from '../domain/correspondence';
import type { CandidateVertices } from '../correspondence/auto-suggest';

interface Association {
  meshes?: number;
  primitives?: number;
}

const scratch = new THREE.Vector3();
const scratchA = new THREE.Vector3();

/** glTF mesh names as VertexRef spells them: the name when present and unique, else "#<index>". */
export function meshKeys(gltf: GLTF): string[] {
  const defs = ((gltf.parser.json as { meshes?: { name?: string }[] }).meshes ?? []);
  const counts = new Map<string, number>();
  for (const def of defs) if (def.name) counts.set(def.name, (counts.get(def.name) ?? 0) + 1);
  return defs.map((def, i) => (def.name && counts.get(def.name) === 1 && !def.name.startsWith('#') ? def.name : `#${i}`));
}

export class RigVertices {
  private readonly byKey = new Map<string, THREE.Mesh>();
  private readonly refOf = new Map<THREE.Mesh, { mesh: string; primitive: number }>();

  constructor(gltf: GLTF) {
    const keys = meshKeys(gltf);
    gltf.scene.traverse((object) => {
      const mesh = object as THREE.Mesh;
      if (!mesh.isMesh) return;
      const a = gltf.parser.associations.get(mesh) as Association | undefined;
      if (a?.meshes === undefined || a.primitives === undefined) return;
      const key = `${keys[a.meshes]}/${a.primitives}`;
      if (this.byKey.has(key)) return; // an instanced mesh: references address its first instance
      this.byKey.set(key, mesh);
      this.refOf.set(mesh, { mesh: keys[a.meshes], primitive: a.primitives });
    });
  }

  /** The three.js Mesh of a primitive, or null when the rig has none such. */
  meshOf(ref: { mesh: string; primitive: number }): THREE.Mesh | null {
    return this.byKey.get(`${ref.mesh}/${ref.primitive}`) ?? null;
  }

  /** The VertexRef of vertex `index` of a three.js mesh of this rig, or null for foreign objects. */
  refFor(mesh: THREE.Object3D, index: number): VertexRef | null {
    const prim = this.refOf.get(mesh as THREE.Mesh);
    return prim ? { ...prim, vertex: index } : null;
  }

  /** World position of a vertex as posed now; null when the rig has no such vertex. */
  worldPosition(ref: VertexRef, out = new THREE.Vector3()): THREE.Vector3 | null {
    const mesh = this.meshOf(ref);
    if (!mesh || ref.vertex >= mesh.geometry.getAttribute('position').count) return null;
    return mesh.getVertexPosition(ref.vertex, out).applyMatrix4(mesh.matrixWorld);
  }

  /** The meshes that can be picked (every primitive of the rig). */
  meshes(): THREE.Mesh[] {
    return [...this.byKey.values()];
  }

  /**
   * The face's skin, where tracked points are bound: the primitives with morph targets when the rig has any (so
   * eyeballs and teeth, which would hide the lid corners and lips, are not picked), else the primitive with the
   * most vertices inside the face box (the head of a skinned body, not its lashes or the body).
   */
  faceSkin(face: THREE.Box3): THREE.Mesh[] {
    const meshes = this.meshes();
    const morphed = meshes.filter((m) => (m.morphTargetInfluences?.length ?? 0) > 0);
    if (morphed.length > 0) return morphed;
    let best: THREE.Mesh | null = null;
    let bestCount = 0;
    for (const mesh of meshes) {
      const count = mesh.geometry.getAttribute('position').count;
      let inside = 0;
      for (let v = 0; v < count; v++) if (face.containsPoint(mesh.getVertexPosition(v, scratch).applyMatrix4(mesh.matrixWorld))) inside++;
      if (inside > bestCount) {
        best = mesh;
        bestCount = inside;
      }
    }
    return best ? [best] : meshes;
  }

  /** The vertex of a raycast hit: the corner of the hit triangle nearest to the hit point. */
  pickedVertex(hit: THREE.Intersection): VertexRef | null {
    const mesh = hit.object as THREE.Mesh;
    if (!hit.face || !this.refOf.has(mesh)) return null;
    let best = -1;
    let bestDistance = Infinity;
    for (const index of [hit.face.a, hit.face.b, hit.face.c]) {
      mesh.getVertexPosition(index, scratchA).applyMatrix4(mesh.matrixWorld);
      const d = scratchA.distanceToSquared(hit.point);
      if (d < bestDistance) {
        bestDistance = d;
        best = index;
      }
    }
    return this.refFor(mesh, best);
  }

  /** Every vertex of the given primitives, with world positions: what auto-suggest may propose. */
  candidates(primitives: { mesh: string; primitive: number }[]): CandidateVertices {
    const refs: VertexRef[] = [];
    const values: number[] = [];
    const seen = new Set<string>();
    for (const p of primitives) {
      const key = `${p.mesh}/${p.primitive}`;
      const mesh = this.byKey.get(key);
      if (!mesh || seen.has(key)) continue;
      seen.add(key);
      mesh.updateMatrixWorld(true);
      const count = mesh.geometry.getAttribute('position').count;
      for (let v = 0; v < count; v++) {
        mesh.getVertexPosition(v, scratch).applyMatrix4(mesh.matrixWorld);
        refs.push({ mesh: p.mesh, primitive: p.primitive, vertex: v });
        values.push(scratch.x, scratch.y, scratch.z);
      }
    }
    return { refs, positions: Float64Array.from(values) };
  }
}
