import { describe, expect, it } from 'vitest';
import { unsavedMessage } from './autosave-quota';

describe('what the autosave says when storage is full', () => {
  it('names the take that did not fit, its size, the quota, and what would not come back', () => {
    const text = unsavedMessage([{ key: 'performance', bytes: 16_320_000 }], { quota: 5_000_000, usage: 1_250_000 }, { take: 'openface-test-20000.csv', rig: 'facecap.glb', keys: 2 });
    expect(text).toBe(
      "not autosaved: the take openface-test-20000.csv (16.3 MB) — the browser's storage for this site is full (5.0 MB allowed for this site, 1.3 MB used). " +
        'Nothing on screen is lost; after a reload the take, its curves and the 2 correction keys would not come back (the rig and the map and settings would): save the project (Save project…) to keep everything.',
    );
  });
  it('leaves out an estimate that says there was room', () => {
    const text = unsavedMessage([{ key: 'performance', bytes: 16_320_000 }], { quota: 10_737_418_240, usage: 1_000_000 }, { take: 't.csv', rig: null, keys: 0 });
    expect(text).toContain("the browser's storage for this site is full. Nothing on screen is lost");
    expect(text).not.toContain('allowed');
  });
  it('the curves alone: the take and keys come back, the curves are solved again', () => {
    const text = unsavedMessage([{ key: 'results', bytes: 2_000_000 }], null, { take: 't.csv', rig: 'r.glb', keys: 1 });
    expect(text).toContain('not autosaved: the solved curves (2.0 MB)');
    expect(text).toContain('the solved curves (solve again) would not come back');
    expect(text).not.toContain('correction key');
  });
});
