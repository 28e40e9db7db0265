// Projects in the app: gathers the project from the stores (project-document.ts), saves it as one .glissoir.json,
// opens one (validated and migrated by project-io.ts, then restored into the stores — or refused with the field
// named and the current project untouched), autosaves the session to IndexedDB after every change and restores it on
// reload, and routes Ctrl/Cmd+Z, Ctrl/Cmd+Shift+Z and Ctrl+Y to the app-wide edit history.
import { boundCount } from '../correspondence/map-editor';
import { downloadFile } from '../export/download';
import { isQuotaError, readSession, splitState, storageEstimate, writeRecordsApart, writeSession, writeSessionNow, type RecordKey, type SessionRecords, type StoredReview, type StoredSession } from '../project/autosave-db';
import { unsavedMessage } from '../project/autosave-quota';
import { sha256Hex } from '../project/content-hash';
import { clearHistory, historyShortcut, historyStore, onSnapshotApplied, recordSwap, redoStep, startEditHistory, swapInProgress, undoStep, type ProjectSwap } from '../project/edit-history';
import type { Performance } from '../domain/performance';
import type { ProjectDocument, RigReference } from '../project/project-document';
import { parseProject, PROJECT_EXTENSION, serializeProject } from '../project/project-io';
import { projectStore } from '../project/project-store';
import { appStore } from '../store/app-store';
import { ask } from '../store/confirm-store';
import { askImport } from '../store/import-question-store';
import { correctionsStore } from '../store/corrections-store';
import { correspondenceStore } from '../store/correspondence-store';
import { currentPerformance, performanceStore } from '../store/performance-store';
import { timelineStore } from '../store/timeline-store';
import { correctionsSynced, currentSolvedFor } from '../timeline/solve-controller';
import { appController, type Approve, type DemoRig } from './app-controller';
import { correspondenceController } from './correspondence-controller';
import { onFileDrop } from './file-drop';
import { performanceController, type DemoPerformance } from './performance-controller';
import { solverSupervisor } from './solver-supervisor';
import { applyVideoReference, videoReference } from './video-controller';

const AUTOSAVE_DELAY_MS = 400;
/** After the debounce, the write waits for the page to be idle, at most this long (ms). */
const AUTOSAVE_IDLE_TIMEOUT_MS = 1000;

/** What a replacement opens; what the project document does not hold (a bundle's video) is undone by the hooks. */
export interface ReplaceWhat {
  kind: 'take' | 'rig' | 'project';
  name: string;
  alsoUndo?: () => void | Promise<void>;
  alsoRedo?: () => void | Promise<void>;
}
/** How long a reload waits for the start-up demo rig and performance before restoring over them. */
const STARTUP_SETTLE_MS = 20_000;

const hashes = new WeakMap<ArrayBuffer, Promise<string>>();
function hashOf(data: ArrayBuffer): Promise<string> {
  let h = hashes.get(data);
  if (!h) hashes.set(data, (h = sha256Hex(data)));
  return h;
}

export class ProjectController {
  private started = false;
  private restoring = false;
  private autosaveOn = false;
  private timer: ReturnType<typeof setTimeout> | null = null;
  private idle: number | null = null;
  /** The autosave's debounce is running (before its idle wait), and when the stores last changed. */
  private delaying = false;
  private changedAt = 0;
  /** What the database holds now, by reference: only changed records are written. */
  private written: { rigData: ArrayBuffer | null; rigSidecar: unknown; performance: unknown; state: unknown[]; solved: unknown } = { rigData: null, rigSidecar: null, performance: null, state: [], solved: undefined };
  /** Resolves when the start-up restore is over (tests and the first autosave wait on it). */
  ready: Promise<void> = Promise.resolve();

  start(): void {
    if (this.started) return;
    this.started = true;
    startEditHistory();
    solverSupervisor.start();
    // A take's file that leaves its axes, unit or rate open asks the user before it lands (import-questions.ts).
    performanceController.askImport = askImport;
    // Undo may bring back another zone assignment: the point cloud's colours follow.
    onSnapshotApplied((snap) => snap.map && correspondenceController.cloud?.setZones(snap.map.points.map((p) => p.zone)));
    window.addEventListener('keydown', (event) => this.onKey(event), { capture: true });
    // Leaving or reloading the page inside the autosave's debounce must not lose the last edit: write it now.
    const flush = () => {
      if (!this.timer) return;
      this.cancelScheduledAutosave();
      this.autosaveNow();
    };
    window.addEventListener('pagehide', flush);
    document.addEventListener('visibilitychange', () => document.visibilityState === 'hidden' && flush());
    for (const store of [appStore, performanceStore, correspondenceStore, correctionsStore, timelineStore] as { subscribe(f: () => void): () => void }[]) {
      store.subscribe(() => this.scheduleAutosave());
    }
    this.ready = this.restoreSession();
  }

