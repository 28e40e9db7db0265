// The "slider:NAME" clip convention, on real rigs with clips added the way an exporter writes them: keyframe times
// are the states, keyed TRS and weights the poses. A clip equal to a sidecar slider must give the same rig.
import { describe, expect, it } from 'vitest';
import { readGlb, writeGlb, type GltfJson } from './glb-container';
import { loadRig } from './load-rig';
import { allVertexRefs, RigEvaluator } from './rig-evaluator';
import { findSlider, restSliderValues, type Rig } from './rig-model';
import { readArrayBuffer } from '../node/read-array-buffer';
import { DEMO_RIGS, loadDemoRig } from './testing/shared-rigs';

interface Channel {
  node: number;
  path: 'rotation' | 'translation' | 'scale' | 'weights';
  values: number[];
}

/** Adds an animation to a GLB as an exporter would: its keyframe data appended to the BIN chunk (buffer 0). */
function withClip(glb: ArrayBuffer, name: string, times: number[], channels: Channel[]): ArrayBuffer {
  const { json, bin } = readGlb(glb, 'in.glb');
  const j = json as GltfJson & { buffers: { byteLength: number }[]; bufferViews: object[]; accessors: object[]; animations?: object[] };
  const start = (bin!.length + 3) & ~3;
  const floats = new Float32Array([times, ...channels.map((c) => c.values)].reduce((n, a) => n + a.length, 0));
  let at = 0;
  const accessorOf = (values: number[], type: 'SCALAR' | 'VEC3' | 'VEC4', minMax: boolean) => {
    floats.set(values, at);
    j.bufferViews.push({ buffer: 0, byteOffset: start + at * 4, byteLength: values.length * 4 });
    at += values.length;
    const components = { SCALAR: 1, VEC3: 3, VEC4: 4 }[type];
    j.accessors.push({
      bufferView: j.bufferViews.length - 1,
      componentType: 5126,
      count: values.length / components,
      type,
      ...(minMax ? { min: [Math.min(...values)], max: [Math.max(...values)] } : {}),
    });
    return j.accessors.length - 1;
  };
  const input = accessorOf(times, 'SCALAR', true);
  const samplers = channels.map((c) => ({
    input,
    interpolation: 'LINEAR',
    output: accessorOf(c.values, c.path === 'rotation' ? 'VEC4' : c.path === 'weights' ? 'SCALAR' : 'VEC3', false),
  }));
  const grown = new Uint8Array(start + floats.byteLength);
  grown.set(bin!);
  grown.set(new Uint8Array(floats.buffer), start);
  j.buffers[0].byteLength = grown.length;
  j.animations = [...(j.animations ?? []), { name, samplers, channels: channels.map((c, i) => ({ sampler: i, target: { node: c.node, path: c.path } })) }];
  return writeGlb({ json: j, bin: grown });
}

function positionsWith(rig: Rig, evaluator: RigEvaluator, settings: Record<string, number>): Float64Array {
  const values = restSliderValues(rig);
  for (const [name, value] of Object.entries(settings)) values[findSlider(rig, name)] = value;
  return evaluator.positions(values);
}

function maxDistance(a: Float64Array, b: Float64Array): number {
  let max = 0;
  for (let i = 0; i < a.length; i += 3) max = Math.max(max, Math.hypot(a[i] - b[i], a[i + 1] - b[i + 1], a[i + 2] - b[i + 2]));
  return max;
}

describe('slider:NAME clips', () => {
  it('a bone clip with three keys is the same slider as the sidecar declares', async () => {
    const sidecarRig = (await loadDemoRig('rocketboxBones')).rig;
    const declared = sidecarRig.sliders[findSlider(sidecarRig, 'jawOpen')];
    const channels: Channel[] = declared.joints.flatMap((c) => [
      { node: sidecarRig.nodes[c.node].gltfIndex, path: 'rotation' as const, values: Array.from(c.rotation) },
      { node: sidecarRig.nodes[c.node].gltfIndex, path: 'translation' as const, values: Array.from(c.translation) },
    ]);
    const glb = withClip(readArrayBuffer(DEMO_RIGS.rocketboxBones.file), 'slider:jawOpen', declared.states, channels);
    const { rig } = await loadRig(glb, 'clip.glb');
    expect(rig.sliders.map((s) => s.name)).toEqual(['jawOpen']);
    expect(rig.sliders[0].states).toEqual([0, 0.5, 1]);
    expect(rig.sliders[0].source).toBe('clip');
    const refs = allVertexRefs(rig);
    const fromClip = new RigEvaluator(rig, refs);
    const fromSidecar = new RigEvaluator(sidecarRig, refs);
    for (const v of [0.25, 0.5, 0.8, 1]) {
      const a = positionsWith(rig, fromClip, { jawOpen: v });
      const b = positionsWith(sidecarRig, fromSidecar, { jawOpen: v });
      expect(maxDistance(a, b)).toBeLessThan(1e-6); // float32 keyframes
      expect(maxDistance(a, positionsWith(rig, fromClip, {}))).toBeGreaterThan(1e-3);
    }
  });

  it('a morph-weight clip drives targets like the morph sliders do', async () => {
    const data = readArrayBuffer(DEMO_RIGS.facecap.file);
    const { json } = readGlb(data, 'facecap.glb');
    const nodes = json.nodes as { mesh?: number }[];
    const meshes = json.meshes as { extras?: { targetNames?: string[] } }[];
    const head = nodes.findIndex((n) => n.mesh !== undefined && (meshes[n.mesh].extras?.targetNames?.length ?? 0) > 0);
    const names = meshes[nodes[head].mesh!].extras!.targetNames!;
    const keyed = names.map((n) => (n === 'mouthSmile_L' || n === 'mouthSmile_R' ? 1 : 0));
    const glb = withClip(data, 'slider:smile', [0, 1], [{ node: head, path: 'weights', values: [...names.map(() => 0), ...keyed] }]);
    const { rig } = await loadRig(glb, 'facecap-smile.glb');
    expect(rig.sliders).toHaveLength(53);
    const smile = rig.sliders[findSlider(rig, 'smile')];
    expect(smile.morphs.map((m) => rig.meshes[m.mesh].targetNames[m.target]).sort()).toEqual(['mouthSmile_L', 'mouthSmile_R']);
    const evaluator = new RigEvaluator(rig, allVertexRefs(rig));
    const a = positionsWith(rig, evaluator, { smile: 0.6 });
    const b = positionsWith(rig, evaluator, { mouthSmile_L: 0.6, mouthSmile_R: 0.6 });
    expect(maxDistance(a, b)).toBeLessThan(1e-9);
    expect(maxDistance(a, positionsWith(rig, evaluator, {}))).toBeGreaterThan(0.01);
  });

  it('names a clip with a single key', async () => {
    const glb = withClip(readArrayBuffer(DEMO_RIGS.rocketboxBones.file), 'slider:frozen', [0], [{ node: 11, path: 'translation', values: [0, 0, 0] }]);
    await expect(loadRig(glb, 'frozen.glb')).rejects.toThrow(/frozen\.glb: animation "slider:frozen": needs keyframes at two or more times/);
  });
});
