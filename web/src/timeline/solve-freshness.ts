// Whether the curves on the timeline are still the solve of what is on screen (issue 31 item 2), framework-free: a
// solve records what it was solved for (the rig, the take, the map's bindings and zones, the solve settings), and
// any later change to one of them makes the curves out of date until the next solve. The map and the settings are
// compared by content, so an edit undone (or a point rebound to the same vertex) makes them current again; the rig
// and the take by identity (a new one replaces the curves anyway: timeline-store setTake, solve-controller).
import type { CorrespondenceMap } from '../domain/correspondence';
import type { SolveSettings } from '../store/timeline-store';

/** What a solve was solved for. */
export interface SolvedFor {
  rig: number;
  take: number;
  map: string;
  settings: string;
}

const ids = new WeakMap<object, number>();
let nextId = 1;
const mapKeys = new WeakMap<CorrespondenceMap, string>();
const settingsKeys = new WeakMap<SolveSettings, string>();

function idOf(value: object | null): number {
  if (!value) return 0;
  let id = ids.get(value);
  if (id === undefined) ids.set(value, (id = nextId++));
  return id;
}

/** The map as the solve reads it: each point's zone and vertex, and the zones with their weights (computed once per map
 *  object). */
function mapKey(map: CorrespondenceMap | null): string {
  if (!map) return '';
  let key = mapKeys.get(map);
  if (key === undefined) {
    const points = map.points.map((p) => [p.name, p.zone, p.vertex ? `${p.vertex.mesh}/${p.vertex.primitive}/${p.vertex.vertex}` : null]);
    key = JSON.stringify([map.zones.map((z) => [z.id, z.closed, z.weight ?? 1]), points]);
    mapKeys.set(map, key);
  }
  return key;
}

function settingsKey(settings: SolveSettings): string {
  let key = settingsKeys.get(settings);
  if (key === undefined) {
    const weights = Object.keys(settings.zoneWeights).sort().map((z) => [z, settings.zoneWeights[z]]);
    key = JSON.stringify({ ...settings, zoneWeights: weights });
    settingsKeys.set(settings, key);
  }
  return key;
}

export function solvedFor(rig: object | null, take: object | null, map: CorrespondenceMap | null, settings: SolveSettings): SolvedFor {
  return { rig: idOf(rig), take: idOf(take), map: mapKey(map), settings: settingsKey(settings) };
}

const PARTS: [keyof SolvedFor, string][] = [
  ['rig', 'the rig'],
  ['take', 'the take'],
  ['map', 'the map'],
  ['settings', 'the solve settings'],
];

/**
 * "the map and the solve settings changed since this solve" (what differs between what the curves were solved for
 * and what is on screen now), or null when they are current (or nothing recorded what they were solved for).
 */
export function staleReason(solved: SolvedFor | null, now: SolvedFor): string | null {
  if (!solved) return null;
  const changed = PARTS.filter(([part]) => solved[part] !== now[part]).map(([, words]) => words);
  if (!changed.length) return null;
  const list = changed.length === 1 ? changed[0] : `${changed.slice(0, -1).join(', ')} and ${changed[changed.length - 1]}`;
  return `${list} changed since this solve`;
}
