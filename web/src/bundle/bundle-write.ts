// Writes a bundle: the project file, the files that travel with it and the manifest naming each by role, size and
// SHA-256, as one zip (fflate). Shared by the app (Save bundle…) and the CLI (glissoir bundle create). The project
// names the rig it carries as a file by those bytes, and the video by its hash, so the bundle opens on its own.
// Free of React and three.js.
import { zipSync, type Zippable } from 'fflate';
import { sha256Hex } from '../project/content-hash';
import type { ProjectDocument } from '../project/project-document';
import { serializeProject } from '../project/project-io';
import { BUNDLE_FORMAT, BUNDLE_VERSION, MANIFEST_PATH, PROJECT_ENTRY, ROLE_FOLDER, type BundleEntry, type BundleManifest, type BundleRole } from './bundle-manifest';

export interface BundleFile {
  name: string;
  bytes: Uint8Array;
}

export interface BundleContents {
  project: ProjectDocument;
  rig?: BundleFile | null;
  rigSidecar?: BundleFile | null;
  /** The take file in its original bytes and format (the project holds its decoded points either way). */
  take?: BundleFile | null;
  map?: BundleFile | null;
  curves?: BundleFile | null;
  video?: BundleFile | null;
  notes?: string;
  createdBy: string;
  createdAt?: string;
}

/** A file's name as the last part of a path, safe in a zip: no folders, no backslashes, no "." or "..". */
export function entryName(name: string): string {
  const base = name.split(/[\\/]/).pop() ?? '';
  const safe = base.replace(/[\u0000-\u001f]/g, '_');
  return safe === '' || safe === '.' || safe === '..' ? 'file' : safe;
}

/** Already-compressed media are stored; text and glTF are deflated. */
const STORED_ROLES: ReadonlySet<BundleRole> = new Set(['video']);

export async function writeBundle(contents: BundleContents): Promise<Uint8Array> {
  const createdAt = contents.createdAt ?? new Date().toISOString();
  let project = contents.project;
  const files: { role: BundleRole; path: string; bytes: Uint8Array }[] = [];
  const add = (role: Exclude<BundleRole, 'project'>, file: BundleFile | null | undefined) => {
    if (file) files.push({ role, path: `${ROLE_FOLDER[role]}${entryName(file.name)}`, bytes: file.bytes });
  };
  add('rig', contents.rig);
  add('rig-sidecar', contents.rigSidecar);
  add('take', contents.take);
  add('map', contents.map);
  add('curves', contents.curves);
  add('video', contents.video);
  if (contents.rigSidecar && !contents.rig) throw new Error('a bundle with a rig sidecar needs the rig');
  if (contents.rig) {
    const sidecar = contents.rigSidecar ? { name: entryName(contents.rigSidecar.name), text: new TextDecoder().decode(contents.rigSidecar.bytes) } : undefined;
    project = { ...project, rig: { kind: 'file', name: entryName(contents.rig.name), sha256: await sha256Hex(contents.rig.bytes), ...(sidecar ? { sidecar } : {}) } };
  }
  if (contents.video) {
    const sha256 = await sha256Hex(contents.video.bytes);
    if (!project.video || project.video.sha256 !== sha256) throw new Error('the project must name the bundled video (its SHA-256, rate and offset)');
    project = { ...project, video: { ...project.video, name: entryName(contents.video.name) } };
  }
  files.unshift({ role: 'project', path: PROJECT_ENTRY, bytes: new TextEncoder().encode(serializeProject(project, createdAt)) });
  const paths = files.map((f) => f.path);
  const twice = paths.find((p, i) => paths.indexOf(p) !== i);
  if (twice) throw new Error(`two files of the bundle would be ${twice}: rename one`);

  const entries: BundleEntry[] = [];
  for (const f of files) entries.push({ path: f.path, role: f.role, bytes: f.bytes.length, sha256: await sha256Hex(f.bytes) });
  const manifest: BundleManifest = {
    format: BUNDLE_FORMAT,
    version: BUNDLE_VERSION,
    createdBy: contents.createdBy,
    createdAt,
    ...(contents.notes ? { notes: contents.notes } : {}),
    entries,
  };
  const zip: Zippable = { [MANIFEST_PATH]: new TextEncoder().encode(`${JSON.stringify(manifest, null, 1)}\n`) };
  for (const f of files) zip[f.path] = [f.bytes, { level: STORED_ROLES.has(f.role) ? 0 : 6 }];
  return zipSync(zip, { mtime: new Date(createdAt) });
}