  // ---------------------------------------------------------------- undo / redo

  private onKey(event: KeyboardEvent): void {
    const action = historyShortcut(event);
    if (!action) return;
    const target = event.target as HTMLElement | null;
    // Text fields keep their own undo.
    if (target && (target.isContentEditable || target.tagName === 'TEXTAREA' || (target.tagName === 'INPUT' && !['range', 'checkbox', 'button', 'radio'].includes((target as HTMLInputElement).type)))) return;
    event.preventDefault();
    // The app-wide history owns these keys: the panels' handlers must not undo a second time.
    event.stopImmediatePropagation();
    this.step(action);
  }

  step(action: 'undo' | 'redo'): string | null {
    const { label, done } = action === 'undo' ? undoStep() : redoStep();
    const verb = action === 'undo' ? 'undid' : 'redid';
    if (!label) {
      projectStore.getState().setMessage({ kind: 'info', text: swapInProgress() ? `wait: ${this.swapLabel ?? 'the project'} is still being restored` : `nothing to ${action}` });
      return null;
    }
    this.swapLabel = label;
    projectStore.getState().setMessage({ kind: 'info', text: `${verb}: ${label}` });
    done.then(
      () => this.swapLabel === label && (this.swapLabel = null),
      (error: Error) => projectStore.getState().setMessage({ kind: 'error', text: `could not ${action} ${label}: ${error.message}` }),
    );
    return label;
  }

  // ---------------------------------------------------------------- replacing the take, the rig or the project

  private swapLabel: string | null = null;

  /**
   * Replaces the take, the rig or the whole project as one undoable edit. `load` does it, calling `approve` once
   * the new one has parsed and before it lands (a refused file never gets that far: nothing changes, nothing is
   * asked or recorded), and resolves true when it landed. Over work the replacement takes off screen (solved
   * curves, correction keys, bindings made by hand) approve asks the user first; undo (Ctrl+Z) restores the project
   * as it was, redo the one that replaced it.
   */
  replace(what: ReplaceWhat, load: (approve: Approve) => Promise<boolean>): Promise<boolean> {
    // One at a time, in the order asked: a take chosen while the rig chosen just before still lands waits for it.
    const next = this.replacing.then(() => this.replaceNow(what, load));
    this.replacing = next.then(
      () => undefined,
      () => undefined,
    );
    return next;
  }

  private replacing: Promise<void> = Promise.resolve();

  private async replaceNow(what: ReplaceWhat, load: (approve: Approve) => Promise<boolean>): Promise<boolean> {
    if (swapInProgress()) {
      projectStore.getState().setMessage({ kind: 'info', text: `wait: ${this.swapLabel ?? 'the project'} is still being restored` });
      return false;
    }
    let before: { doc: ProjectDocument; rig: ArrayBuffer | null } | null = null;
    const messageBefore = projectStore.getState().message;
    const approve: Approve = async () => {
      const work = workOnScreen();
      if (work.length > 0) {
        const shown = what.kind === 'rig' ? appController.rig?.name : currentPerformance(performanceStore.getState())?.source;
        const yes = await ask({
          title: `Open ${what.kind === 'project' ? 'the project' : `the ${what.kind}`} ${what.name}?`,
          lines: [
            `It replaces ${what.kind === 'project' ? 'the project on screen' : `the ${what.kind} on screen${shown ? ` (${shown})` : ''}`}, with ${joinWords(work)}.`,
            'Undo (Ctrl+Z) brings it all back.',
          ],
          confirm: `Open ${what.name}`,
          cancel: 'Keep what is open',
        });
        if (!yes) {
          projectStore.getState().setMessage({ kind: 'info', text: `kept the project on screen; ${what.name} was not opened` });
          return false;
        }
      }
      before = { doc: await this.document(), rig: appController.rig?.data ?? null };
      return true;
    };
    return recordSwap(`open ${what.kind} ${what.name}`, async (): Promise<ProjectSwap | null> => {
      if (!(await load(approve)) || !before) return null;
      // Opened: what the bar said of an earlier file ("… was not opened", a refusal) is old news (issue 31 item 3).
      if (projectStore.getState().message === messageBefore) projectStore.getState().setMessage(null);
      appController.clearRigRefusal();
      const was = before;
      let after: { doc: ProjectDocument; rig: ArrayBuffer | null } | null = null;
      return {
        undo: async () => {
          after = { doc: await this.document(), rig: appController.rig?.data ?? null };
          await this.restore(was.doc, was.rig, { keepHistory: true });
          await what.alsoUndo?.();
        },
        redo: async () => {
          if (after) await this.restore(after.doc, after.rig, { keepHistory: true });
          await what.alsoRedo?.();
        },
      };
    });
  }

