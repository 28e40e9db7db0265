// JSON Schema of a saved correspondence map (format "glissoir.map", version 1). The app validates with ajv's
// standalone code generated from it ahead of time (map-validate.generated.js, by generate-map-validator.ts), because
// the app's Content-Security-Policy forbids the eval ajv's runtime compiler needs. Keep to keywords whose standalone
// code needs no ajv runtime import (no minLength: map-io.ts checks empty names itself).
// Vertex addressing is that of web/src/domain/correspondence.ts: glTF mesh name (or "#<index>"), primitive, vertex.
export const MAP_FORMAT = 'glissoir.map';
export const MAP_VERSION = 1;

/** A zone of the map: its id, its label, whether its outline closes (a lip loop) or not (a brow), and optionally its
 *  weight in the solve's energy (1 when absent). */
export const MAP_ZONE_SCHEMA = {
  type: 'object',
  required: ['id', 'label', 'closed'],
  additionalProperties: false,
  properties: {
    id: { type: 'string' },
    label: { type: 'string' },
    closed: { type: 'boolean' },
    weight: { type: 'number', minimum: 0, description: "The zone's weight in the solve's energy (default 1); the solve settings' zone weights override it." },
  },
} as const;

/** A tracked point and, when bound, the rig vertex it follows. */
export const MAP_POINT_SCHEMA = {
  type: 'object',
  required: ['name', 'zone'],
  additionalProperties: false,
  properties: {
    name: { type: 'string' },
    zone: { type: 'string' },
    mesh: { type: 'string' },
    primitive: { type: 'integer', minimum: 0 },
    vertex: { type: 'integer', minimum: 0 },
  },
  // A point is either unbound (no vertex fields) or bound with all three.
  dependencies: { mesh: ['primitive', 'vertex'], primitive: ['mesh', 'vertex'], vertex: ['mesh', 'primitive'] },
} as const;

export const MAP_SCHEMA = {
  $id: 'https://glissoir.invalid/schemas/map-1.json',
  type: 'object',
  required: ['format', 'version', 'zones', 'points'],
  additionalProperties: false,
  properties: {
    format: { const: MAP_FORMAT },
    version: { const: MAP_VERSION },
    rig: { type: 'string', description: 'File name of the rig the vertices belong to.' },
    layout: { type: 'string', description: 'Known layout of the points, e.g. "openface-68".' },
    zones: { type: 'array', items: MAP_ZONE_SCHEMA },
    points: { type: 'array', items: MAP_POINT_SCHEMA },
  },
} as const;
