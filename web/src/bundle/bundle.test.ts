import { readFileSync } from 'node:fs';
import { strToU8, unzipSync, zipSync, type Zippable } from 'fflate';
import { beforeAll, describe, expect, it } from 'vitest';
import { sha256Hex } from '../project/content-hash';
import type { ProjectDocument } from '../project/project-document';
import { serializeProject } from '../project/project-io';
import { realBundleContents } from './bundle-fixtures';
import { MANIFEST_PATH, PROJECT_ENTRY, type BundleManifest } from './bundle-manifest';
import { BundleFileError, readBundle, type BundleLimits } from './bundle-read';
import { generateBundleValidator, GENERATED_BUNDLE_VALIDATOR } from './generate-bundle-validator';
import { writeBundle, type BundleContents } from './bundle-write';

const NAME = 'take.glissoir.zip';
let contents: BundleContents;
let bundle: Uint8Array;
beforeAll(async () => {
  contents = await realBundleContents();
  bundle = await writeBundle(contents);
});

async function errorOf(bytes: Uint8Array, limits?: BundleLimits): Promise<BundleFileError> {
  try {
    await readBundle(bytes, NAME, limits);
  } catch (error) {
    expect(error).toBeInstanceOf(BundleFileError);
    return error as BundleFileError;
  }
  throw new Error('the bundle was accepted');
}

/** The bundle's entries, edited, zipped again (the manifest as it was unless `edit` changes it). */
function rezip(edit: (files: Record<string, Uint8Array>) => void): Uint8Array {
  const files = unzipSync(bundle);
  edit(files);
  // The video stored, as the writer does: deflating it again would only make each case slower.
  return zipSync(Object.fromEntries(Object.entries(files).map(([path, bytes]) => [path, [bytes, { level: path.startsWith('video/') ? 0 : 1 }]])) as Zippable);
}

function editManifest(edit: (m: BundleManifest) => void): Uint8Array {
  return rezip((files) => {
    const m = JSON.parse(new TextDecoder().decode(files[MANIFEST_PATH])) as BundleManifest;
    edit(m);
    files[MANIFEST_PATH] = strToU8(JSON.stringify(m));
  });
}

/** Writes `size` as the unpacked size of `name` in its local header and its directory record (a lying zip). */
function declareSize(zip: Uint8Array, name: string, size: number): Uint8Array {
  const out = zip.slice();
  const view = new DataView(out.buffer);
  const nameBytes = strToU8(name);
  const named = (at: number) => nameBytes.every((b, i) => out[at + i] === b);
  for (let at = 0; at + 46 < out.length; at++) {
    const sig = view.getUint32(at, true);
    if (sig === 0x04034b50 && view.getUint16(at + 26, true) === nameBytes.length && named(at + 30)) view.setUint32(at + 22, size, true);
    if (sig === 0x02014b50 && view.getUint16(at + 28, true) === nameBytes.length && named(at + 46)) view.setUint32(at + 24, size, true);
  }
  return out;
}

const maxDiff = (a: ArrayLike<number>, b: ArrayLike<number>) => {
  expect(a.length).toBe(b.length);
  let m = 0;
  for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs(a[i] - b[i]) || (Number.isNaN(a[i]) !== Number.isNaN(b[i]) ? Infinity : 0));
  return m;
};

/** Every number of two projects agrees to 1e-9 (NaN samples where NaN), every other field equal. */
export function expectSameProject(got: ProjectDocument, want: ProjectDocument): void {
  const p = got.performance!.performance, q = want.performance!.performance;
  expect(maxDiff(p.positions, q.positions)).toBeLessThanOrEqual(1e-9);
  expect(maxDiff(p.times, q.times)).toBeLessThanOrEqual(1e-9);
  expect(got.results!.solved.sliderNames).toEqual(want.results!.solved.sliderNames);
  expect(maxDiff(got.results!.solved.values, want.results!.solved.values)).toBeLessThanOrEqual(1e-9);
  expect(maxDiff(got.results!.solved.head!, want.results!.solved.head!)).toBeLessThanOrEqual(1e-9);
  expect(maxDiff(got.results!.corrected!.values, want.results!.corrected!.values)).toBeLessThanOrEqual(1e-9);
  expect(got.corrections.keys.map((k) => k.frame)).toEqual(want.corrections.keys.map((k) => k.frame));
  got.corrections.keys.forEach((k, i) => expect(maxDiff(k.values, want.corrections.keys[i].values)).toBeLessThanOrEqual(1e-9));
  expect(got.corrections.settings).toEqual(want.corrections.settings);
  expect(got.solveSettings).toEqual(want.solveSettings);
  expect(got.map).toEqual(want.map);
  expect(got.video).toEqual(want.video);
}