  /** A demo take chosen in the picker, as one undoable edit. */
  openDemoPerformance(entry: DemoPerformance): Promise<boolean> {
    return this.replace({ kind: 'take', name: entry.file }, async (approve) => {
      const shown = currentPerformance(performanceStore.getState());
      await performanceController.loadDemoPerformance(entry, approve);
      return landedTake(shown);
    });
  }

  /** A take file picked or dropped, as one undoable edit. */
  openPerformanceFile(file: File): Promise<boolean> {
    return this.replace({ kind: 'take', name: file.name }, async (approve) => {
      const shown = currentPerformance(performanceStore.getState());
      await performanceController.loadPerformanceFile(file, approve);
      return landedTake(shown);
    });
  }

  /** A demo rig chosen in the picker, as one undoable edit. */
  openDemoRig(entry: DemoRig): Promise<boolean> {
    return this.replace({ kind: 'rig', name: entry.file }, async (approve) => {
      const shown = appController.rig;
      await appController.loadDemoRig(entry, approve);
      return appController.rig !== shown && appStore.getState().rig.state === 'loaded';
    });
  }

  /** Rig files picked or dropped (a .glb/.gltf and/or its sidecar), as one undoable edit. */
  openRigFiles(files: File[]): Promise<boolean> {
    return this.replace({ kind: 'rig', name: files.map((f) => f.name).join(' + ') }, async (approve) => {
      const shown = appController.rig;
      await appController.loadRigFiles(files, approve);
      return appController.rig !== shown && appStore.getState().rig.state === 'loaded';
    });
  }

  // ---------------------------------------------------------------- gathering and saving

  /** The last rig reference computed, with the rig data it is for (its hash needs an await). */
  private rigRefCache: { data: ArrayBuffer; sidecar: unknown; ref: RigReference } | null = null;

  private async rigReference(): Promise<RigReference | null> {
    const rig = appController.rig;
    if (!rig) return null;
    const source = appController.rigSource;
    const sha256 = await hashOf(rig.data);
    const ref: RigReference = source?.demo
      ? { kind: 'demo', id: source.demo.id, name: rig.name, sha256 }
      : { kind: 'file', name: rig.name, sha256, ...(source?.sidecar ? { sidecar: source.sidecar } : {}) };
    this.rigRefCache = { data: rig.data, sidecar: source?.sidecar ?? null, ref };
    return ref;
  }

  /** The project as it is now. */
  async document(): Promise<ProjectDocument> {
    return this.documentWith(await this.rigReference());
  }

  /** The project now, without awaiting (the rig's reference from the cache), or null when the cache is stale. */
  private documentNow(): ProjectDocument | null {
    const rig = appController.rig;
    const cache = this.rigRefCache;
    if (rig && (!cache || cache.data !== rig.data || cache.sidecar !== (appController.rigSource?.sidecar ?? null))) return null;
    return this.documentWith(rig ? cache!.ref : null);
  }

  private documentWith(rig: RigReference | null): ProjectDocument {
    const performance = currentPerformance(performanceStore.getState());
    const timeline = timelineStore.getState();
    const corrections = correctionsStore.getState();
    const corrected = timeline.solved && timeline.curves && timeline.curves !== timeline.solved ? { values: timeline.curves.values, mask: timeline.correctionMask } : null;
    return {
      rig,
      performance: performance ? { demo: performanceController.demo?.id ?? null, performance } : null,
      map: correspondenceStore.getState().map,
      solveSettings: timeline.solveSettings,
      corrections: { settings: corrections.settings, keys: corrections.keys },
      results: timeline.solved ? { solved: timeline.solved, residuals: timeline.residuals, rejected: timeline.rejected, corrected } : null,
      video: videoReference(),
    };
  }

