// Reads a bundle (docs/bundle.md), refusing anything that is not exactly what a Glissoir wrote: a damaged or
// truncated zip, entry paths that could escape a folder ("..", absolute, backslashes), more unpacked bytes than
// MAX_UNPACKED_BYTES (the sizes the zip declares are checked before anything is inflated, and each entry is capped at
// its declared size while it inflates: a zip bomb stops at the first chunk past it), a manifest of an unknown format
// or version, an entry missing from the zip or one the manifest does not list, a size or SHA-256 that does not
// match, then the project file itself (project-io.ts) and what ties it to the other entries. Every error is a
// BundleFileError naming the bundle and the entry. Shared by the app and the CLI; free of React and three.js.
import { Unzip, UnzipInflate, unzipSync, type UnzipFile } from 'fflate';
import { jsonSyntaxPlace } from '../domain/json-text';
import { sha256Hex } from '../project/content-hash';
import type { ProjectDocument } from '../project/project-document';
import { parseProject, ProjectFileError } from '../project/project-io';
import { BUNDLE_FORMAT, BUNDLE_VERSION, MANIFEST_PATH, MAX_MANIFEST_BYTES, MAX_UNPACKED_BYTES, type BundleManifest, type BundleRole } from './bundle-manifest';
import validateManifest from './bundle-validate.generated.js';
import type { BundleFile } from './bundle-write';

export class BundleFileError extends Error {
  constructor(
    readonly file: string,
    /** The entry at fault (a path in the zip), or null for the zip as a whole. */
    readonly entry: string | null,
    message: string,
  ) {
    super(`${file}: ${entry ? `${entry}: ` : ''}${message}`);
    this.name = 'BundleFileError';
  }
}

export interface OpenedBundle {
  fileName: string;
  manifest: BundleManifest;
  project: ProjectDocument;
  /** The files by role (the project's own text under 'project'). */
  files: Partial<Record<BundleRole, BundleFile & { path: string }>>;
  /** Bytes of the zip and of its entries unpacked. */
  packedBytes: number;
  unpackedBytes: number;
}

export interface BundleLimits {
  maxUnpackedBytes?: number;
}

/** Pushed to the streaming inflater a piece at a time, so no entry inflates more than ~1000 × this past its cap. */
const CHUNK = 16 * 1024;

const mb = (n: number) => `${(n / 1e6).toFixed(n < 1e7 ? 2 : 0)} MB`;

/** Why a path may not be an entry of a bundle, or null when it is a plain relative path. */
export function unsafePath(path: string): string | null {
  if (path === '') return 'an empty path';
  if (path.includes('\\')) return 'a path with a backslash (only "/" separates folders)';
  if (path.startsWith('/') || /^[A-Za-z]:/.test(path)) return 'an absolute path';
  if (/[\u0000-\u001f]/.test(path)) return 'a path with a control character';
  const parts = path.split('/');
  if (parts.some((p) => p === '..')) return 'a path with ".." (it could be unpacked outside its folder)';
  if (parts.some((p) => p === '' || p === '.')) return 'a path with an empty or "." folder';
  return null;
}

interface Listed {
  name: string;
  packed: number;
  declared: number;
  compression: number;
}

/**
 * A bundle has a handful of entries; a directory claiming more (a zip64 count can say four billion, each one a step
 * of the directory walk) is refused at the first one past this, before the walk goes on.
 */
export const MAX_ENTRIES = 1000;

/** The zip's central directory: names and declared sizes, nothing inflated. */
function directory(bytes: Uint8Array, fileName: string): Listed[] {
  const listed: Listed[] = [];
  try {
    unzipSync(bytes, {
      filter: (f) => {
        if (listed.length === MAX_ENTRIES) throw new BundleFileError(fileName, null, `holds more than ${MAX_ENTRIES} entries: not a Glissoir bundle`);
        listed.push({ name: f.name, packed: f.size, declared: f.originalSize, compression: f.compression });
        return false;
      },
    });
  } catch (error) {
    if (error instanceof BundleFileError) throw error;
    throw new BundleFileError(fileName, truncatedEntry(bytes), `not a complete zip archive (${(error as Error).message}): truncated, damaged, or not a bundle`);
  }
  return listed;
}

