import { describe, expect, it } from 'vitest';
import type { SolveSummary } from '../store/timeline-store';
import { coverageWarning, identityNote, markNeutralFrame, neutralFramesLabel, restRuns, unseenNote } from './solve-notes';

const summary: SolveSummary = { method: 'fast', frames: 100, seconds: 1, framesPerSecond: 100, energyFixed: 2, energyRealigned: 1, iterations: 3 };

describe('neutral here', () => {
  it('marks the current frame alone, then stretches the range to each later press', () => {
    let frames = markNeutralFrame(null, 12);
    expect(frames).toEqual([12, 12]);
    expect(neutralFramesLabel(frames)).toBe('neutral frame 12');
    frames = markNeutralFrame(frames, 20);
    expect(frames).toEqual([12, 20]);
    expect(neutralFramesLabel(frames)).toBe('neutral frames 12–20');
    expect(markNeutralFrame(frames, 5)).toEqual([5, 20]);
    expect(markNeutralFrame(frames, 15)).toEqual([12, 20]);
  });
});

describe('solve summary notes', () => {
  it("says how the identity mode that ran found the face (its name left to the tooltip) and the offset's size", () => {
    expect(identityNote(summary)).toBeNull();
    expect(identityNote({ ...summary, identity: { mode: 'envelope', offsetRms: 0.05312 } })).toBe("actor's face: found from the frames at rest, offset 0.053 rig units");
    expect(identityNote({ ...summary, identity: { mode: 'residual', offsetRms: 0.0012345 } })).toBe("actor's face: found from what no slider explains, offset 0.0012 rig units");
    expect(identityNote({ ...summary, identity: { mode: 'none', offsetRms: 0 } })).toBe("actor's face: the rig's own (no offset)");
    // With the face's width known, as a share of it.
    expect(identityNote({ ...summary, faceWidth: 0.15, identity: { mode: 'envelope', offsetRms: 0.00525 } })).toBe("actor's face: 3.5% of the face width from the rig's (found from the frames at rest)");
    // What the rig still misses of the face, from 0.1% of its width.
    expect(identityNote({ ...summary, faceWidth: 0.15, identity: { mode: 'envelope', offsetRms: 0.00525, mismatch: 0.0018 } })).toBe(
      "actor's face: 3.5% of the face width from the rig's (found from the frames at rest); the rig misses 1.2% of it",
    );
    expect(identityNote({ ...summary, faceWidth: 0.15, identity: { mode: 'none', offsetRms: 0, mismatch: 0.0001 } })).toBe("actor's face: the rig's own (no offset)");
  });

  it("groups the zones by the run of frames each took its rest from, runs in time order, zones in the map's order", () => {
    const identity = { mode: 'rest' as const, offsetRms: 0.008 };
    expect(restRuns({ ...summary, identity })).toEqual([]);
    expect(restRuns({ ...summary, identity: { ...identity, restFrames: [] } })).toEqual([]);
    const restFrames = [
      { zone: 'browL', first: 413, last: 470 },
      { zone: 'eyeL', first: 177, last: 234 },
      { zone: 'nose', first: 177, last: 234 },
      { zone: 'innerLips', first: 0, last: 58 },
      { zone: 'outerLips', first: 0, last: 58 },
      { zone: 'jaw', first: 7, last: 7 },
    ];
    expect(restRuns({ ...summary, identity: { ...identity, restFrames } })).toEqual([
      { first: 0, last: 58, label: '0–58', zones: ['innerLips', 'outerLips'] },
      { first: 7, last: 7, label: '7', zones: ['jaw'] },
      { first: 177, last: 234, label: '177–234', zones: ['eyeL', 'nose'] },
      { first: 413, last: 470, label: '413–470', zones: ['browL'] },
    ]);
  });

  it('lists the sliders the map cannot see, six at most, with the count of the rest', () => {
    expect(unseenNote(undefined)).toBeNull();
    expect(unseenNote([])).toBeNull();
    expect(unseenNote(['eyeLookUp_L', 'eyeLookUp_R'])).toBe('not seen by this map: eyeLookUp_L, eyeLookUp_R');
    const names = ['a', 'b', 'c', 'd', 'e', 'f', 'g', 'h', 'i'];
    expect(unseenNote(names.slice(0, 6))).toBe('not seen by this map: a, b, c, d, e, f');
    expect(unseenNote(names)).toBe('not seen by this map: a, b, c, d, e, f, … (3 more)');
  });
});

describe('too few points bound for the rig', () => {
  const names = (n: number) => Array.from({ length: n }, (_, j) => `s${j}`);
  it('warns when the map sees under half the sliders, naming the points bound and the sliders seen', () => {
    expect(coverageWarning({ ...summary, sliderCount: 52, unseenSliders: names(52), points: { bound: 5, total: 38 } })).toBe(
      'too few points bound for this rig: 5 of 38 bound, which see none of its 52 sliders (the rest are held at rest); bind more points (Auto-suggest binds the rest from 5 anchors), then solve again',
    );
    expect(coverageWarning({ ...summary, sliderCount: 52, unseenSliders: names(40), points: { bound: 68, total: 68 } })).toContain('68 of 68 bound, which see only 12 of its 52 sliders');
    expect(coverageWarning({ ...summary, sliderCount: 52, unseenSliders: names(40), points: { bound: 68, total: 68 } })).toContain('this take tracks too few of the face');
  });
  it('says nothing when the map sees half the sliders or more, or when the counts are unknown', () => {
    expect(coverageWarning({ ...summary, sliderCount: 52, unseenSliders: names(26), points: { bound: 68, total: 68 } })).toBeNull();
    expect(coverageWarning({ ...summary, sliderCount: 52, unseenSliders: [], points: { bound: 68, total: 68 } })).toBeNull();
    expect(coverageWarning({ ...summary, unseenSliders: names(52) })).toBeNull();
  });
});
