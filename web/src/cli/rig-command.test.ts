import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { loadDemoRig, PUBLIC_RIGS, SHARED_DATA } from '../rig/testing/shared-rigs';
import { runCli } from './testing/run-cli';
import { rigReport } from './rig-command';

describe('glissoir rig', () => {
  it('with a map, names the sliders its points cannot see (the eye gaze of facecap\'s 97-point map, not the blinks)', async () => {
    const { code, out } = await runCli(['rig', '--rig', join(PUBLIC_RIGS, 'facecap.glb'), '--trials', '2', '--map', join(PUBLIC_RIGS, 'facecap97-facecap.map.json')]);
    expect(code).toBe(0);
    const o = JSON.parse(out).observability;
    expect(o).toMatchObject({ map: 'facecap97-facecap.map.json', points: 97, threshold: 0.002 });
    // Held by the prior: what no point sees (the gaze up and out, the eyes wide, the tongue). The gaze down and in
    // are barely seen apart from the lids' sliders (visibility under the threshold) but move the points alone, so
    // the prior holds only their combinations with those and they stay free.
    expect([...o.unseen].sort()).toEqual(['eyeLookUp_L', 'eyeLookUp_R', 'eyeLookOut_L', 'eyeLookOut_R', 'eyeWide_L', 'eyeWide_R', 'tongueOut'].sort());
    for (const name of ['eyeLookDown_L', 'eyeLookDown_R', 'eyeLookIn_L', 'eyeLookIn_R'])
      expect(o.sliders.find((s: { name: string }) => s.name === name).visibility, name).toBeLessThan(o.threshold);
    const jaw = o.sliders.find((s: { name: string }) => s.name === 'jawOpen');
    expect(jaw.visibility).toBeGreaterThan(10 * o.threshold);
  });

  it('reports facecap: 4 meshes, 52 morph sliders, an exact additive model', async () => {
    const { code, out } = await runCli(['rig', '--rig', join(SHARED_DATA, 'facecap.glb'), '--trials', '20']);
    expect(code).toBe(0);
    const report = JSON.parse(out);
    expect(report.sliderCount).toBe(52);
    expect(report.sliders[24]).toEqual({ name: 'jawOpen', states: [0, 1], rest: 0, zone: 'jaw', source: 'morph' });
    expect(report.meshes).toHaveLength(4);
    expect(report.vertices).toBe(4368);
    expect(report.joints).toEqual([]);
    expect(report.linearisation.errors[0].max).toBeLessThan(1e-9);
    expect(report.linearisation.errors[0].meanMotion).toBeGreaterThan(0.01);
  });

  it('reports the Rocketbox facial variant: 175 morph sliders on a skinned mesh of 3 primitives', async () => {
    const { rig } = await loadDemoRig('rocketboxFacial');
    const report = rigReport(rig, null, { trials: 10, seed: 1 });
    expect(report.sliderCount).toBe(175);
    expect(report.sliders.map((s) => s.name)).toContain('AK_25_JawOpen');
    expect(report.meshes).toHaveLength(1);
    expect(report.meshes[0].primitives).toHaveLength(3);
    expect(report.meshes[0].morphTargets).toBe(175);
    expect(report.vertices).toBe(5673);
    expect(report.joints).toHaveLength(80);
    expect(report.joints).toContain('Bip01 MJaw');
    expect(report.linearisation.errors[0].max).toBeLessThan(1e-9);
  });

  it('reports the bone rig with its sidecar found next to it: the authored sliders, an error falling with states', async () => {
    const { code, out } = await runCli(['rig', '--rig', join(PUBLIC_RIGS, 'rocketbox_Female_Adult_01.glb'), '--trials', '30']);
    expect(code).toBe(0);
    const report = JSON.parse(out);
    expect(report.sidecar).toMatch(/rocketbox_Female_Adult_01\.rig\.json$/);
    const authored = JSON.parse(readFileSync(join(PUBLIC_RIGS, 'rocketbox_Female_Adult_01.rig.json'), 'utf8')).sliders.map((s: { name: string }) => s.name);
    expect(report.sliders.map((s: { name: string }) => s.name)).toEqual(authored);
    expect(report.sliderCount).toBe(37);
    const one = report.linearisation.oneSliderErrors.map((e: { rms: number }) => e.rms);
    expect(one[0]).toBeGreaterThan(0);
    expect(one[1]).toBeLessThan(one[0] / 2);
    expect(one[2]).toBeLessThan(one[1] / 2);
  });

  it('names a missing file and a bad sidecar', async () => {
    const missing = await runCli(['rig', '--rig', 'nowhere.glb']);
    expect(missing.code).toBe(1);
    expect(missing.err).toContain('nowhere.glb: no such file');
    const bad = await runCli(['rig', '--rig', join(SHARED_DATA, 'facecap.glb'), '--rig-def', join(SHARED_DATA, 'SOURCES.md')]);
    expect(bad.code).toBe(1);
    expect(bad.err).toContain('SOURCES.md: not valid JSON');
    const usage = await runCli(['rig']);
    expect(usage.code).toBe(2);
    expect(usage.err).toContain('--rig is required');
  });
});
