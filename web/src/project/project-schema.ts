// JSON Schemas of a saved project (.glissoir.json, format "glissoir.project"): version 1, the current one, and the
// version-0 draft it migrates from (project-migrate.ts). The app validates with ajv's standalone code generated ahead
// of time (project-validate.generated.js, by generate-project-validator.ts), because the app's Content-Security-Policy
// forbids the eval ajv's runtime compiler needs. Keep to keywords whose standalone code needs no ajv runtime import
// (no minLength, no format): project-io.ts checks empty names and base64 payloads itself, naming the JSON pointer.
//
// Bulk arrays (positions, times, curve values) are little-endian typed arrays in base64: a 100,000-frame take stays
// one string per array instead of millions of JSON numbers.
import { MAP_POINT_SCHEMA, MAP_ZONE_SCHEMA } from '../correspondence/map-schema';
import { IDENTITY_MODES, NEUTRAL_METHODS, TEMPORAL_MODELS } from '../solver/glissoir-api';
export const PROJECT_FORMAT = 'glissoir.project';
export const PROJECT_VERSION = 1;

const nullableObject = ['object', 'null'] as const;

const RIG_REFERENCE = {
  type: nullableObject,
  required: ['kind', 'name', 'sha256'],
  additionalProperties: false,
  properties: {
    kind: { enum: ['demo', 'file'], description: 'A demo rig shipped with the app (by id), or a file the user opened.' },
    id: { type: 'string', description: 'Demo rig id in rigs/index.json (kind "demo").' },
    name: { type: 'string', description: 'The rig file name.' },
    sha256: { type: 'string', description: 'SHA-256 of the rig file bytes, lower-case hex: the rig must match it.' },
    sidecar: {
      type: 'object',
      required: ['name', 'text'],
      additionalProperties: false,
      properties: { name: { type: 'string' }, text: { type: 'string' } },
    },
  },
} as const;

const PERFORMANCE = {
  type: nullableObject,
  required: ['source', 'fps', 'frameCount', 'pointNames', 'frameNumbers', 'times', 'positions'],
  additionalProperties: false,
  properties: {
    demo: { type: 'string', description: 'Demo performance id in rigs/index.json, when it came from there.' },
    source: { type: 'string' },
    fps: { type: 'number', exclusiveMinimum: 0 },
    frameCount: { type: 'integer', minimum: 1 },
    pointNames: { type: 'array', items: { type: 'string' } },
    layout: { type: 'string' },
    conversion: { type: 'object', description: 'What the importer read and converted (PerformanceConversion), kept as is.' },
    frameNumbers: { type: 'string', description: 'Int32 × frameCount, base64.' },
    times: { type: 'string', description: 'Float64 × frameCount (seconds), base64.' },
    positions: { type: 'string', description: 'Float32 × frameCount × points × 3 (metres, frame-major), base64; NaN = missing.' },
  },
} as const;

// The project embeds the correspondence map with the zones and points of a glissoir.map.
const MAP = {
  type: nullableObject,
  required: ['zones', 'points'],
  additionalProperties: false,
  properties: { rig: { type: 'string' }, layout: { type: 'string' }, zones: { type: 'array', items: MAP_ZONE_SCHEMA }, points: { type: 'array', items: MAP_POINT_SCHEMA } },
} as const;

const SOLVE_SETTINGS = {
  type: 'object',
  required: ['neutral', 'method', 'realignEvery', 'smoothness', 'zoneWeights'],
  additionalProperties: false,
  properties: {
    // The solver's own lists: every neutral and identity mode the app offers is one a file can hold.
    neutral: { enum: NEUTRAL_METHODS },
    method: { enum: ['fast', 'reference'] },
    realignEvery: { type: 'integer', minimum: 0 },
    smoothness: { oneOf: [{ type: 'number', minimum: 0 }, { const: 'auto' }], description: "Temporal smoothing weight, or 'auto' (from the tracking noise)." },
    temporal: { enum: TEMPORAL_MODELS, description: 'How the smoothing weighs the change between frames (core/temporal.h).' },
    // Added to version 1 later, optional (a file without them takes the defaults, project-io.ts).
    refineNeutral: { type: 'integer', minimum: 0 },
    zoneWeights: { type: 'object', additionalProperties: { type: 'number', minimum: 0 } },
    identity: { enum: IDENTITY_MODES, description: "With the 'actor' neutral: how the actor's identity offset is estimated." },
    neutralFrames: {
      type: ['array', 'null'],
      items: { type: 'integer', minimum: 0 },
      minItems: 2,
      maxItems: 2,
      description: "Frames [first, last] marked as the actor's neutral (\"neutral here\"), or null.",
    },
  },
} as const;

