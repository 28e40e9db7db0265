// JSON Schema of the sidecar NAME.rig.json (docs/rigs.md). The app validates with ajv's standalone code generated
// from it (rig-def-validate.generated.js, by generate-rig-def-validator.ts): the built app's CSP forbids eval, which
// ajv's runtime compiler needs. Keep to keywords whose standalone code needs no ajv runtime import (no minLength).

const vec = (n: number) => ({ type: 'array', items: { type: 'number' }, minItems: n, maxItems: n });

export const RIG_DEF_SCHEMA = {
  $id: 'https://glissoir.invalid/schemas/rig.json',
  type: 'object',
  required: ['format', 'version'],
  additionalProperties: false,
  properties: {
    $schema: { type: 'string' },
    format: { const: 'glissoir.rig' },
    version: { const: 1 },
    rig: { type: 'string' },
    description: { type: 'string' },
    morphSliders: { type: 'boolean' },
    sliders: {
      type: 'array',
      items: {
        type: 'object',
        required: ['name', 'states'],
        additionalProperties: false,
        properties: {
          name: { type: 'string', pattern: '\\S' },
          zone: { type: 'string', pattern: '\\S' },
          hidden: { type: 'boolean' },
          min: { type: 'number' },
          max: { type: 'number' },
          rest: { type: 'number' },
          description: { type: 'string' },
          states: {
            type: 'array',
            minItems: 2,
            items: {
              type: 'object',
              required: ['value'],
              additionalProperties: false,
              properties: {
                value: { type: 'number' },
                joints: {
                  type: 'object',
                  additionalProperties: {
                    type: 'object',
                    additionalProperties: false,
                    properties: { rotate: vec(3), pivot: vec(3), translate: vec(3), rotation: vec(4), translation: vec(3), scale: vec(3) },
                    not: { anyOf: [{ required: ['rotate', 'rotation'] }, { required: ['translate', 'translation'] }] },
                  },
                },
                morphs: { type: 'object', additionalProperties: { type: 'number' } },
              },
            },
          },
        },
      },
    },
    adjust: {
      type: 'object',
      additionalProperties: {
        type: 'object',
        additionalProperties: false,
        properties: { rename: { type: 'string', pattern: '\\S' }, zone: { type: 'string', pattern: '\\S' }, hidden: { type: 'boolean' } },
      },
    },
  },
} as const;

