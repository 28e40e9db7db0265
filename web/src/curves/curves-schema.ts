// JSON Schema of a glissoir.curves file (docs/formats-curves.md), checked on read by curves-json.ts (its standalone ajv validator).
import { CURVES_FORMAT, CURVES_VERSION } from './curves';

export const CURVES_SCHEMA = {
  $schema: 'http://json-schema.org/draft-07/schema#',
  title: 'glissoir.curves',
  type: 'object',
  required: ['format', 'version', 'fps', 'frameCount', 'sliders'],
  properties: {
    format: { const: CURVES_FORMAT },
    version: { const: CURVES_VERSION },
    fps: { type: 'number', exclusiveMinimum: 0 },
    frameCount: { type: 'integer', minimum: 1 },
    startTime: { type: 'number' },
    sliders: {
      type: 'array',
      minItems: 1,
      items: {
        type: 'object',
        required: ['name', 'min', 'max', 'values'],
        properties: {
          name: { type: 'string', minLength: 1 },
          min: { type: 'number' },
          max: { type: 'number' },
          values: { type: 'array', items: { type: 'number' } },
        },
        additionalProperties: false,
      },
    },
    corrections: {
      type: 'array',
      items: {
        type: 'object',
        required: ['frame', 'values'],
        properties: {
          frame: { type: 'integer', minimum: 0 },
          values: { type: 'object', additionalProperties: { type: 'number' } },
        },
        additionalProperties: false,
      },
    },
    solve: { type: 'object' },
    head: {
      type: 'object',
      description: "Per frame the actor's head rotation relative to the neutral: a unit quaternion [x, y, z, w] in rig space.",
      required: ['rotation'],
      properties: {
        rotation: { type: 'array', items: { type: 'array', minItems: 4, maxItems: 4, items: { type: 'number' } } },
      },
      additionalProperties: false,
    },
  },
  additionalProperties: false,
} as const;