const KEY = {
  type: 'object',
  required: ['frame', 'values'],
  additionalProperties: false,
  properties: { frame: { type: 'integer', minimum: 0 }, values: { type: 'array', items: { type: 'number' } } },
} as const;

const CORRECTIONS = {
  type: 'object',
  required: ['settings', 'keys'],
  additionalProperties: false,
  properties: {
    settings: {
      type: 'object',
      required: ['threshold', 'widthFrames', 'radiusScale'],
      additionalProperties: false,
      properties: {
        // Added later in version 1: a file without it was made with 'blend' (project-io.ts).
        mode: { enum: ['blend', 'offset'] },
        // Added later in version 1: a file without it was made before keys taught ('off', project-io.ts).
        teach: { enum: ['off', 'points', 'sliders', 'reach', 'split'] },
        threshold: { type: 'number', exclusiveMinimum: 0, maximum: 1 },
        widthFrames: { type: 'number', minimum: 0 },
        radiusScale: { type: 'number', exclusiveMinimum: 0 },
      },
    },
    keys: { type: 'array', items: KEY },
  },
} as const;

const CURVES = {
  type: 'object',
  required: ['fps', 'startTime', 'frameCount', 'sliderNames', 'ranges', 'values'],
  additionalProperties: false,
  properties: {
    fps: { type: 'number', exclusiveMinimum: 0 },
    startTime: { type: 'number' },
    frameCount: { type: 'integer', minimum: 1 },
    sliderNames: { type: 'array', items: { type: 'string' } },
    ranges: { type: 'array', items: { type: 'array', items: { type: 'number' }, minItems: 2, maxItems: 2 } },
    values: { type: 'string', description: 'Float64 × frameCount × sliders, frame-major, base64.' },
    head: { type: 'string', description: "Float64 × frameCount × 4: the actor's head rotation per frame (quaternion x, y, z, w in rig space), base64." },
  },
} as const;

/** The reference video by name and content (its bytes stay out of the file; the autosave keeps them). */
const VIDEO_REFERENCE = {
  type: nullableObject,
  required: ['name', 'sha256', 'fps', 'offsetFrames'],
  additionalProperties: false,
  properties: {
    name: { type: 'string' },
    sha256: { type: 'string', pattern: '^[0-9a-f]{64}$' },
    fps: { type: 'number', exclusiveMinimum: 0 },
    offsetFrames: { type: 'integer' },
    layout: { enum: ['split', 'overlay'] },
    opacity: { type: 'number', minimum: 0, maximum: 1 },
  },
} as const;

const RESULTS = {
  type: nullableObject,
  required: ['solved'],
  additionalProperties: false,
  properties: {
    solved: CURVES,
    residuals: { type: 'string', description: 'Float32 × frameCount per-frame fit residual, base64.' },
    rejected: { type: 'string', description: 'Int32 × frameCount: per frame, the tracked points the robust weights rejected (glitches), base64.' },
    corrected: { type: 'string', description: 'The curves with the correction keys blended in, same shape as solved, Float64 base64.' },
    mask: { type: 'string', description: 'Float32 × frameCount correction blend mask in [0, 1], base64.' },
  },
} as const;

export const PROJECT_SCHEMA_V1 = {
  $id: 'https://glissoir.invalid/schemas/project-1.json',
  type: 'object',
  required: ['format', 'version', 'rig', 'performance', 'map', 'solveSettings', 'corrections', 'results'],
  additionalProperties: false,
  properties: {
    $schema: { type: 'string' },
    format: { const: PROJECT_FORMAT },
    version: { const: PROJECT_VERSION },
    savedAt: { type: 'string' },
    rig: RIG_REFERENCE,
    performance: PERFORMANCE,
    map: MAP,
    solveSettings: SOLVE_SETTINGS,
    corrections: CORRECTIONS,
    results: RESULTS,
    video: VIDEO_REFERENCE,
  },
} as const;

/**
 * The version-0 draft (before the map had zones of its own and corrections had settings): the map was a bare array
 * of bindings, the correction keys sat at the top level, solve settings could be partial.
 */
export const PROJECT_SCHEMA_V0 = {
  $id: 'https://glissoir.invalid/schemas/project-0.json',
  type: 'object',
  required: ['version', 'rig', 'performance', 'map'],
  additionalProperties: false,
  properties: {
    format: { const: PROJECT_FORMAT },
    version: { const: 0 },
    savedAt: { type: 'string' },
    rig: RIG_REFERENCE,
    performance: PERFORMANCE,
    map: { type: ['array', 'null'], items: MAP_POINT_SCHEMA },
    solveSettings: { ...SOLVE_SETTINGS, required: [] },
    keys: { type: 'array', items: KEY },
    results: RESULTS,
  },
} as const;
