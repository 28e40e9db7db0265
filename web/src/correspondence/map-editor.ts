// Edits of a correspondence map, as pure functions returning a new map (the store keeps history by keeping the old
// one). Free of React and three.js.
import type { CorrespondenceMap, PointBinding, VertexRef, Zone } from '../domain/correspondence';
import type { Performance } from '../domain/performance';
import { assignZones, findLayout } from './layouts';
import type { StoredMapExtras } from './map-io';

export type EditableMap = CorrespondenceMap & StoredMapExtras;

/** A fresh, unbound map for a performance; zones from its known layout, or by position (see assignZones). */
export function createMap(performance: Performance, rig: string | undefined, neutral: ArrayLike<number> | null): EditableMap {
  const layout = findLayout(performance.pointNames, performance.layout);
  const { zones, zoneOfPoint } = assignZones(performance.pointNames, layout, neutral);
  return {
    rig,
    layout: layout?.id,
    zones,
    points: performance.pointNames.map((name, i) => ({ name, zone: zoneOfPoint[i], vertex: null })),
  };
}

export function vertexKey(ref: VertexRef): string {
  return `${ref.mesh}/${ref.primitive}/${ref.vertex}`;
}

export function sameVertex(a: VertexRef | null, b: VertexRef | null): boolean {
  return !!a && !!b && a.mesh === b.mesh && a.primitive === b.primitive && a.vertex === b.vertex;
}

export function boundCount(map: CorrespondenceMap): number {
  return map.points.reduce((n, p) => n + (p.vertex ? 1 : 0), 0);
}

function updatePoint(map: EditableMap, name: string, change: (p: PointBinding) => PointBinding): EditableMap {
  const index = map.points.findIndex((p) => p.name === name);
  if (index < 0) throw new Error(`correspondence: no point named "${name}" in the map`);
  const points = map.points.slice();
  points[index] = change(points[index]);
  return { ...map, points };
}

/** Binds (or rebinds) a point to a rig vertex. */
export function bindPoint(map: EditableMap, name: string, vertex: VertexRef): EditableMap {
  return updatePoint(map, name, (p) => ({ ...p, vertex: { ...vertex } }));
}

export function unbindPoint(map: EditableMap, name: string): EditableMap {
  return updatePoint(map, name, (p) => ({ ...p, vertex: null }));
}

/** Binds many points at once (accepting auto-suggest); names not in the map are an error. */
export function bindMany(map: EditableMap, bindings: { name: string; vertex: VertexRef }[]): EditableMap {
  const byName = new Map(bindings.map((b) => [b.name, b.vertex]));
  for (const name of byName.keys()) {
    if (!map.points.some((p) => p.name === name)) throw new Error(`correspondence: no point named "${name}" in the map`);
  }
  return { ...map, points: map.points.map((p) => (byName.has(p.name) ? { ...p, vertex: { ...byName.get(p.name)! } } : p)) };
}

export function setPointZone(map: EditableMap, name: string, zone: string): EditableMap {
  if (!map.zones.some((z) => z.id === zone)) throw new Error(`correspondence: no zone "${zone}"`);
  return updatePoint(map, name, (p) => ({ ...p, zone }));
}

/** Adds a zone with a unique id derived from its label; returns the map and the new id. */
export function addZone(map: EditableMap, label: string, closed: boolean): { map: EditableMap; id: string } {
  const base = label.trim().replace(/[^A-Za-z0-9]+(.)?/g, (_m, c: string | undefined) => (c ? c.toUpperCase() : '')).replace(/^./, (c) => c.toLowerCase()) || 'zone';
  let id = base;
  for (let n = 2; map.zones.some((z) => z.id === id); n++) id = `${base}${n}`;
  const zone: Zone = { id, label: label.trim() || id, closed };
  return { map: { ...map, zones: [...map.zones, zone] }, id };
}

export function renameZone(map: EditableMap, id: string, label: string): EditableMap {
  if (!map.zones.some((z) => z.id === id)) throw new Error(`correspondence: no zone "${id}"`);
  return { ...map, zones: map.zones.map((z) => (z.id === id ? { ...z, label } : z)) };
}

export interface AppliedMap {
  map: EditableMap;
  /** Points of the performance the loaded map does not bind. */
  unbound: string[];
  /** Points of the loaded map the performance does not have (ignored). */
  unknown: string[];
}

/**
 * Applies a loaded map to a performance with the same layout: bindings and zones are taken by point name, so one
 * map serves every performance of that layout. Zones of the loaded map replace the current ones.
 */
export function applyLoadedMap(current: EditableMap, loaded: EditableMap): AppliedMap {
  const byName = new Map(loaded.points.map((p) => [p.name, p]));
  const zoneIds = new Set(loaded.zones.map((z) => z.id));
  const unbound: string[] = [];
  const points = current.points.map((p) => {
    const stored = byName.get(p.name);
    if (!stored?.vertex) unbound.push(p.name);
    if (!stored) return { ...p, zone: zoneIds.has(p.zone) ? p.zone : loaded.zones[0]?.id ?? p.zone, vertex: null };
    return { name: p.name, zone: stored.zone, vertex: stored.vertex ? { ...stored.vertex } : null };
  });
  const names = new Set(current.points.map((p) => p.name));
  const unknown = loaded.points.filter((p) => !names.has(p.name)).map((p) => p.name);
  return { map: { ...current, zones: loaded.zones.map((z) => ({ ...z })), layout: loaded.layout ?? current.layout, points }, unbound, unknown };
}