  async projectText(): Promise<{ name: string; text: string }> {
    const doc = await this.document();
    const base = (doc.performance?.performance.source ?? doc.rig?.name ?? 'project').replace(/\.[^.]+$/, '');
    return { name: `${base}${PROJECT_EXTENSION}`, text: serializeProject(doc) };
  }

  async saveProjectFile(): Promise<void> {
    try {
      await correctionsSynced(); // a key edit still re-blending would be saved with the curves from before it
      const { name, text } = await this.projectText();
      downloadFile(name, 'application/json', new TextEncoder().encode(text));
      projectStore.getState().setMessage({ kind: 'info', text: `saved ${name} (${(text.length / 1e6).toFixed(2)} MB)` });
    } catch (error) {
      projectStore.getState().setMessage({ kind: 'error', text: `could not save the project: ${(error as Error).message}` });
    }
  }

  // ---------------------------------------------------------------- opening and restoring

  /**
   * Opens a .glissoir.json; a bad file is refused with its field named and nothing changes. Over work on screen it
   * asks first, and it is undoable like opening a take.
   */
  async openProjectText(text: string, fileName: string): Promise<boolean> {
    let doc: ProjectDocument;
    try {
      doc = parseProject(text, fileName);
    } catch (error) {
      projectStore.getState().setMessage({ kind: 'error', text: `${(error as Error).message} — the current project is unchanged` });
      return false;
    }
    return this.replace({ kind: 'project', name: fileName }, async (approve) => {
      if (!(await approve())) return false;
      try {
        const notes = await this.restore(doc, null, { keepHistory: true }).catch((error: Error) => {
          throw new Error(`${fileName}: ${error.message}`);
        });
        // What could not come with it (the rig differs, the video is not open) is said with it.
        projectStore.getState().setMessage({ kind: 'info', text: `opened ${fileName}: ${describe(doc)}${notes.length ? `; ${notes.join('; ')}` : ''}` });
        return true;
      } catch (error) {
        projectStore.getState().setMessage({ kind: 'error', text: `${(error as Error).message} — the current project is unchanged` });
        return false;
      }
    });
  }

  async openProjectFile(file: File): Promise<boolean> {
    return this.openProjectText(await file.text(), file.name);
  }

  /** Brings the rig of `ref` on screen (or keeps it); throws, changing nothing, when it cannot. */
  private async resolveRig(ref: RigReference, bytes: ArrayBuffer | null): Promise<string | null> {
    const current = appController.rig;
    if (current && current.name === ref.name && (await hashOf(current.data)) === ref.sha256) return null;
    if (ref.kind === 'demo') {
      const entry = (await appController.listDemoRigs()).rigs.find((r) => r.id === ref.id);
      if (!entry) throw new Error(`the project uses the demo rig "${ref.id}" (${ref.name}), which this version of the app does not ship`);
      await appController.loadDemoRig(entry);
    } else {
      if (!bytes || (await hashOf(bytes)) !== ref.sha256) {
        throw new Error(`the project uses the rig file ${ref.name} (SHA-256 ${ref.sha256.slice(0, 12)}…): open that rig first, then the project again`);
      }
      await appController.loadRigBytes(bytes, ref.name, ref.sidecar);
    }
    const status = appStore.getState().rig;
    if (status.state !== 'loaded' || appController.rig?.name !== ref.name) {
      throw new Error(`could not open the project's rig ${ref.name}: ${status.state === 'error' ? status.message : status.state}`);
    }
    const sha = await hashOf(appController.rig.data);
    return sha === ref.sha256 ? null : `the rig ${ref.name} differs from the one the project was saved with (SHA-256 ${sha.slice(0, 12)}…, not ${ref.sha256.slice(0, 12)}…): check the bindings`;
  }

