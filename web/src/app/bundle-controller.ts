// Bundles in the app (docs/bundle.md): Save bundle… gathers the project on screen with the rig and its sidecar, the
// take's file in its original bytes, the map and the reference video into one NAME.glissoir.zip; Open bundle… (or a
// .zip dropped on the app) reads and checks it (bundle/bundle-read.ts) before anything changes, then opens it through
// projectController.replace() — asked over work on screen, one undoable edit — with the bundled video as the
// reference video and its sync. Import corrections… takes only a partner's correction keys (from a bundle or a
// project file) onto the project open here, for the same take: merged by frame, the partner's key winning a
// conflict (bundle/merge-corrections.ts), one undoable edit, re-blended as keys set by hand.
import { formatFps } from '../timeline/timecode';
import { BUNDLE_EXTENSION } from '../bundle/bundle-manifest';
import { readBundle, type OpenedBundle } from '../bundle/bundle-read';
import { writeBundle, type BundleFile } from '../bundle/bundle-write';
import { mergeCorrections, takeHash } from '../bundle/merge-corrections';
import { serializeMap } from '../correspondence/map-io';
import { downloadFile } from '../export/download';
import { bundleNotesStore } from '../store/bundle-notes-store';
import type { ProjectDocument } from '../project/project-document';
import { parseProject } from '../project/project-io';
import { projectStore } from '../project/project-store';
import { correctionsStore } from '../store/corrections-store';
import { currentPerformance, performanceStore } from '../store/performance-store';
import { timelineStore } from '../store/timeline-store';
import { videoStore, type ReferenceVideo, type VideoState } from '../store/video-store';
import { correctionsSynced } from '../timeline/solve-controller';
import { appController } from './app-controller';
import { onFileDrop } from './file-drop';
import { performanceController } from './performance-controller';
import { describe, projectController } from './project-controller';
import { applyVideoReference, closeVideo, openVideoBytes } from './video-controller';

const bytesOf = (data: ArrayBuffer) => new Uint8Array(data);
const bufferOf = (bytes: Uint8Array) => bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
const say = (kind: 'info' | 'error', text: string) => projectStore.getState().setMessage({ kind, text });
const frames = (list: number[]) => list.join(', ');

interface OpenVideo {
  video: ReferenceVideo;
  sync: Pick<VideoState, 'fps' | 'offsetFrames' | 'layout' | 'opacity'>;
}

function openVideo(): OpenVideo | null {
  const s = videoStore.getState();
  return s.video ? { video: s.video, sync: { fps: s.fps, offsetFrames: s.offsetFrames, layout: s.layout, opacity: s.opacity } } : null;
}

/** Puts a video back as it was open (a new object URL: the store revoked the old one when it was replaced). */
function putVideo(v: OpenVideo | null): void {
  if (videoStore.getState().video?.sha256 === v?.video.sha256) return v ? videoStore.getState().setSync(v.sync) : undefined;
  if (!v) return closeVideo();
  const url = URL.createObjectURL(new Blob([v.video.bytes], { type: v.video.type }));
  videoStore.getState().setVideo({ ...v.video, url }, v.sync.fps);
  videoStore.getState().setSync(v.sync);
}

export function isBundleFile(file: File): boolean {
  return /\.zip$/i.test(file.name);
}

export class BundleController {
  /** The bundle's notes: typed in the project panel, or those of the bundle last opened (a reply keeps them). */
  get notes(): string | undefined {
    return bundleNotesStore.getState().notes.trim() || undefined;
  }

  /** The project on screen as a bundle: its name and bytes. */
  async bundle(): Promise<{ name: string; bytes: Uint8Array }> {
    await correctionsSynced(); // a key edit still re-blending would be saved with the curves from before it
    const project = await projectController.document();
    const rig = appController.rig;
    const sidecar = appController.rigSource?.sidecar;
    const performance = currentPerformance(performanceStore.getState());
    const imported = performanceController.imported;
    // The take's own file when the take on screen came from it (a take restored from a project has only its points).
    const take: BundleFile | null = imported && performance && imported.performance === performance ? { name: imported.name, bytes: bytesOf(imported.bytes) } : null;
    const video = videoStore.getState().video;
    const base = (performance?.source ?? rig?.name ?? 'project').replace(/\.[^.]+$/, '');
    const bytes = await writeBundle({
      project,
      rig: rig ? { name: rig.name, bytes: bytesOf(rig.data) } : null,
      rigSidecar: sidecar ? { name: sidecar.name, bytes: new TextEncoder().encode(sidecar.text) } : null,
      take,
      map: project.map ? { name: `${base}.map.json`, bytes: new TextEncoder().encode(serializeMap(project.map)) } : null,
      video: video ? { name: video.name, bytes: bytesOf(video.bytes) } : null,
      ...(this.notes ? { notes: this.notes } : {}),
      createdBy: 'glissoir app',
    });
    return { name: `${base}${BUNDLE_EXTENSION}`, bytes };
  }

  async saveBundle(): Promise<void> {
    try {
      const { name, bytes } = await this.bundle();
      downloadFile(name, 'application/zip', bytes);
      say('info', `saved ${name} (${(bytes.length / 1e6).toFixed(2)} MB)`);
    } catch (error) {
      say('error', `could not save the bundle: ${(error as Error).message}`);
    }
  }

