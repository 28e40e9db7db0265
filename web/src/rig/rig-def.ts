// The sidecar NAME.rig.json (docs/rigs.md): declares sliders for a glTF that has no "slider:" clips (per state: joint
// rotation/translation, morph weights; min, max, rest), and renames, zones and hides the rig's sliders. Validated
// against RIG_DEF_SCHEMA (rig-def-schema.ts) with ajv, then against the rig (joints and targets must exist); every message names the
// file and the field path.
import * as THREE from 'three';
import { parseJsonText } from '../domain/json-text';
import validateRigDef from './rig-def-validate.generated.js';
import type { Rig, RigSlider, SliderJointChannel, SliderMorphChannel } from './rig-model';
import { restPose, worldMatrices } from './rig-pose';
import { zoneForSliderName } from './slider-zones';

export interface JointStateDef {
  /** Rotation in degrees, Euler XYZ about the rig's world axes at rest (Y up, face toward +Z), around the joint. */
  rotate?: [number, number, number];
  /** Translation in world units (metres for Rocketbox) along the rig's world axes at rest. */
  translate?: [number, number, number];
  /** World point (rig rest coordinates) that rotate turns about; default the joint itself (e.g. an eye's centre for a lid). */
  pivot?: [number, number, number];
  /** Absolute local rotation quaternion x y z w (as glTF stores it); excludes rotate. */
  rotation?: [number, number, number, number];
  /** Absolute local translation; excludes translate. */
  translation?: [number, number, number];
  /** Absolute local scale. */
  scale?: [number, number, number];
}

export interface SliderStateDef {
  value: number;
  joints?: Record<string, JointStateDef>;
  morphs?: Record<string, number>;
}

export interface SliderDef {
  name: string;
  zone?: string;
  hidden?: boolean;
  min?: number;
  max?: number;
  rest?: number;
  states: SliderStateDef[];
}

export interface SliderAdjustDef {
  rename?: string;
  zone?: string;
  hidden?: boolean;
}

export interface RigDef {
  format: 'glissoir.rig';
  version: 1;
  rig?: string;
  /** Keep one slider per morph target (default true). */
  morphSliders?: boolean;
  sliders?: SliderDef[];
  /** Keyed by the slider's current name (morph target, clip or sidecar slider). */
  adjust?: Record<string, SliderAdjustDef>;
}

export class RigDefError extends Error {}

/** Parses and validates a sidecar's text; errors name the file and the JSON path. */
export function parseRigDef(text: string, fileName: string): RigDef {
  const data = parseJsonText(text, (place) => new RigDefError(`${fileName}: not valid JSON (${place})`));
  // The validator is ajv's standalone code for RIG_DEF_SCHEMA, generated ahead of time (no eval under the app's CSP).
  if (!validateRigDef(data)) {
    const details = (validateRigDef.errors ?? []).slice(0, 5).map((e) => `${e.instancePath || '/'} ${e.message}${e.params && 'additionalProperty' in e.params ? ` ("${String(e.params.additionalProperty)}")` : ''}`);
    throw new RigDefError(`${fileName}: ${details.join('; ')}`);
  }
  return data as RigDef;
}

const qWorldParent = new THREE.Quaternion();
const qDelta = new THREE.Quaternion();
const euler = new THREE.Euler();
const parentWorld = new THREE.Matrix4();
const parentLinearInverse = new THREE.Matrix3();
const scratchVector = new THREE.Vector3();
const scratchScale = new THREE.Vector3();
const scratchPosition = new THREE.Vector3();

/** The joint's local TRS for one state: world-axis deltas (rotate, translate) turned into the joint's local frame. */
function resolveJointState(rig: Rig, restWorld: Float64Array, node: number, state: JointStateDef): { t: number[]; r: number[]; s: number[] } {
  const rest = rig.nodes[node];
  if (rest.parent >= 0) parentWorld.fromArray(restWorld, 16 * rest.parent);
  else parentWorld.identity();
  const r = new THREE.Quaternion().fromArray(state.rotation ?? rest.restRotation);
  if (state.rotate) {
    // World rotation D applied to the joint's world rest rotation P·q0: new local = P⁻¹ D P q0.
    parentWorld.decompose(scratchPosition, qWorldParent, scratchScale);
    euler.set(...(state.rotate.map((d) => THREE.MathUtils.degToRad(d)) as [number, number, number]), 'XYZ');
    qDelta.setFromEuler(euler);
    r.premultiply(qWorldParent.clone().invert().multiply(qDelta).multiply(qWorldParent));
  }
  const t = new THREE.Vector3().fromArray(state.translation ?? rest.restTranslation);
  // World-space displacement of the joint's origin: the translate, plus the swing of a rotation about a pivot
  // (c + D (p − c) − p), taken into the parent's frame.
  const move = new THREE.Vector3().fromArray(state.translate ?? [0, 0, 0]);
  if (state.rotate && state.pivot) {
    const jointWorld = scratchPosition.fromArray(rest.restTranslation).applyMatrix4(parentWorld);
    const pivot = new THREE.Vector3().fromArray(state.pivot);
    move.add(jointWorld.clone().sub(pivot).applyQuaternion(qDelta).add(pivot).sub(jointWorld));
  }
  if (move.lengthSq() > 0) {
    parentLinearInverse.setFromMatrix4(parentWorld).invert();
    t.add(scratchVector.copy(move).applyMatrix3(parentLinearInverse));
  }
  return { t: t.toArray(), r: r.toArray(), s: state.scale ?? [...rest.restScale] };
}

