import { describe, expect, it } from 'vitest';
import { SOLVE_DEFAULTS } from '../store/timeline-store';
import { CORRECTION_DEFAULTS } from '../store/corrections-store';
import { changedSettings, settingsNote } from './settings-note';

describe('settingsNote', () => {
  it('says the defaults, or how many settings differ from them, records compared by value', () => {
    expect(settingsNote({ ...SOLVE_DEFAULTS }, SOLVE_DEFAULTS)).toBe('defaults');
    expect(settingsNote({ ...SOLVE_DEFAULTS, zoneWeights: {} }, SOLVE_DEFAULTS)).toBe('defaults');
    expect(settingsNote({ ...SOLVE_DEFAULTS, method: 'reference', zoneWeights: { jaw: 2 } }, SOLVE_DEFAULTS)).toBe('2 changed');
    expect(changedSettings({ ...SOLVE_DEFAULTS, neutralFrames: [3, 9] }, SOLVE_DEFAULTS)).toEqual(['neutralFrames']);
    expect(settingsNote({ ...CORRECTION_DEFAULTS, radiusScale: 1 }, CORRECTION_DEFAULTS)).toBe('1 changed');
  });
});