  async openBundleFile(file: File): Promise<boolean> {
    return this.openBundleBytes(bytesOf(await file.arrayBuffer()), file.name);
  }

  /** Opens a bundle: refused with the entry named and nothing changed, or asked over work on screen and undoable. */
  async openBundleBytes(bytes: Uint8Array, fileName: string): Promise<boolean> {
    let opened: OpenedBundle;
    try {
      opened = await readBundle(bytes, fileName);
    } catch (error) {
      say('error', `${(error as Error).message} — the current project is unchanged`);
      return false;
    }
    const { project, files } = opened;
    // The project document holds the video by reference only: undo puts back the video that was open before.
    let before: OpenVideo | null = null;
    let after: OpenVideo | null = null;
    const what = { kind: 'project' as const, name: fileName, alsoUndo: () => putVideo(before), alsoRedo: () => putVideo(after) };
    return projectController.replace(what, async (approve) => {
      if (!(await approve())) return false;
      before = openVideo();
      try {
        // The video after the project (a project that fails to land leaves the video open untouched), with its sync.
        const notes = await projectController.restore({ ...project, video: null }, files.rig ? bufferOf(files.rig.bytes) : null, { keepHistory: true });
        if (files.take && project.performance) {
          const shown = currentPerformance(performanceStore.getState());
          if (shown) performanceController.imported = { name: files.take.name, bytes: bufferOf(files.take.bytes), performance: shown };
        }
        if (files.video && project.video) {
          try {
            await openVideoBytes(bufferOf(files.video.bytes), files.video.name, '', { fps: project.video.fps, offsetFrames: project.video.offsetFrames });
            applyVideoReference(project.video);
          } catch (error) {
            notes.push(`its video could not be opened: ${(error as Error).message}`);
          }
        }
        after = openVideo();
        bundleNotesStore.getState().setNotes(opened.manifest.notes ?? '');
        const note = opened.manifest.notes ? `; note: “${opened.manifest.notes}”` : '';
        say(notes.length ? 'error' : 'info', `opened ${fileName}: ${describe(project)}${note}${notes.length ? `; ${notes.join('; ')}` : ''}`);
        return true;
      } catch (error) {
        say('error', `${fileName}: ${(error as Error).message} — the current project is unchanged`);
        return false;
      }
    });
  }

  /**
   * A partner's correction keys (a bundle or a .glissoir.json) merged into the project open here, for the same take
   * and sliders: one undoable edit; a conflict (a frame keyed here with other values) takes the partner's key and is
   * listed. Refused, nothing changes.
   */
  async importCorrectionsFile(file: File): Promise<boolean> {
    let theirs: ProjectDocument;
    try {
      theirs = isBundleFile(file) ? (await readBundle(bytesOf(await file.arrayBuffer()), file.name)).project : parseProject(await file.text(), file.name);
      const merge = await this.merge(theirs, file.name);
      if (merge.added.length + merge.conflicts.length === 0) {
        say('info', `${file.name}: no keys to import (${merge.same.length ? `its ${merge.same.length} key${merge.same.length === 1 ? ' is' : 's are'} here already` : 'it has none'})`);
        return false;
      }
      const count = merge.added.length + merge.conflicts.length;
      correctionsStore.getState().replaceKeys(`import ${count} key${count === 1 ? '' : 's'} from ${file.name}`, merge.keys);
      const parts = [`imported from ${file.name}: ${merge.added.length ? `new keys at frames ${frames(merge.added)}` : 'no new frames'}`];
      if (merge.conflicts.length) parts.push(`the partner's key replaced ours at frames ${frames(merge.conflicts)} (keyed on both sides)`);
      if (merge.same.length) parts.push(`${merge.same.length} key${merge.same.length === 1 ? '' : 's'} already the same here`);
      say('info', `${parts.join('; ')}. Undo (Ctrl+Z) takes the import back`);
      return true;
    } catch (error) {
      say('error', `${(error as Error).message} — no keys were imported`);
      return false;
    }
  }

  private async merge(theirs: ProjectDocument, from: string) {
    const shown = currentPerformance(performanceStore.getState());
    const solved = timelineStore.getState().solved;
    if (!shown || !solved) throw new Error(`${from}: there are no solved curves here to take keys onto: open the take and solve it first`);
    if (!theirs.performance) throw new Error(`${from}: it holds no take, so its keys cannot be matched to this one`);
    const t = theirs.performance.performance;
    const [theirHash, ourHash] = [await takeHash(t), await takeHash(shown)];
    if (theirHash !== ourHash) {
      const what = (p: typeof t, hash: string) => `${p.source}, ${p.frameCount} frames at ${formatFps(p.fps)} fps, content ${hash.slice(0, 8)}…`;
      throw new Error(`${from}: its take (${what(t, theirHash)}) is not the take open here (${what(shown, ourHash)}): its keys would land on other frames`);
    }
    return mergeCorrections(
      { keys: correctionsStore.getState().keys, sliderNames: solved.sliderNames },
      { keys: theirs.corrections.keys, sliderNames: theirs.results?.solved.sliderNames ?? solved.sliderNames },
      from,
    );
  }
}

export const bundleController = new BundleController();

// A dropped .zip opens as a bundle.
onFileDrop(isBundleFile, (file) => void bundleController.openBundleFile(file));