  /** Puts a (valid) project into the stores: rig, then performance, then map, settings, results, keys. */
  async restore(doc: ProjectDocument, rigBytes: ArrayBuffer | null, options: { keepHistory?: boolean } = {}): Promise<string[]> {
    this.restoring = true;
    const notes: string[] = [];
    try {
      if (doc.rig) {
        const note = await this.resolveRig(doc.rig, rigBytes);
        if (note) notes.push(note);
      }
      const shown = currentPerformance(performanceStore.getState());
      if (doc.performance && !(shown && samePerformance(shown, doc.performance.performance))) {
        const demos = doc.performance.demo ? (await performanceController.listDemoPerformances().catch(() => ({ performances: [] }))).performances : [];
        // No demo entry while the performance lands: its shipped map must not replace the project's map.
        performanceController.demo = null;
        performanceController.supersedePendingLoads();
        performanceStore.getState().setStatus({ state: 'loaded', performance: doc.performance.performance });
        performanceController.demo = demos.find((d) => d.id === doc.performance!.demo) ?? null;
      }
      if (doc.map) {
        correspondenceStore.getState().resetMap(doc.map);
        correspondenceController.cloud?.setZones(doc.map.points.map((p) => p.zone));
      }
      timelineStore.setState({ solveSettings: { ...doc.solveSettings, zoneWeights: { ...doc.solveSettings.zoneWeights } } });
      if (doc.results) {
        // The project's curves are the solve of its rig, take, map and settings, all restored above.
        timelineStore.getState().setSolved(doc.results.solved, doc.results.residuals, currentSolvedFor(), [], doc.results.rejected ?? null);
        const c = doc.results.corrected;
        if (c) timelineStore.getState().setCorrected({ ...doc.results.solved, values: c.values }, c.mask);
      } else if (timelineStore.getState().solved) {
        // A project without results on the same take: the curves on screen are not the project's.
        timelineStore.setState({ solved: null, untaught: null, curves: null, residuals: null, rejected: null, correctionMask: null });
      }
      correctionsStore.setState({ keys: doc.corrections.keys, settings: doc.corrections.settings, past: [], future: [] });
      // The reference video by name and content: its sync when it is open, else a note (it opens with its sync).
      if (doc.video) {
        const note = applyVideoReference(doc.video);
        if (note) notes.push(note);
      }
      if (!options.keepHistory) clearHistory();
      return notes;
    } finally {
      this.restoring = false;
      this.scheduleAutosave();
    }
  }

  // ---------------------------------------------------------------- autosave

  private scheduleAutosave(): void {
    if (!this.autosaveOn || this.restoring) return;
    this.changedAt = performance.now();
    // The debounce counts from the last change, without a clearTimeout and setTimeout per store change: a key edit
    // changes the stores a dozen times in its task and its reply's, and re-arming the timer each time was up to 79 ms
    // of a loaded main thread in a key's trace (issue 31 item 11). The pending delay re-arms itself when it fires early.
    if (this.delaying) return;
    this.cancelScheduledAutosave();
    this.armAutosave(AUTOSAVE_DELAY_MS);
  }

  /** Then when the page is idle: the write's document and records (tens of ms of a long take's main thread) never
   * run between a key's request and the worker's reply, which would wait behind them (issue 31 item 11).
   * `timer` stays set until the write starts, so leaving the page meanwhile still writes (flush above). */
  private armAutosave(delay: number): void {
    this.delaying = true;
    this.timer = setTimeout(() => {
      const left = AUTOSAVE_DELAY_MS - (performance.now() - this.changedAt);
      if (left > 1) return this.armAutosave(left);
      this.delaying = false;
      const run = () => {
        this.timer = null;
        this.idle = null;
        void this.autosave();
      };
      if (typeof requestIdleCallback === 'undefined') return run();
      this.idle = requestIdleCallback(run, { timeout: AUTOSAVE_IDLE_TIMEOUT_MS });
    }, delay);
  }

  private cancelScheduledAutosave(): void {
    this.delaying = false;
    if (this.timer) clearTimeout(this.timer);
    if (this.idle !== null) cancelIdleCallback(this.idle);
    this.timer = null;
    this.idle = null;
  }