/**
 * For a zip whose directory cannot be read: the entry the data stops in (the local headers, read in order), so the
 * message says where a truncated download ends. Inflates nothing.
 */
function truncatedEntry(bytes: Uint8Array): string | null {
  let last: string | null = null;
  try {
    const unzip = new Unzip((file) => {
      last = file.name;
    });
    for (let at = 0; at < bytes.length; at += CHUNK) unzip.push(bytes.subarray(at, at + CHUNK), at + CHUNK >= bytes.length);
  } catch {
    // What was read up to the failure is the answer.
  }
  return last;
}

/**
 * Inflates every listed entry, each capped at the size the directory declares and all at `maxTotal`. The local
 * headers are read again by the streaming reader; an entry there that the directory does not list is refused.
 */
function inflate(bytes: Uint8Array, listed: Listed[], fileName: string, maxTotal: number): Map<string, Uint8Array> {
  const declared = new Map(listed.map((l) => [l.name, l.declared]));
  const chunks = new Map<string, Uint8Array[]>();
  const counts = new Map<string, number>();
  const done = new Set<string>();
  let total = 0;
  let failure: BundleFileError | null = null;
  const fail = (entry: string | null, message: string): never => {
    failure = new BundleFileError(fileName, entry, message);
    throw failure;
  };
  const unzip = new Unzip((file: UnzipFile) => {
    const cap = declared.get(file.name);
    if (cap === undefined) fail(file.name, 'is in the zip data but not in its directory: the zip was altered');
    if (chunks.has(file.name)) fail(file.name, 'appears twice in the zip data');
    chunks.set(file.name, []);
    counts.set(file.name, 0);
    file.ondata = (error, data, final) => {
      // fflate's inflater catches what this handler throws and hands it back as an error: the first failure stands.
      if (failure) throw failure;
      if (error) fail(file.name, `could not be inflated (${error.message}): the zip is damaged`);
      const n = counts.get(file.name)! + data.length;
      total += data.length;
      if (n > cap!) fail(file.name, `inflates past the ${cap} bytes the zip declares for it: refused (a zip bomb, or a damaged zip)`);
      if (total > maxTotal) fail(file.name, `the bundle inflates past ${mb(maxTotal)}: refused`);
      counts.set(file.name, n);
      if (data.length) chunks.get(file.name)!.push(data);
      if (final) done.add(file.name);
    };
    file.start();
  });
  unzip.register(UnzipInflate);
  try {
    for (let at = 0; at < bytes.length; at += CHUNK) unzip.push(bytes.subarray(at, at + CHUNK), at + CHUNK >= bytes.length);
  } catch (error) {
    if (failure) throw failure;
    throw new BundleFileError(fileName, null, `the zip data could not be read (${(error as Error).message}): damaged or truncated`);
  }
  const out = new Map<string, Uint8Array>();
  for (const l of listed) {
    const got = counts.get(l.name);
    if (got === undefined) fail(l.name, 'is in the zip directory but its data is missing: the zip is damaged');
    if (!done.has(l.name) || got !== l.declared) fail(l.name, `holds ${got} bytes, the zip declares ${l.declared}: the zip is damaged or truncated`);
    const parts = chunks.get(l.name)!;
    const whole = parts.length === 1 ? parts[0] : new Uint8Array(got!);
    if (parts.length !== 1) {
      let at = 0;
      for (const p of parts) whole.set(p, (at += p.length) - p.length);
    }
    out.set(l.name, whole);
  }
  return out;
}

