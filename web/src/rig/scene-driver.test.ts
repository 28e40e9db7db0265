// The scene driver poses the rig only when what it shows changes: new values equal to those posed (a key set from
// the pose on screen, curves re-blended around the current frame) draw no frame — a frame in software WebGL is tens
// of ms that the next worker reply waits behind (issue 31 item 11).
import { describe, expect, it } from 'vitest';
import { SceneDriver } from './scene-driver';
import { loadDemoRig } from './testing/shared-rigs';

describe('SceneDriver', () => {
  it('poses for new values, not for an equal copy of the values posed', async () => {
    const { rig } = await loadDemoRig('facecap');
    let values = Float64Array.from(rig.sliders, (s) => s.rest);
    const driver = new SceneDriver(rig, () => values);
    expect(driver.update()).toBe(true);
    expect(driver.update()).toBe(false);
    values = Float64Array.from(values); // the same pose in a new array
    expect(driver.update()).toBe(false);
    values = Float64Array.from(values, (v, j) => (j === 0 ? v + 0.5 : v));
    expect(driver.update()).toBe(true);
    // An override always poses again.
    driver.setOverrides({});
    expect(driver.update()).toBe(true);
  });
});