  /** What changed since the last write, as records, and how to note them as written. */
  private changes(doc: ProjectDocument): { records: SessionRecords; commit(): void } {
    const records: SessionRecords = {};
    const rig = appController.rig;
    const sidecar = appController.rigSource?.sidecar ?? null;
    if (rig && (rig.data !== this.written.rigData || sidecar !== this.written.rigSidecar)) {
      records.rig = { reference: doc.rig!, ...(doc.rig!.kind === 'file' ? { bytes: rig.data } : {}) };
    }
    if (doc.performance && doc.performance.performance !== this.written.performance) {
      // The take's own file too, when the take on screen came from one: a reload cannot read the user's disk again,
      // and a bundle saved after it should hold the file as the partner would get it.
      const imported = performanceController.imported;
      const file = imported && imported.performance === doc.performance.performance ? { name: imported.name, bytes: imported.bytes } : null;
      records.performance = { ...doc.performance, ...(file ? { file } : {}) };
    }
    const refs = stateRefs(doc);
    const stateChanged = refs.some((r, i) => r !== this.written.state[i]);
    const solved = doc.results?.solved ?? null;
    if (stateChanged || solved !== this.written.solved) {
      const split = splitState({ map: doc.map, solveSettings: doc.solveSettings, corrections: doc.corrections, results: doc.results, savedAt: new Date().toISOString(), review: reviewNow() });
      records.state = split.state;
      // The solve's curves are written only when there is a new solve, not with every key.
      if (solved !== this.written.solved) records.results = split.results;
    }
    const commit = () => {
      if (records.rig) this.written.rigData = rig!.data;
      this.written.rigSidecar = sidecar;
      if (records.performance) this.written.performance = doc.performance!.performance;
      if (records.state) this.written.state = refs;
      if ('results' in records) this.written.solved = solved;
    };
    return { records, commit };
  }

  /** Writes what changed since the last write; resolves when it is stored. */
  async autosave(): Promise<void> {
    if (!this.autosaveOn || this.restoring) return;
    try {
      const { records, commit } = this.changes(await this.document());
      if (Object.keys(records).length === 0) return;
      let failed: { key: RecordKey; bytes: number }[] = [];
      try {
        await writeSession(this.withoutUnsavedTake(records));
      } catch (error) {
        if (!isQuotaError(error)) throw error;
        // The browser's storage is full: keep what fits, say what does not (issue 31 item 14).
        failed = await this.writeApart(records);
      }
      // Every record counts as written (one that did not fit is tried again when it changes, not on every edit).
      commit();
      for (const key of Object.keys(records) as RecordKey[]) if (!failed.some((f) => f.key === key)) this.unsaved.delete(key);
      for (const f of failed) this.unsaved.set(f.key, f.bytes);
      if (this.unsaved.size === 0) return projectStore.getState().setAutosave({ state: 'saved', at: new Date().toISOString() });
      const unsaved = [...this.unsaved].map(([key, bytes]) => ({ key, bytes }));
      const perf = currentPerformance(performanceStore.getState());
      const text = unsavedMessage(unsaved, await storageEstimate(), { take: perf?.source ?? null, rig: appController.rig?.name ?? null, keys: correctionsStore.getState().keys.length });
      projectStore.getState().setAutosave({ state: 'error', message: text, unsaved: unsaved.map((u) => u.key) });
    } catch (error) {
      projectStore.getState().setAutosave({ state: 'error', message: (error as Error).message });
    }
  }

  /** The records that did not fit the browser's storage, with their sizes (autosave-quota.ts says them). */
  private readonly unsaved = new Map<RecordKey, number>();

  /**
   * While the take on screen is not in the database (it did not fit), the stored state holds no keys or corrected
   * curves and no solve: they belong to that take, and a reload would put them on another.
   */
  private withoutUnsavedTake(records: SessionRecords): SessionRecords {
    const takeUnsaved = this.unsaved.has('performance') && !records.performance;
    if (!takeUnsaved || !records.state) return records;
    return { ...records, state: { ...records.state, corrections: { ...records.state.corrections, keys: [] }, corrected: null }, results: null };
  }

  /**
   * The records one by one when together they did not fit (autosave-db writeRecordsApart: what does not fit is
   * deleted, never left stale). A take that did not fit takes its keys, corrected curves and solve out of the stored
   * state too (withoutUnsavedTake). Nothing in memory is touched.
   */
  private async writeApart(records: SessionRecords): Promise<{ key: RecordKey; bytes: number }[]> {
    const failed = await writeRecordsApart(records);
    if (failed.some((f) => f.key === 'performance')) {
      this.unsaved.set('performance', failed.find((f) => f.key === 'performance')!.bytes);
      const rest = this.withoutUnsavedTake({ state: records.state ?? (await this.storedStateNow()), results: null });
      const again = await writeRecordsApart(rest.state ? { state: rest.state, results: null } : { results: null });
      return [...failed.filter((f) => f.key !== 'state' && f.key !== 'results'), ...again];
    }
    return failed;
  }

