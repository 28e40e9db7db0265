// The CPU rig evaluator: world-space positions of a list of rig vertices for slider values S. Same code in the
// browser and in Node. Order as glTF and three.js: relative morph targets in mesh space first, then linear blend
// skinning with the joints posed from the sliders (three's SkinnedMesh.applyBoneTransform), then the mesh's world
// matrix. Tested against three.js's own getVertexPosition on every demo rig (rig-evaluator.test.ts).
import * as THREE from 'three';
import type { VertexRef } from '../domain/correspondence';
import type { Rig, RigPrimitive } from './rig-model';
import { poseFromSliders, resolveOverrides, worldMatrices, type NodeOverride, type NodeOverrides, type RigPose } from './rig-pose';

export class VertexRefError extends Error {}

interface ResolvedRef {
  primitive: number;
  vertex: number;
}

/** Resolves a VertexRef to (rig primitive, vertex); the message names the ref and what is wrong with it. */
export function resolveVertexRef(rig: Rig, ref: VertexRef, what = 'vertex'): ResolvedRef {
  const mesh = rig.meshes.find((m) => m.key === ref.mesh);
  if (!mesh) {
    throw new VertexRefError(`${what}: ${rig.name} has no mesh "${ref.mesh}" (meshes: ${rig.meshes.map((m) => m.key).join(', ')})`);
  }
  const primitive = mesh.primitives.find((p) => rig.primitives[p].primitive === ref.primitive);
  if (primitive === undefined) {
    throw new VertexRefError(`${what}: mesh "${ref.mesh}" of ${rig.name} has no primitive ${ref.primitive} (it has ${mesh.primitives.length})`);
  }
  const count = rig.primitives[primitive].vertexCount;
  if (!Number.isInteger(ref.vertex) || ref.vertex < 0 || ref.vertex >= count) {
    throw new VertexRefError(`${what}: vertex ${ref.vertex} is out of range for mesh "${ref.mesh}" primitive ${ref.primitive} (0…${count - 1})`);
  }
  return { primitive, vertex: ref.vertex };
}

/** Every vertex of every primitive, in rig order: the "rig's own vertices". */
export function allVertexRefs(rig: Rig): VertexRef[] {
  const refs: VertexRef[] = [];
  for (const p of rig.primitives) {
    const key = rig.meshes[p.mesh].key;
    for (let v = 0; v < p.vertexCount; v++) refs.push({ mesh: key, primitive: p.primitive, vertex: v });
  }
  return refs;
}

const mA = new THREE.Matrix4();
const mB = new THREE.Matrix4();
const mC = new THREE.Matrix4();

/**
 * Per-primitive matrices for one pose: for an unskinned primitive its world matrix; for a skinned one, per joint k,
 * C_k = World_mesh · BindInv · World_joint_k · BoneInverse_k · Bind, so that world = Σ_k w_k C_k p.
 */
function primitiveMatrices(primitive: RigPrimitive, world: Float64Array): Float64Array {
  const meshWorld = new THREE.Matrix4().fromArray(world, 16 * primitive.node);
  const skin = primitive.skin;
  if (!skin) return Float64Array.from(meshWorld.elements);
  // "attached" meshes recompute bindMatrixInverse from their world matrix every frame (SkinnedMesh.updateMatrixWorld).
  const front = skin.attached ? new THREE.Matrix4() : meshWorld.clone().multiply(mA.fromArray(skin.bindMatrixInverse));
  const bind = new THREE.Matrix4().fromArray(skin.bindMatrix);
  const out = new Float64Array(16 * skin.joints.length);
  for (let k = 0; k < skin.joints.length; k++) {
    mB.fromArray(world, 16 * skin.joints[k]).multiply(mC.fromArray(skin.boneInverses, 16 * k));
    mA.copy(front).multiply(mB).multiply(bind);
    out.set(mA.elements, 16 * k);
  }
  return out;
}