function parseManifest(bytes: Uint8Array, fileName: string): BundleManifest {
  const fail = (message: string): never => {
    throw new BundleFileError(fileName, MANIFEST_PATH, message);
  };
  let text: string;
  try {
    text = new TextDecoder('utf-8', { fatal: true }).decode(bytes);
  } catch {
    return fail('is not UTF-8 text');
  }
  let json: unknown;
  try {
    json = JSON.parse(text);
  } catch (error) {
    return fail(`not valid JSON (${jsonSyntaxPlace(text, error as Error)})`);
  }
  if (typeof json !== 'object' || json === null || Array.isArray(json)) return fail('must be a JSON object');
  const m = json as Record<string, unknown>;
  if (m.format !== BUNDLE_FORMAT) fail(`/format is ${JSON.stringify(m.format)}, not "${BUNDLE_FORMAT}": this is not a Glissoir bundle`);
  if (typeof m.version !== 'number' || !Number.isInteger(m.version) || m.version < 1) fail(`/version must be a whole number ≥ 1, got ${JSON.stringify(m.version)}`);
  if ((m.version as number) > BUNDLE_VERSION) fail(`/version is ${m.version}: made by a newer Glissoir; this one reads bundle version ${BUNDLE_VERSION}`);
  if (!validateManifest(json)) {
    const e = [...(validateManifest.errors ?? [])].sort((a, b) => b.instancePath.length - a.instancePath.length)[0];
    const allowed = e?.params && 'allowedValues' in e.params ? ` (${(e.params.allowedValues as unknown[]).join(', ')})` : '';
    const extra = e?.params && 'additionalProperty' in e.params ? ` ("${e.params.additionalProperty}")` : '';
    fail(`${e?.instancePath || '/'} ${e?.message ?? 'is invalid'}${allowed}${extra}`);
  }
  return json as BundleManifest;
}

/** A bundle unzipped and its manifest read, before the hashes are compared (they need an await: readBundle). */
export interface UnpackedBundle {
  fileName: string;
  manifest: BundleManifest;
  unpacked: Map<string, Uint8Array>;
  packedBytes: number;
}

/** Steps 1–3 of reading: the zip's directory, its data inflated under the caps, the manifest and the set of entries. */
export function unpackBundle(data: Uint8Array | ArrayBuffer, fileName: string, limits: BundleLimits = {}): UnpackedBundle {
  const bytes = data instanceof Uint8Array ? data : new Uint8Array(data);
  const maxTotal = limits.maxUnpackedBytes ?? MAX_UNPACKED_BYTES;
  const fail = (entry: string | null, message: string): never => {
    throw new BundleFileError(fileName, entry, message);
  };

  // 1. The directory: paths and declared sizes, before a byte is inflated.
  const listed = directory(bytes, fileName);
  const seen = new Set<string>();
  let declaredTotal = 0;
  for (const l of listed) {
    const unsafe = unsafePath(l.name);
    if (unsafe) fail(l.name, `${unsafe}: refused`);
    if (seen.has(l.name)) fail(l.name, 'appears twice in the zip');
    seen.add(l.name);
    if (l.compression !== 0 && l.compression !== 8) fail(l.name, `uses compression method ${l.compression}; a bundle stores or deflates`);
    declaredTotal += l.declared;
    if (declaredTotal > maxTotal) fail(l.name, `declares ${mb(l.declared)} unpacked, and the bundle ${mb(declaredTotal)} so far: more than the ${mb(maxTotal)} a bundle may hold (a zip bomb?)`);
  }
  const manifestListed = listed.find((l) => l.name === MANIFEST_PATH);
  if (!manifestListed) fail(MANIFEST_PATH, 'is missing: this zip is not a Glissoir bundle');
  if (manifestListed!.declared > MAX_MANIFEST_BYTES) fail(MANIFEST_PATH, `declares ${mb(manifestListed!.declared)}; a manifest is at most ${mb(MAX_MANIFEST_BYTES)}`);

  // 2. The data, each entry capped at its declared size while it inflates.
  const unpacked = inflate(bytes, listed, fileName, maxTotal);

  // 3. The manifest, and the zip's entries against it: the same set and sizes.
  const manifest = parseManifest(unpacked.get(MANIFEST_PATH)!, fileName);
  const listedPaths = new Set(manifest.entries.map((e) => e.path));
  const roles = new Set<BundleRole>();
  for (const [i, e] of manifest.entries.entries()) {
    const unsafe = unsafePath(e.path);
    if (unsafe) fail(e.path, `${unsafe} (manifest entry ${i}): refused`);
    if (e.path === MANIFEST_PATH) fail(MANIFEST_PATH, `lists itself (entry ${i})`);
    if (manifest.entries.findIndex((x) => x.path === e.path) !== i) fail(e.path, `is listed twice in ${MANIFEST_PATH}`);
    if (roles.has(e.role)) fail(e.path, `is a second "${e.role}" entry (the first is ${manifest.entries.find((x) => x.role === e.role)!.path})`);
    roles.add(e.role);
  }
  for (const l of listed) if (l.name !== MANIFEST_PATH && !listedPaths.has(l.name)) fail(l.name, `is in the zip but not listed in ${MANIFEST_PATH}: refused (the bundle was altered)`);
  for (const e of manifest.entries) {
    const got = unpacked.get(e.path);
    if (!got) fail(e.path, `is listed in ${MANIFEST_PATH} but missing from the zip`);
    if (got!.length !== e.bytes) fail(e.path, `holds ${got!.length} bytes, ${MANIFEST_PATH} says ${e.bytes}: the entry was changed after the bundle was made`);
  }
  if (!roles.has('project')) fail(MANIFEST_PATH, 'lists no project entry (role "project")');
  if (roles.has('rig-sidecar') && !roles.has('rig')) fail(manifest.entries.find((e) => e.role === 'rig-sidecar')!.path, 'is a rig sidecar without a rig');
  return { fileName, manifest, unpacked, packedBytes: bytes.length };
}