  /** The small state record of the project on screen (for rewriting it without the keys of a take not stored). */
  private async storedStateNow(): Promise<SessionRecords['state']> {
    const doc = await this.document();
    return splitState({ map: doc.map, solveSettings: doc.solveSettings, corrections: doc.corrections, results: doc.results, savedAt: new Date().toISOString() }).state;
  }

  /** The same, started synchronously (the page is going away: a later task would never run). */
  private autosaveNow(): void {
    if (!this.autosaveOn || this.restoring) return;
    const doc = this.documentNow();
    if (!doc) return void this.autosave();
    try {
      const { records, commit } = this.changes(doc);
      if (Object.keys(records).length && writeSessionNow(this.withoutUnsavedTake(records))) commit();
    } catch (error) {
      projectStore.getState().setAutosave({ state: 'error', message: (error as Error).message });
    }
  }

  /** Waits for the start-up loads (default rig, performance and its shipped map) to settle. */
  private async settled(): Promise<void> {
    const loaded = () => {
      const rig = appStore.getState().rig.state;
      const perf = performanceStore.getState().status.state;
      return (rig === 'loaded' || rig === 'error') && (perf === 'loaded' || perf === 'error');
    };
    // A demo performance brings its shipped map for the rig (fetched after both load): the session's map replaces
    // it, so it must have landed first — the correspondence editor reports it in its message.
    const shippedMapLanded = () => {
      const shipped = appController.rig && performanceController.demo?.maps?.[appController.rig.name];
      return !shipped || correspondenceStore.getState().message !== null;
    };
    await waitFor(loaded, [appStore, performanceStore], STARTUP_SETTLE_MS);
    await waitFor(shippedMapLanded, [correspondenceStore], STARTUP_SETTLE_MS);
  }

  private async restoreSession(): Promise<void> {
    projectStore.getState().setAutosave({ state: 'restoring' });
    let session: StoredSession | null = null;
    try {
      session = await readSession();
    } catch (error) {
      projectStore.getState().setMessage({ kind: 'error', text: `could not read the last session: ${(error as Error).message}` });
    }
    if (session) await this.settled();
    // An edit made while the start-up loads were running wins over the stored session: never undo the user's work.
    if (session && historyStore.getState().past.length > 0) {
      projectStore.getState().setMessage({ kind: 'info', text: 'kept your new edits; the last session was not restored' });
      session = null;
    }
    if (session) {
      const doc: ProjectDocument = {
        rig: session.rig?.reference ?? null,
        performance: session.performance,
        ...session.state,
      };
      try {
        const notes = await this.restore(doc, session.rig?.bytes ?? null);
        restoreReview(session.state.review);
        const file = session.performance?.file;
        const restored = currentPerformance(performanceStore.getState());
        if (file && restored) performanceController.imported = { name: file.name, bytes: file.bytes, performance: restored };
        const when = new Date(session.state.savedAt).toLocaleTimeString();
        projectStore.getState().setMessage({ kind: notes.length ? 'error' : 'info', text: `restored your last session (saved ${when}): ${describe(doc)}${notes.length ? `; ${notes.join('; ')}` : ''}` });
      } catch (error) {
        projectStore.getState().setMessage({ kind: 'error', text: `could not restore the last session: ${(error as Error).message}` });
      }
      // What the database holds is what was just restored.
      const d = await this.document();
      this.written = {
        rigData: appController.rig?.data ?? null,
        rigSidecar: appController.rigSource?.sidecar ?? null,
        performance: d.performance?.performance ?? null,
        state: stateRefs(d),
        solved: d.results?.solved ?? null,
      };
    }
    this.autosaveOn = true;
    projectStore.getState().setAutosave({ state: 'idle' });
    this.scheduleAutosave();
  }
}

/** Resolves when `done()` holds (checked on every change of the stores), or after `timeoutMs`. */
function waitFor(done: () => boolean, stores: { subscribe(f: () => void): () => void }[], timeoutMs: number): Promise<void> {
  return new Promise((resolve) => {
    if (done()) return resolve();
    const finish = () => {
      clearTimeout(timeout);
      unsubs.forEach((u) => u());
      resolve();
    };
    const timeout = setTimeout(finish, timeoutMs);
    const unsubs = stores.map((s) => s.subscribe(() => done() && finish()));
  });
}

