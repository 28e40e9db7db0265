import { describe, expect, it } from 'vitest';
import { loadGltf } from '../rig/load-gltf';
import { buildRig } from '../rig/build-rig';
import { arkitIndex, LIVE_LINK_BLENDSHAPES, LIVE_LINK_ROTATIONS, mapToArkit } from './arkit-names';
import { readLiveLinkCsv, writeLiveLinkCsv } from './livelink-csv';
import { headAngles } from './head-angles';
import { facecapRecordedEyes, facecapRecordedHead, facecapTakeCurves, readShared } from './test-fixtures';

describe('ARKit name mapping', () => {
  it('maps facecap’s _L/_R names, Rocketbox’s AK_nn_ names and ARKit’s own', () => {
    expect(LIVE_LINK_BLENDSHAPES[arkitIndex('eyeBlink_L')]).toBe('EyeBlinkLeft');
    expect(LIVE_LINK_BLENDSHAPES[arkitIndex('mouthSmile_R')]).toBe('MouthSmileRight');
    expect(LIVE_LINK_BLENDSHAPES[arkitIndex('AK_09_EyeBlinkLeft')]).toBe('EyeBlinkLeft');
    expect(LIVE_LINK_BLENDSHAPES[arkitIndex('jawOpen')]).toBe('JawOpen');
    expect(arkitIndex('SR_01_Cheek_Puff_Left')).toBe(-1);
    expect(arkitIndex('AU_01_InnerBrowRaiser')).toBe(-1);
  });

  it('finds all 52 shapes in the Rocketbox facial rig among its 175 targets', async () => {
    const { gltf } = await loadGltf(readShared('rocketbox_Female_Adult_01_facial.glb'), 'rocketbox_Female_Adult_01_facial.glb');
    const rig = buildRig(gltf, 'rocketbox_Female_Adult_01_facial.glb');
    const mapping = mapToArkit(rig.sliders.map((s) => s.name));
    expect(mapping.missing).toEqual([]);
    expect(mapping.unmapped.length).toBe(rig.sliders.length - 52);
  });
});

describe('Live Link Face CSV', () => {
  it('writes facecap’s take with the 61-column header, timecodes at 30 fps, and reads back within 1e-6', () => {
    const curves = facecapTakeCurves();
    const { text, missing, unmapped } = writeLiveLinkCsv(curves);
    expect(missing).toEqual([]);
    expect(unmapped).toEqual([]);
    const lines = text.trim().split('\n');
    const header = lines[0].split(',');
    expect(header.slice(0, 3)).toEqual(['Timecode', 'BlendShapeCount', 'EyeBlinkLeft']);
    expect(header.length).toBe(2 + 61);
    expect(header[header.length - 1]).toBe('RightEyeRoll');
    expect(lines.length).toBe(336);
    // frame 0 is at 0.0475 s = 1.425 frames; frame 30 one second later
    expect(lines[1].split(',').slice(0, 2)).toEqual(['00:00:00:01.425', '61']);
    expect(lines[31].split(',')[0]).toBe('00:00:01:01.425');
    const take = readLiveLinkCsv(text, 'take.csv');
    const n = curves.sliderNames.length;
    const blink = curves.sliderNames.indexOf('eyeBlink_L');
    const smile = curves.sliderNames.indexOf('mouthSmile_R');
    let worst = 0;
    for (let t = 0; t < curves.frameCount; t++) {
      worst = Math.max(worst, Math.abs(take.shapes.EyeBlinkLeft[t] - curves.values[t * n + blink]));
      worst = Math.max(worst, Math.abs(take.shapes.MouthSmileRight[t] - curves.values[t * n + smile]));
    }
    expect(worst).toBeLessThan(1e-6);
    expect(Math.max(...take.shapes.EyeBlinkLeft)).toBeGreaterThan(0.5); // the take blinks
  });

  it('writes the head rotation the curves carry as HeadYaw/HeadPitch/HeadRoll in radians', () => {
    const curves = { ...facecapTakeCurves(), head: facecapRecordedHead() };
    const result = writeLiveLinkCsv(curves);
    const take = readLiveLinkCsv(result.text, 'take.csv');
    let worst = 0;
    let largest = 0;
    for (let t = 0; t < curves.frameCount; t++) {
      const a = headAngles(curves.head[4 * t], curves.head[4 * t + 1], curves.head[4 * t + 2], curves.head[4 * t + 3]);
      worst = Math.max(worst, Math.abs(take.rotations.HeadYaw[t] - a.yaw), Math.abs(take.rotations.HeadPitch[t] - a.pitch), Math.abs(take.rotations.HeadRoll[t] - a.roll));
      largest = Math.max(largest, Math.abs(a.yaw), Math.abs(a.pitch), Math.abs(a.roll));
    }
    expect(worst).toBeLessThan(1e-6);
    expect(largest).toBeGreaterThan(0.05); // the recorded head does turn
    expect(result.derivedRotations).toEqual(['HeadYaw', 'HeadPitch', 'HeadRoll', 'LeftEyeYaw', 'LeftEyePitch', 'RightEyeYaw', 'RightEyePitch']);
  });

  it('writes eye yaw and pitch from the eyeLook sliders that follow facecap’s recorded eye rotations within 0.1°; rolls 0', () => {
    const take = readLiveLinkCsv(writeLiveLinkCsv(facecapTakeCurves()).text, 'take.csv');
    const recorded = facecapRecordedEyes();
    let worst = 0;
    for (const [side, eye] of [['Left', recorded.left], ['Right', recorded.right]] as const) {
      for (let t = 0; t < eye.yaw.length; t++) {
        worst = Math.max(worst, Math.abs(take.rotations[`${side}EyeYaw`][t] - eye.yaw[t]), Math.abs(take.rotations[`${side}EyePitch`][t] - eye.pitch[t]));
      }
      expect(Math.max(...take.rotations[`${side}EyeRoll`].map(Math.abs))).toBe(0);
      expect(Math.max(...eye.yaw)).toBeGreaterThan(0.15); // both eyes look toward the subject's left, about 10°
    }
    expect(worst).toBeLessThan(0.1 * (Math.PI / 180));
  });

  it('writes 0 in the eye columns when the rig lacks an eyeLook shape, and says which columns carry values', () => {
    const curves = facecapTakeCurves();
    const sliderNames = curves.sliderNames.map((name) => (name === 'eyeLookUp_L' ? 'lookUpLeft' : name));
    const result = writeLiveLinkCsv({ ...curves, sliderNames });
    expect(result.missing).toEqual(['EyeLookUpLeft']);
    expect(result.derivedRotations).toEqual([]);
    const take = readLiveLinkCsv(result.text, 'take.csv');
    for (const column of LIVE_LINK_ROTATIONS) expect(Math.max(...take.rotations[column].map(Math.abs))).toBe(0);
  });

  it('refuses a rig that is not ARKit-named', () => {
    const curves = { fps: 30, startTime: 0, sliderNames: ['Bip01 MJaw', 'smile'], ranges: [[0, 1], [0, 1]] as [number, number][], frameCount: 1, values: new Float64Array(2) };
    expect(() => writeLiveLinkCsv(curves)).toThrow(/only 0 of ARKit's 52 shapes/);
  });

  it('refuses two sliders for one shape', () => {
    expect(() => mapToArkit(['eyeBlink_L', 'AK_09_EyeBlinkLeft'])).toThrow(/both map to ARKit's EyeBlinkLeft/);
  });
});
