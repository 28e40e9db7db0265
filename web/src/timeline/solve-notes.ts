// The solve panel's words about the 'actor' neutral, framework-free: the "neutral here" marking of the actor's
// neutral frames, and the summary's notes on the identity the solve estimated and the sliders the map cannot see.
import type { SolveSummary } from '../store/timeline-store';
import { percentOfFace } from './fit-words';

/** The neutral frames [first, last] after "Neutral here" at `frame`: that frame alone, or the marked range stretched to it. */
export function markNeutralFrame(frames: [number, number] | null, frame: number): [number, number] {
  return frames ? [Math.min(frames[0], frame), Math.max(frames[1], frame)] : [frame, frame];
}

/** "neutral frames 12–20" (one frame: "neutral frame 12"). */
export function neutralFramesLabel(frames: [number, number]): string {
  return frames[0] === frames[1] ? `neutral frame ${frames[0]}` : `neutral frames ${frames[0]}–${frames[1]}`;
}

/**
 * How each identity mode found the actor's face, in the words the solve panel's settings use (the mode's own name,
 * envelope, residual, smooth, is in the note's tooltip: issue 31 item 12).
 */
export const IDENTITY_MODE_WORDS: Record<string, string> = {
  auto: 'found automatically',
  envelope: 'found from the frames at rest',
  residual: 'found from what no slider explains',
  smooth: 'found as a smooth difference',
  rest: "found from each zone's rest frames",
};

/**
 * "actor's face: 3.5% of the face width from the rig's (found from the frames at rest); the rig misses 0.9% of it"
 * (the identity offset's RMS over the points, the mode that ran in words, and what the model still cannot match of this face once the
 * tracking noise is set apart: docs/solver.md, "Sliders the map cannot see"); in rig units when the face width is
 * unknown; "actor's face: the rig's own (no offset)" when none ran (asked, or auto found the actor is the rig);
 * null without. The missed part is named from 0.1% of the width (about 0.15 mm) up.
 */
export function identityNote(summary: SolveSummary): string | null {
  if (!summary.identity) return null;
  const { mode, offsetRms, mismatch } = summary.identity;
  const face = summary.faceWidth && summary.faceWidth > 0 ? summary.faceWidth : 0;
  const missed = face && mismatch !== undefined && mismatch >= 0.001 * face ? `; the rig misses ${percentOfFace(mismatch, face)} of it` : '';
  if (mode === 'none') return `actor's face: the rig's own (no offset)${missed}`;
  const how = IDENTITY_MODE_WORDS[mode] ?? mode;
  if (face) return `actor's face: ${percentOfFace(offsetRms, face)} of the face width from the rig's (${how})${missed}`;
  return `actor's face: ${how}, offset ${Number(offsetRms.toPrecision(2))} rig units`;
}

/** One run of the take some zones took their rest from: its frames, "0–58" (one frame: "7"), and the zones. */
export interface RestRun {
  first: number;
  last: number;
  label: string;
  zones: string[];
}

/**
 * The runs of the take the zones' rests came from (identity mode rest), in time order, each with its zones in the
 * map's order; empty when no zone took one. The solve panel says "rest taken at frames 0–58: innerLips, outerLips;
 * 177–234: eyeL, nose", each run a link to its first frame. What the solve took as the actor's face: a rest in an
 * expression is read as her face, and marking neutral frames replaces it (docs/solver.md "Identity").
 */
export function restRuns(summary: SolveSummary): RestRun[] {
  const byRun = new Map<string, RestRun>();
  for (const r of summary.identity?.restFrames ?? []) {
    const label = r.first === r.last ? `${r.first}` : `${r.first}–${r.last}`;
    const run = byRun.get(label) ?? { first: r.first, last: r.last, label, zones: [] };
    run.zones.push(r.zone);
    byRun.set(label, run);
  }
  return [...byRun.values()].sort((a, b) => a.first - b.first);
}

/** "not seen by this map: a, b, …": at most `limit` names, then how many more; null when the map sees every slider. */
export function unseenNote(names: string[] | undefined, limit = 6): string | null {
  if (!names?.length) return null;
  const shown = names.length <= limit ? names.join(', ') : `${names.slice(0, limit).join(', ')}, … (${names.length - limit} more)`;
  return `not seen by this map: ${shown}`;
}

/**
 * The share of the rig's sliders a map must see for its solve to be worth reading (issue 31 item 2): below it the
 * points bound are too few for what the rig can do, and the fit figure says nothing (a few points are easy to fit).
 * Measured on facecap and the OpenFace take (e2e/correspondence.spec.ts): its 68 points bound see 51 of the 52
 * sliders, its five anchors alone 14.
 */
export const MIN_SEEN_SHARE = 0.5;

/**
 * "too few points bound for this rig: 5 of 38 bound, which see none of its 52 sliders (the rest are held at rest);
 * bind more points (Auto-suggest binds the rest from 5 anchors), then solve again", or null when the map sees
 * enough of it.
 */
export function coverageWarning(summary: SolveSummary): string | null {
  const sliders = summary.sliderCount ?? 0;
  const unseen = summary.unseenSliders?.length ?? 0;
  if (!sliders || !summary.points || sliders - unseen >= MIN_SEEN_SHARE * sliders) return null;
  const seen = sliders - unseen;
  const { bound, total } = summary.points;
  const what = seen === 0 ? 'none' : `only ${seen}`;
  const more = bound < total ? ' (Auto-suggest binds the rest from 5 anchors)' : ' (this take tracks too few of the face)';
  return `too few points bound for this rig: ${bound} of ${total} bound, which see ${what} of its ${sliders} sliders (the rest are held at rest); bind more points${more}, then solve again`;
}