/** Evaluates a fixed vertex list many times (the refs are resolved once). */
export class RigEvaluator {
  private readonly refs: ResolvedRef[];
  private readonly usedPrimitives: number[];

  constructor(
    readonly rig: Rig,
    vertexRefs: readonly VertexRef[],
  ) {
    this.refs = vertexRefs.map((ref, i) => resolveVertexRef(rig, ref, `vertex ref ${i}`));
    this.usedPrimitives = [...new Set(this.refs.map((r) => r.primitive))];
  }

  get count(): number {
    return this.refs.length;
  }

  /** Positions (3 per ref, world space) for a pose; see poseFromSliders for building one. */
  positionsForPose(pose: RigPose, out: Float64Array = new Float64Array(3 * this.refs.length)): Float64Array {
    const { rig } = this;
    const world = worldMatrices(rig, pose);
    const matrices = new Map<number, Float64Array>();
    for (const p of this.usedPrimitives) matrices.set(p, primitiveMatrices(rig.primitives[p], world));
    const activeTargets = new Map<number, number[]>();
    rig.meshes.forEach((_, m) => {
      const w = pose.weights[m];
      const active: number[] = [];
      for (let t = 0; t < w.length; t++) if (w[t] !== 0) active.push(t);
      activeTargets.set(m, active);
    });
    this.refs.forEach(({ primitive: pi, vertex: v }, i) => {
      const primitive = rig.primitives[pi];
      const weights = pose.weights[primitive.mesh];
      let x = primitive.positions[3 * v];
      let y = primitive.positions[3 * v + 1];
      let z = primitive.positions[3 * v + 2];
      for (const t of activeTargets.get(primitive.mesh)!) {
        const d = primitive.morphDeltas[t];
        if (!d) continue;
        x += weights[t] * d[3 * v];
        y += weights[t] * d[3 * v + 1];
        z += weights[t] * d[3 * v + 2];
      }
      const m = matrices.get(pi)!;
      let ox = 0;
      let oy = 0;
      let oz = 0;
      const skin = primitive.skin;
      if (!skin) {
        ox = m[0] * x + m[4] * y + m[8] * z + m[12];
        oy = m[1] * x + m[5] * y + m[9] * z + m[13];
        oz = m[2] * x + m[6] * y + m[10] * z + m[14];
      } else {
        for (let c = 0; c < 4; c++) {
          const w = skin.skinWeight[4 * v + c];
          if (w === 0) continue;
          const o = 16 * skin.skinIndex[4 * v + c];
          ox += w * (m[o] * x + m[o + 4] * y + m[o + 8] * z + m[o + 12]);
          oy += w * (m[o + 1] * x + m[o + 5] * y + m[o + 9] * z + m[o + 13]);
          oz += w * (m[o + 2] * x + m[o + 6] * y + m[o + 10] * z + m[o + 14]);
        }
      }
      out[3 * i] = ox;
      out[3 * i + 1] = oy;
      out[3 * i + 2] = oz;
    });
    return out;
  }

  /** Positions for slider values (one per rig.sliders) and optional node overrides. */
  positions(sliderValues: ArrayLike<number>, overrides?: NodeOverrides | [number, NodeOverride][], out?: Float64Array): Float64Array {
    return this.positionsForPose(poseFromSliders(this.rig, sliderValues, overrides), out);
  }
}

/**
 * posedPositions(S, refs): world-space positions, Float64Array(3K), of the vertices refs for slider values S
 * (in rig.sliders order). overrides replace node transforms after the sliders (e.g. the head's rigid motion).
 */
export function posedPositions(
  rig: Rig,
  sliderValues: ArrayLike<number>,
  vertexRefs: readonly VertexRef[],
  overrides?: NodeOverrides,
): Float64Array {
  return new RigEvaluator(rig, vertexRefs).positions(sliderValues, overrides ? resolveOverrides(rig, overrides) : undefined);
}