/** What the small 'state' record is made of, by reference: any change means a write. */
function stateRefs(doc: ProjectDocument): unknown[] {
  const { selected, solve } = timelineStore.getState();
  return [doc.map, doc.solveSettings, doc.corrections.keys, doc.corrections.settings, doc.results?.corrected?.values, doc.performance?.demo, selected, solve.state === 'done' ? solve.summary : null];
}

/** The review kept over a reload (autosave-db StoredReview): the curves shown and the last solve's summary. */
function reviewNow(): StoredReview {
  const { selected, solve } = timelineStore.getState();
  return { selected, summary: solve.state === 'done' ? solve.summary : null };
}

/** Puts a stored review back on the restored curves: their selection, and the summary of the solve they came from. */
function restoreReview(review: StoredReview | undefined): void {
  const { curves } = timelineStore.getState();
  if (!review || !curves) return;
  const selected = review.selected.filter((name) => curves.sliderNames.includes(name));
  if (selected.length) timelineStore.setState({ selected, soloRestore: null });
  if (review.summary && review.summary.frames === curves.frameCount) timelineStore.getState().setSolveStatus({ state: 'done', summary: review.summary });
}

/** Same points, frames and samples: restoring it again would only rebuild the point cloud and drop the frame. */
function samePerformance(a: Performance, b: Performance): boolean {
  if (a === b) return true;
  if (a.source !== b.source || a.fps !== b.fps || a.frameCount !== b.frameCount || a.pointNames.join('\u0000') !== b.pointNames.join('\u0000')) return false;
  const x = new Uint8Array(a.positions.buffer, a.positions.byteOffset, a.positions.byteLength);
  const y = new Uint8Array(b.positions.buffer, b.positions.byteOffset, b.positions.byteLength);
  if (x.length !== y.length) return false;
  for (let i = 0; i < x.length; i++) if (x[i] !== y[i]) return false;
  return true;
}

/** What opening another take or rig would take off screen, in words (empty: nothing the user made). */
export function workOnScreen(): string[] {
  const work: string[] = [];
  if (timelineStore.getState().solved) work.push('its solved curves');
  const keys = correctionsStore.getState().keys.length;
  if (keys > 0) work.push(`${keys} correction key${keys === 1 ? '' : 's'}`);
  const { map, history } = correspondenceStore.getState();
  // Bindings count when made by hand (a shipped or loaded map has no edits) and some are left to lose.
  const bound = map ? boundCount(map) : 0;
  if (history.length > 0 && bound > 0) work.push(`${bound} bound point${bound === 1 ? '' : 's'} you edited`);
  return work;
}

function joinWords(words: string[]): string {
  return words.length <= 1 ? words.join('') : `${words.slice(0, -1).join(', ')} and ${words[words.length - 1]}`;
}

/** Whether a take load replaced `shown` with a new take (false: refused, superseded or the same). */
function landedTake(shown: Performance | null): boolean {
  const status = performanceStore.getState().status;
  return status.state === 'loaded' && status.performance !== shown;
}

/** One line about a project: what it holds. */
export function describe(doc: ProjectDocument): string {
  const parts: string[] = [];
  if (doc.rig) parts.push(`rig ${doc.rig.name}`);
  if (doc.performance) parts.push(`${doc.performance.performance.source} (${doc.performance.performance.frameCount} frames)`);
  if (doc.map) parts.push(`${boundCount(doc.map)} of ${doc.map.points.length} points bound`);
  parts.push(`${doc.corrections.keys.length} correction key${doc.corrections.keys.length === 1 ? '' : 's'}`);
  if (doc.results) parts.push(`solved curves (${doc.results.solved.sliderNames.length} sliders)`);
  if (doc.video) parts.push(`reference video ${doc.video.name}`);
  return parts.join(', ');
}

export const projectController = new ProjectController();

// A dropped .glissoir.json opens as a project. Registered when this module loads — before the components' own drop
// handlers (performance files, rigs), which would otherwise take any .json — and only for project files.
onFileDrop((file) => file.name.toLowerCase().endsWith(PROJECT_EXTENSION), (file) => void projectController.openProjectFile(file));