function sliderFromDef(rig: Rig, restWorld: Float64Array, def: SliderDef, where: string): RigSlider {
  const values = def.states.map((s) => s.value);
  for (let s = 1; s < values.length; s++) {
    if (!(values[s] > values[s - 1])) throw new RigDefError(`${where}.states[${s}].value: state values must increase (${values[s - 1]} then ${values[s]})`);
  }
  const first = values[0];
  const last = values[values.length - 1];
  if (def.min !== undefined && def.min !== first) throw new RigDefError(`${where}.min: ${def.min} must equal the first state's value ${first}`);
  if (def.max !== undefined && def.max !== last) throw new RigDefError(`${where}.max: ${def.max} must equal the last state's value ${last}`);
  const rest = def.rest ?? (values.includes(0) ? 0 : first);
  if (!values.includes(rest)) throw new RigDefError(`${where}.rest: ${rest} is not one of the states (${values.join(', ')})`);

  const jointNames = new Set(def.states.flatMap((s) => Object.keys(s.joints ?? {})));
  const joints: SliderJointChannel[] = [...jointNames].map((jointName) => {
    const node = rig.nodes.findIndex((n) => n.gltfIndex >= 0 && (n.name === jointName || n.object.userData.name === jointName));
    if (node < 0) throw new RigDefError(`${where}: joint "${jointName}" is not a node of ${rig.name}`);
    const channel: SliderJointChannel = {
      node,
      translation: new Float64Array(3 * values.length),
      rotation: new Float64Array(4 * values.length),
      scale: new Float64Array(3 * values.length),
    };
    def.states.forEach((state, s) => {
      const { t, r, s: scale } = resolveJointState(rig, restWorld, node, state.joints?.[jointName] ?? {});
      channel.translation.set(t, 3 * s);
      channel.rotation.set(r, 4 * s);
      channel.scale.set(scale, 3 * s);
    });
    return channel;
  });

  const targetNames = new Set(def.states.flatMap((s) => Object.keys(s.morphs ?? {})));
  const morphs: SliderMorphChannel[] = [...targetNames].flatMap((targetName) => {
    const found = rig.meshes.flatMap((mesh, m) => {
      const target = mesh.targetNames.indexOf(targetName);
      return target < 0 ? [] : [{ mesh: m, target }];
    });
    if (found.length === 0) throw new RigDefError(`${where}: morph target "${targetName}" is in no mesh of ${rig.name}`);
    return found.map(({ mesh, target }) => ({
      mesh,
      target,
      weights: Float64Array.from(def.states, (state) => state.morphs?.[targetName] ?? 0),
    }));
  });

  return { name: def.name, zone: def.zone ?? zoneForSliderName(def.name), hidden: def.hidden ?? false, states: values, rest, joints, morphs, source: 'sidecar' };
}

/** Applies a validated sidecar to a rig: drops morph sliders if asked, adds its sliders, then its adjustments. */
export function applyRigDef(rig: Rig, def: RigDef, fileName: string): void {
  if (def.morphSliders === false) rig.sliders = rig.sliders.filter((s) => s.source !== 'morph');
  const restWorld = worldMatrices(rig, restPose(rig));
  (def.sliders ?? []).forEach((sliderDef, i) => {
    const where = `${fileName}: sliders[${i}] ("${sliderDef.name}")`;
    const slider = sliderFromDef(rig, restWorld, sliderDef, where);
    if (rig.sliders.some((s) => s.name === slider.name)) throw new RigDefError(`${where}.name: a slider "${slider.name}" already exists`);
    rig.sliders.push(slider);
  });
  for (const [name, adjust] of Object.entries(def.adjust ?? {})) {
    const slider = rig.sliders.find((s) => s.name === name);
    if (!slider) throw new RigDefError(`${fileName}: adjust["${name}"]: no slider of that name`);
    if (adjust.rename !== undefined) {
      if (rig.sliders.some((s) => s !== slider && s.name === adjust.rename)) {
        throw new RigDefError(`${fileName}: adjust["${name}"].rename: a slider "${adjust.rename}" already exists`);
      }
      slider.name = adjust.rename;
    }
    if (adjust.zone !== undefined) slider.zone = adjust.zone;
    if (adjust.hidden !== undefined) slider.hidden = adjust.hidden;
  }
  rig.notes.push(`${fileName}: ${def.sliders?.length ?? 0} slider(s) declared, ${Object.keys(def.adjust ?? {}).length} adjusted`);
}
