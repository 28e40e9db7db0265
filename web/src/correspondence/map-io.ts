// Reading and writing correspondence maps as JSON (docs/formats.md), validated by the JSON Schema in
// map-schema.ts. Errors name the file and the place: a JSON syntax error its line and column, a schema error the
// JSON pointer of the offending field (e.g. "/points/12/vertex"). Free of React and three.js.
import type { CorrespondenceMap, PointBinding } from '../domain/correspondence';
import { parseJsonText } from '../domain/json-text';
import { MAP_FORMAT, MAP_VERSION } from './map-schema';
// ajv's standalone validator for MAP_SCHEMA, generated ahead of time (no eval under the app's CSP).
import validate from './map-validate.generated.js';

export class MapFileError extends Error {}

interface StoredPoint {
  name: string;
  zone: string;
  mesh?: string;
  primitive?: number;
  vertex?: number;
}

export interface StoredMapExtras {
  layout?: string;
}

export function parseMap(text: string, fileName: string): CorrespondenceMap & StoredMapExtras {
  const json = parseJsonText(text, (place) => new MapFileError(`${fileName}: not valid JSON (${place})`));
  if (!validate(json)) {
    // The first errors only: a file with a million bad entries has a million errors, and five are shown.
    const messages = (validate.errors ?? []).slice(0, 100).map((e) => {
      const allowed = e.params && 'allowedValue' in e.params ? ` (${JSON.stringify(e.params.allowedValue)})` : '';
      return `${e.instancePath || '/'} ${e.message ?? 'is invalid'}${allowed}`;
    });
    const details = [...new Set(messages)].slice(0, 5).join('; ');
    throw new MapFileError(`${fileName}: not a ${MAP_FORMAT} version ${MAP_VERSION} map: ${details}`);
  }
  const stored = json as { rig?: string; layout?: string; zones: CorrespondenceMap['zones']; points: StoredPoint[] };
  const zoneIds = new Set<string>();
  stored.zones.forEach((z, i) => {
    if (z.id === '') throw new MapFileError(`${fileName}: /zones/${i}/id is empty`);
    if (zoneIds.has(z.id)) throw new MapFileError(`${fileName}: /zones/${i}/id "${z.id}" is used twice`);
    zoneIds.add(z.id);
  });
  const names = new Set<string>();
  const points: PointBinding[] = stored.points.map((p, i) => {
    if (p.name === '') throw new MapFileError(`${fileName}: /points/${i}/name is empty`);
    if (p.mesh === '') throw new MapFileError(`${fileName}: /points/${i}/mesh is empty`);
    if (names.has(p.name)) throw new MapFileError(`${fileName}: /points/${i}/name "${p.name}" is listed twice`);
    names.add(p.name);
    if (!zoneIds.has(p.zone)) throw new MapFileError(`${fileName}: /points/${i}/zone "${p.zone}" is not one of the map's zones`);
    const vertex = p.mesh === undefined ? null : { mesh: p.mesh, primitive: p.primitive!, vertex: p.vertex! };
    return { name: p.name, zone: p.zone, vertex };
  });
  return { rig: stored.rig, layout: stored.layout, zones: stored.zones, points };
}

export function serializeMap(map: CorrespondenceMap & StoredMapExtras): string {
  const points: StoredPoint[] = map.points.map((p) =>
    p.vertex ? { name: p.name, zone: p.zone, mesh: p.vertex.mesh, primitive: p.vertex.primitive, vertex: p.vertex.vertex } : { name: p.name, zone: p.zone },
  );
  const out = {
    format: MAP_FORMAT,
    version: MAP_VERSION,
    ...(map.rig !== undefined ? { rig: map.rig } : {}),
    ...(map.layout !== undefined ? { layout: map.layout } : {}),
    zones: map.zones,
    points,
  };
  // One point or zone per line: diffs of a hand-fixed map stay readable.
  const body = JSON.stringify(out, null, 2).replace(/\{\s+("(?:name|id)"[^{}]*?)\s+\}/g, (_m, inner: string) => `{ ${inner.replace(/\s*\n\s*/g, ' ')} }`);
  return `${body}\n`;
}