/** Step 4: each entry's SHA-256 (`hashes`, by path) against the manifest, then the project and what ties it to the other entries. */
export function assembleBundle(u: UnpackedBundle, hashes: ReadonlyMap<string, string>): OpenedBundle {
  const { fileName, manifest, unpacked } = u;
  const fail = (entry: string | null, message: string): never => {
    throw new BundleFileError(fileName, entry, message);
  };
  for (const e of manifest.entries) {
    const sha = hashes.get(e.path) ?? '';
    if (sha !== e.sha256) fail(e.path, `its SHA-256 ${sha.slice(0, 12)}… is not the manifest's ${e.sha256.slice(0, 12)}…: the entry was changed after the bundle was made`);
  }
  const roles = new Map(manifest.entries.map((e) => [e.role, e]));
  const files: OpenedBundle['files'] = {};
  for (const [role, e] of roles) files[role] = { path: e.path, name: e.path.split('/').pop()!, bytes: unpacked.get(e.path)! };

  const projectPath = roles.get('project')!.path;
  let project: ProjectDocument;
  try {
    project = parseProject(new TextDecoder().decode(files.project!.bytes), projectPath);
  } catch (error) {
    if (error instanceof ProjectFileError) throw new BundleFileError(fileName, null, error.message);
    throw error;
  }
  if (files.rig) {
    const rig = project.rig;
    if (!rig || rig.kind !== 'file' || rig.sha256 !== roles.get('rig')!.sha256 || rig.name !== files.rig.name) {
      fail(projectPath, `/rig does not name the bundled rig ${files.rig.path} (by name and SHA-256)`);
    }
    const sidecarText = files['rig-sidecar'] ? new TextDecoder().decode(files['rig-sidecar'].bytes) : undefined;
    if ((rig!.sidecar?.text ?? undefined) !== sidecarText) fail(projectPath, `/rig/sidecar is not the bundled sidecar${files['rig-sidecar'] ? ` ${files['rig-sidecar'].path}` : ' (the bundle has none)'}`);
  }
  if (files.video) {
    if (!project.video || project.video.sha256 !== roles.get('video')!.sha256) fail(projectPath, `/video does not name the bundled video ${files.video.path} (by SHA-256)`);
  }
  const unpackedBytes = [...unpacked.values()].reduce((n, b) => n + b.length, 0);
  return { fileName, manifest, project, files, packedBytes: u.packedBytes, unpackedBytes };
}

export async function readBundle(data: Uint8Array | ArrayBuffer, fileName: string, limits: BundleLimits = {}): Promise<OpenedBundle> {
  const u = unpackBundle(data, fileName, limits);
  const hashes = new Map<string, string>();
  for (const e of u.manifest.entries) hashes.set(e.path, await sha256Hex(u.unpacked.get(e.path)!));
  return assembleBundle(u, hashes);
}
