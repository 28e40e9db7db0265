// Takes a partner's correction keys onto the project open here (Import corrections…, docs/bundle.md): only when both
// are the same take (by content hash) with the same sliders, merged by frame. The rule on a conflict (a frame keyed
// on both sides with different values): the partner's key wins, since they were sent the take to correct it; each
// such frame is listed, and the whole import is one undoable edit, so ours comes back with Ctrl+Z. Free of React and
// three.js.
import type { Performance } from '../domain/performance';
import { sha256Hex } from '../project/content-hash';
import type { CorrectionKey } from '../store/corrections-store';

/** The take's content: its point names, rate, frame numbers and samples (what the keys' frames refer to). */
export async function takeHash(p: Performance): Promise<string> {
  const head = new TextEncoder().encode(JSON.stringify({ points: p.pointNames, fps: p.fps, frames: p.frameCount }));
  const parts = [head, new Uint8Array(p.frameNumbers.buffer, p.frameNumbers.byteOffset, p.frameNumbers.byteLength), new Uint8Array(p.positions.buffer, p.positions.byteOffset, p.positions.byteLength)];
  const all = new Uint8Array(parts.reduce((n, b) => n + b.length, 0));
  let at = 0;
  for (const b of parts) all.set(b, (at += b.length) - b.length);
  return sha256Hex(all);
}

export interface KeySide {
  keys: CorrectionKey[];
  sliderNames: string[];
}

export interface CorrectionsMerge {
  keys: CorrectionKey[];
  /** Frames keyed only by the partner: added. */
  added: number[];
  /** Frames keyed on both sides with different values: the partner's key replaced ours. */
  conflicts: number[];
  /** Frames keyed on both sides with the same values: nothing to do. */
  same: number[];
}

/** Values within this of each other are the same key (both sides read the same base64 doubles: exact in practice). */
const SAME = 1e-12;

/** Merges `theirs` into `ours` by frame (the partner's key wins a conflict); throws, naming `from`, when the sliders differ. */
export function mergeCorrections(ours: KeySide, theirs: KeySide, from: string): CorrectionsMerge {
  const index = new Map(theirs.sliderNames.map((n, j) => [n, j]));
  const missing = ours.sliderNames.filter((n) => !index.has(n));
  const extra = theirs.sliderNames.filter((n) => !ours.sliderNames.includes(n));
  if (missing.length || extra.length) {
    const list = (names: string[]) => names.slice(0, 5).map((n) => `"${n}"`).join(', ') + (names.length > 5 ? ', …' : '');
    throw new Error(`${from}: its curves have other sliders than the project here${missing.length ? ` (no ${list(missing)})` : ''}${extra.length ? ` (${list(extra)} not here)` : ''}: its keys are for another rig`);
  }
  const order = ours.sliderNames.map((n) => index.get(n)!);
  const byFrame = new Map(ours.keys.map((k) => [k.frame, k]));
  const result: CorrectionsMerge = { keys: [], added: [], conflicts: [], same: [] };
  for (const key of theirs.keys) {
    const values = Float64Array.from(order, (j) => key.values[j]);
    const mine = byFrame.get(key.frame);
    if (!mine) result.added.push(key.frame);
    else if (mine.values.every((v, j) => Math.abs(v - values[j]) <= SAME)) {
      result.same.push(key.frame);
      continue;
    } else result.conflicts.push(key.frame);
    byFrame.set(key.frame, { frame: key.frame, values });
  }
  result.keys = [...byFrame.values()].sort((a, b) => a.frame - b.frame);
  return result;
}
