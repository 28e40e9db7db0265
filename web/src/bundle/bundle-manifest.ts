// What a bundle (NAME.glissoir.zip, docs/bundle.md) holds and how its manifest names it: one project file, the rig
// and its sidecar, the take in its original bytes, the map and curves files it was made from, the reference video,
// each entry by path, role, size and SHA-256. The manifest's JSON Schema is validated with ajv's standalone code
// generated ahead of time (bundle-validate.generated.js; the app's CSP forbids eval), so it keeps to keywords whose
// code needs no ajv runtime import. Free of React and three.js.
export const BUNDLE_FORMAT = 'glissoir.bundle';
export const BUNDLE_VERSION = 1;
export const BUNDLE_EXTENSION = '.glissoir.zip';
export const MANIFEST_PATH = 'manifest.json';
export const PROJECT_ENTRY = 'project.glissoir.json';

/** What each entry is; every role but `project` is optional, and none appears twice. */
export const BUNDLE_ROLES = ['project', 'rig', 'rig-sidecar', 'take', 'map', 'curves', 'video'] as const;
export type BundleRole = (typeof BUNDLE_ROLES)[number];

/** Where each role's file sits in the zip (the project at the top, the others in a folder named after the role). */
export const ROLE_FOLDER: Record<Exclude<BundleRole, 'project'>, string> = {
  rig: 'rig/',
  'rig-sidecar': 'rig/',
  take: 'take/',
  map: 'map/',
  curves: 'curves/',
  video: 'video/',
};

export interface BundleEntry {
  path: string;
  role: BundleRole;
  /** Unpacked size in bytes. */
  bytes: number;
  /** SHA-256 of the unpacked bytes, lower-case hex. */
  sha256: string;
}

export interface BundleManifest {
  format: typeof BUNDLE_FORMAT;
  version: number;
  /** The program that wrote it ("glissoir 0.1.0 app", "glissoir 0.1.0 cli"). */
  createdBy: string;
  createdAt: string;
  /** Free text for the partner or the studio (what to correct, what was done). */
  notes?: string;
  entries: BundleEntry[];
}

/**
 * The most a bundle may unpack to, all entries together: a reference video of a long take fits, a zip bomb does not.
 * Checked on the sizes the zip declares before anything is inflated, and again while inflating.
 */
export const MAX_UNPACKED_BYTES = 1024 * 1024 * 1024;
/** The manifest is small text; a bigger one is refused before it is parsed. */
export const MAX_MANIFEST_BYTES = 1024 * 1024;

export const BUNDLE_MANIFEST_SCHEMA = {
  $id: 'https://glissoir.invalid/schemas/bundle-manifest-1.json',
  type: 'object',
  required: ['format', 'version', 'createdBy', 'createdAt', 'entries'],
  additionalProperties: false,
  properties: {
    format: { const: BUNDLE_FORMAT },
    version: { const: BUNDLE_VERSION },
    createdBy: { type: 'string' },
    createdAt: { type: 'string' },
    notes: { type: 'string' },
    entries: {
      type: 'array',
      items: {
        type: 'object',
        required: ['path', 'role', 'bytes', 'sha256'],
        additionalProperties: false,
        properties: {
          path: { type: 'string' },
          role: { enum: BUNDLE_ROLES },
          bytes: { type: 'integer', minimum: 0 },
          sha256: { type: 'string', pattern: '^[0-9a-f]{64}$' },
        },
      },
    },
  },
} as const;