describe('bundle', () => {
  it('round-trips the project to 1e-9, the rig, sidecar, take and map byte for byte, and the video bytes identical', async () => {
    const opened = await readBundle(bundle, NAME);
    expectSameProject(opened.project, contents.project);
    // The project names the rig it carries as a file, by its bytes and with its sidecar.
    expect(opened.project.rig).toEqual({
      kind: 'file',
      name: 'rocketbox_Female_Adult_01.glb',
      sha256: await sha256Hex(contents.rig!.bytes),
      sidecar: { name: 'rocketbox_Female_Adult_01.rig.json', text: new TextDecoder().decode(contents.rigSidecar!.bytes) },
    });
    expect(Buffer.compare(opened.files.video!.bytes, readFileSync('/work/shared/data/video/WolfgangLanger_Pexels.mp4'))).toBe(0);
    for (const role of ['rig', 'rig-sidecar', 'take', 'map'] as const) {
      const given = { rig: contents.rig, 'rig-sidecar': contents.rigSidecar, take: contents.take, map: contents.map }[role]!;
      expect(Buffer.compare(opened.files[role]!.bytes, given.bytes), role).toBe(0);
      expect(opened.files[role]!.name).toBe(given.name);
    }
    expect(opened.manifest).toMatchObject({ format: 'glissoir.bundle', version: 1, createdBy: 'glissoir test', notes: 'fix the blinks around frame 40' });
    expect(opened.manifest.entries.map((e) => [e.role, e.path])).toEqual([
      ['project', PROJECT_ENTRY],
      ['rig', 'rig/rocketbox_Female_Adult_01.glb'],
      ['rig-sidecar', 'rig/rocketbox_Female_Adult_01.rig.json'],
      ['take', 'take/facecap-track-97.csv'],
      ['map', 'map/facecap97-rocketbox.map.json'],
      ['video', 'video/WolfgangLanger_Pexels.mp4'],
    ]);
    // Written again from what was read, the bundle is the same bytes: nothing drifts through a round trip.
    const again = await writeBundle({ ...contents, project: opened.project });
    expect(Buffer.compare(again, bundle)).toBe(0);
  });

  it('has its manifest validator generated from the current schema', () => {
    expect(readFileSync(GENERATED_BUNDLE_VALIDATOR, 'utf8')).toBe(generateBundleValidator());
  });

  it('refuses a truncated bundle, naming the entry the data stops in', async () => {
    const e = await errorOf(bundle.slice(0, Math.floor(bundle.length * 0.6)));
    expect(e.message).toMatch(/^take\.glissoir\.zip: video\/WolfgangLanger_Pexels\.mp4: not a complete zip archive \(.*\): truncated, damaged, or not a bundle$/);
    expect((await errorOf(new Uint8Array(10))).message).toMatch(/^take\.glissoir\.zip: not a complete zip archive/);
  });

  it('refuses an entry whose bytes do not match the manifest hash', async () => {
    const tampered = rezip((files) => {
      const take = files['take/facecap-track-97.csv'];
      take[take.length - 3] ^= 1; // same size, one bit changed
    });
    expect((await errorOf(tampered)).message).toMatch(/^take\.glissoir\.zip: take\/facecap-track-97\.csv: its SHA-256 [0-9a-f]{12}… is not the manifest's [0-9a-f]{12}…: the entry was changed after the bundle was made$/);
    const longer = rezip((files) => {
      files['map/facecap97-rocketbox.map.json'] = strToU8(`${new TextDecoder().decode(files['map/facecap97-rocketbox.map.json'])} `);
    });
    expect((await errorOf(longer)).message).toMatch(/^take\.glissoir\.zip: map\/facecap97-rocketbox\.map\.json: holds \d+ bytes, manifest\.json says \d+/);
  });

  it('refuses an unknown version or format', async () => {
    const newer = editManifest((m) => (m.version = 2));
    expect((await errorOf(newer)).message).toBe('take.glissoir.zip: manifest.json: /version is 2: made by a newer Glissoir; this one reads bundle version 1');
    const other = editManifest((m) => ((m as { format: string }).format = 'something.else'));
    expect((await errorOf(other)).message).toBe('take.glissoir.zip: manifest.json: /format is "something.else", not "glissoir.bundle": this is not a Glissoir bundle');
    const role = editManifest((m) => ((m.entries[3] as { role: string }).role = 'script'));
    expect((await errorOf(role)).message).toMatch(/^take\.glissoir\.zip: manifest\.json: \/entries\/3\/role must be equal to one of the allowed values \(project, rig/);
    const noManifest = rezip((files) => delete files[MANIFEST_PATH]);
    expect((await errorOf(noManifest)).message).toBe('take.glissoir.zip: manifest.json: is missing: this zip is not a Glissoir bundle');
  });

  it('refuses an entry missing from the zip, and one the manifest does not list', async () => {
    const missing = rezip((files) => delete files['take/facecap-track-97.csv']);
    expect((await errorOf(missing)).message).toBe('take.glissoir.zip: take/facecap-track-97.csv: is listed in manifest.json but missing from the zip');
    const extra = rezip((files) => (files['take/notes.txt'] = strToU8('hello')));
    expect((await errorOf(extra)).message).toBe('take.glissoir.zip: take/notes.txt: is in the zip but not listed in manifest.json: refused (the bundle was altered)');
  });

  it('refuses paths that could escape their folder: "..", absolute, backslashes', async () => {
    for (const [path, why] of [
      ['../evil.txt', 'a path with ".." (it could be unpacked outside its folder)'],
      ['take/../../evil.txt', 'a path with ".." (it could be unpacked outside its folder)'],
      ['/etc/passwd', 'an absolute path'],
      ['C:/Windows/evil.dll', 'an absolute path'],
      ['rig\\evil.glb', 'a path with a backslash (only "/" separates folders)'],
    ]) {
      const bad = rezip((files) => (files[path] = strToU8('x')));
      expect((await errorOf(bad)).message, path).toBe(`take.glissoir.zip: ${path}: ${why}: refused`);
    }
  });

  it('refuses a zip bomb: by the sizes it declares before inflating, and while inflating past a size it lied about', async () => {
    // 40 MB of zeros deflates to about 40 kB.
    const zeros = new Uint8Array(40e6);
    const bomb = rezip((files) => (files['take/zeros.csv'] = zeros));
    expect(bomb.length).toBeLessThan(bundle.length + 100e3);
    const declared = await errorOf(bomb, { maxUnpackedBytes: 20e6 });
    expect(declared.message).toMatch(/^take\.glissoir\.zip: take\/zeros\.csv: declares 40 MB unpacked, and the bundle \d+ MB so far: more than the 20 MB a bundle may hold \(a zip bomb\?\)$/);
    expect(declared.entry).toBe('take/zeros.csv');
    // The same entry declaring 1000 bytes: stopped at the first chunk past them, before the manifest is even read.
    const lying = declareSize(bomb, 'take/zeros.csv', 1000);
    const start = performance.now();
    const e = await errorOf(lying);
    expect(e.message).toBe('take.glissoir.zip: take/zeros.csv: inflates past the 1000 bytes the zip declares for it: refused (a zip bomb, or a damaged zip)');
    expect(performance.now() - start).toBeLessThan(5000);
    // A directory of more entries than a bundle ever has is refused as it is walked.
    const many = rezip((files) => {
      for (let i = 0; i < 1001; i++) files[`take/${i}.txt`] = strToU8('');
    });
    expect((await errorOf(many)).message).toBe('take.glissoir.zip: holds more than 1000 entries: not a Glissoir bundle');
  });

  it('refuses a project entry that does not name the bundled rig or video, and a bad project naming its field', async () => {
    const opened = await readBundle(bundle, NAME);
    const withProject = (doc: ProjectDocument) => rezip((files) => (files[PROJECT_ENTRY] = strToU8(serializeProject(doc))));
    // A project edited inside the bundle fails its hash first; with the manifest updated, the cross-checks speak.
    const consistent = async (doc: ProjectDocument) => {
      const text = strToU8(serializeProject(doc));
      const sha = await sha256Hex(text);
      return rezip((files) => {
        files[PROJECT_ENTRY] = text;
        const m = JSON.parse(new TextDecoder().decode(files[MANIFEST_PATH])) as BundleManifest;
        Object.assign(m.entries[0], { bytes: text.length, sha256: sha });
        files[MANIFEST_PATH] = strToU8(JSON.stringify(m));
      });
    };
    expect((await errorOf(withProject({ ...opened.project, rig: { ...opened.project.rig!, sha256: 'a'.repeat(64) } }))).message).toMatch(/^take\.glissoir\.zip: project\.glissoir\.json: its SHA-256/);
    expect((await errorOf(await consistent({ ...opened.project, rig: { ...opened.project.rig!, sha256: 'a'.repeat(64) } }))).message).toBe(
      'take.glissoir.zip: project.glissoir.json: /rig does not name the bundled rig rig/rocketbox_Female_Adult_01.glb (by name and SHA-256)',
    );
    expect((await errorOf(await consistent({ ...opened.project, video: { ...opened.project.video!, sha256: 'b'.repeat(64) } }))).message).toBe(
      'take.glissoir.zip: project.glissoir.json: /video does not name the bundled video video/WolfgangLanger_Pexels.mp4 (by SHA-256)',
    );
    const badKey = { ...opened.project, corrections: { ...opened.project.corrections, keys: [{ frame: 9999, values: opened.project.corrections.keys[0].values }] } };
    expect((await errorOf(await consistent(badKey))).message).toBe("take.glissoir.zip: project.glissoir.json: /corrections/keys/0/frame 9999 is past the take's last frame (334)");
  });
});
