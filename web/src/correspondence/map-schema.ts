// JSON Schema of a saved correspondence map (format "glissoir.map", version 1), checked with ajv by map-io.ts.
// Vertex addressing is that of web/src/domain/correspondence.ts: glTF mesh name (or "#<index>"), primitive, vertex.
export const MAP_FORMAT = 'glissoir.map';
export const MAP_VERSION = 1;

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
    zones: {
      type: 'array',
      items: {
        type: 'object',
        required: ['id', 'label', 'closed'],
        additionalProperties: false,
        properties: {
          id: { type: 'string', minLength: 1 },
          label: { type: 'string' },
          closed: { type: 'boolean' },
        },
      },
    },
    points: {
      type: 'array',
      items: {
        type: 'object',
        required: ['name', 'zone'],
        additionalProperties: false,
        properties: {
          name: { type: 'string', minLength: 1 },
          zone: { type: 'string', minLength: 1 },
          mesh: { type: 'string', minLength: 1 },
          primitive: { type: 'integer', minimum: 0 },
          vertex: { type: 'integer', minimum: 0 },
        },
        // A point is either unbound (no vertex fields) or bound with all three.
        dependencies: { mesh: ['primitive', 'vertex'], primitive: ['mesh', 'vertex'], vertex: ['mesh', 'primitive'] },
      },
    },
  },
} as const;
