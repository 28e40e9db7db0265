// Wires the parts of the app together outside React: the solver worker, the viewer and the loaded rig. React
// components call its actions; it writes results into the store. Holding the rig here (not in React state) keeps
// the previous rig on screen when a new one fails to load.
import type * as THREE from 'three';
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { appKtx2Loader } from '../rig/ktx2-textures';
import { loadRig, sidecarNameFor, type SidecarText } from '../rig/load-rig';
import type { LoadGltfOptions } from '../rig/load-gltf';
import type { Rig } from '../rig/rig-model';
import { summarizeRig } from '../rig/rig-summary';
import { SceneDriver } from '../rig/scene-driver';
import { slidersStore } from '../store/sliders-store';
import { SolverClient } from '../solver/solver-client';
import { appStore, type RigStatus, type RigSummary } from '../store/app-store';
import { focusKind, homeResetsView, setPointerOverView } from './key-focus';
import type { RigViewer } from '../viewer/rig-viewer';
import { playbackClock, timelineStore } from '../store/timeline-store';
import { headMotionNode, headMotionOverrides } from './head-motion';
import { headLocalRotation } from '../export/head-node';

/** Asked once a new rig or take has parsed, before it replaces the one on screen: false keeps what is open. */
export type Approve = () => Promise<boolean>;

export interface DemoRig {
  id: string;
  name: string;
  file: string;
  credit: string;
  /** Optional sidecar NAME.rig.json in rigs/ that declares or adjusts the sliders (docs/rigs.md). */
  sidecar?: string;
}

export class AppController {
  solver: SolverClient | null = null;
  viewer: RigViewer | null = null;
  rig: { name: string; gltf: GLTF; summary: RigSummary; model: Rig; data: ArrayBuffer } | null = null;
  /** Poses the displayed scene from the sliders store before each frame. */
  driver: SceneDriver | null = null;
  private removeDriverHook: (() => void) | null = null;
  /** Where the loaded rig came from (a demo entry or a user's file, and its sidecar), for projects and autosave. */
  rigSource: { demo: DemoRig | null; sidecar?: SidecarText } | null = null;
  /** The status the rig on screen landed with: a refusal since is forgotten by putting it back (clearRigRefusal). */
  private loadedStatus: RigStatus | null = null;

  /** Set by the solver supervisor (solver-supervisor.ts): a crashed worker is restarted instead of left in error. */
  onSolverFatal: ((message: string, client: SolverClient) => void) | null = null;

  startSolver(): void {
    if (this.solver) return;
    const store = appStore.getState();
    try {
      const worker = new Worker(new URL('../solver/solver.worker.ts', import.meta.url), { type: 'module' });
      const client: SolverClient = new SolverClient(
        (message) => (this.onSolverFatal ? this.onSolverFatal(message, client) : appStore.getState().setSolver({ state: 'error', message })),
        worker,
      );
      this.solver = client;
    } catch (error) {
      store.setSolver({ state: 'error', message: `could not start the solver worker: ${String(error)}` });
      return;
    }
    this.solver
      .request('hello', {})
      .then((info) => appStore.getState().setSolver({ state: 'ready', info }))
      .catch((error: Error) => appStore.getState().setSolver({ state: 'error', message: error.message }));
  }

  attachViewer(viewer: RigViewer | null): void {
    this.removeDriverHook?.();
    this.removeDriverHook = null;
    this.viewer = viewer;
    if (viewer && this.rig) viewer.setRig(this.rig.gltf.scene);
    if (!viewer) return;
    const removeHook = viewer.onBeforeRender(() => {
      this.followHead();
      return this.driver?.update();
    });
    // F frames the face and the tracked points beside it from where the user looks, Home over the view resets it to
    // the front, P shows or hides the points over the rig, whatever control has the focus.
    setPointerOverView(() => viewer.pointerOver);
    const onKey = (event: KeyboardEvent) => {
      if (event.ctrlKey || event.metaKey || event.altKey || focusKind(event.target) === 'text') return;
      const key = event.key.toLowerCase();
      if (key === 'f') viewer.reframe();
      else if (event.key === 'Home' && homeResetsView()) viewer.resetView();
      else if (key === 'p') appStore.getState().setShowViewerPoints(!appStore.getState().showViewerPoints);
      else return;
      event.preventDefault();
    };
    const showPoints = (show: boolean) => {
      viewer.overlay.visible = show;
      viewer.requestRender();
    };
    showPoints(appStore.getState().showViewerPoints);
    const unsubscribe = appStore.subscribe((s, before) => s.showViewerPoints !== before.showViewerPoints && showPoints(s.showViewerPoints));
    window.addEventListener('keydown', onKey);
    this.removeDriverHook = () => {
      removeHook();
      unsubscribe();
      setPointerOverView(null);
      window.removeEventListener('keydown', onKey);
    };
  }

  /**
   * What the head override was last set from: the head rotation's four numbers at the frame (null: none), the toggle
   * and the driver, or live mode's rotation. Compared by value, not by the curves object: a key's re-blend brings new
   * curves with the same head rotation, and posing the rig again for it drew a frame (tens of ms in software WebGL)
   * between the key and its redrawn curves (issue 31 item 11).
   */
  private headShown: { driver: SceneDriver; on: boolean; rotation: number[] | null; live?: Float64Array } | null = null;

  /** Live mode's head rotation (x, y, z, w; live-controller.ts): shown in place of the curves' while set. */
  private liveHead: Float64Array | null = null;

  setLiveHead(head: Float64Array | null): void {
    this.liveHead = head;
    this.headShown = null;
    this.viewer?.requestRender();
  }

  /** The solved head rotation at the timeline's frame on the head node, or none (head-motion.ts), before each draw. */
  private followHead(): void {
    const driver = this.driver;
    if (!driver || !this.rig) return;
    if (this.liveHead) {
      if (this.headShown?.driver === driver && this.headShown.live === this.liveHead) return;
      this.headShown = { driver, on: true, rotation: null, live: this.liveHead };
      const node = appStore.getState().showHeadMotion ? headMotionNode(this.rig.model) : null;
      driver.setOverrides(node ? { [`#${this.rig.model.nodes[node.node].gltfIndex}`]: { rotation: headLocalRotation(this.rig.model, node.node, this.liveHead, 0) } } : null);
      return;
    }
    const curves = timelineStore.getState().curves;
    const on = appStore.getState().showHeadMotion;
    const frame = Math.floor(playbackClock.frame);
    const head = on && curves?.head && frame >= 0 && frame < curves.head.length / 4 ? Array.from(curves.head.subarray(4 * frame, 4 * frame + 4)) : null;
    const was = this.headShown;
    if (was && !was.live && was.driver === driver && was.on === on && (was.rotation === head || (was.rotation && head && was.rotation.every((v, i) => v === head[i])))) return;
    this.headShown = { driver, on, rotation: head };
    driver.setOverrides(on ? headMotionOverrides(this.rig.model, curves, frame) : null);
  }

  async listDemoRigs(): Promise<{ rigs: DemoRig[]; default: string }> {
    const response = await fetch('rigs/index.json');
    if (!response.ok) throw new Error(`rigs/index.json: HTTP ${response.status}`);
    return (await response.json()) as { rigs: DemoRig[]; default: string };
  }

  /**
   * approve (every load the user starts): asked once the rig has parsed, before it replaces the one on screen; when
   * it answers false nothing changes (project-controller.ts asks the user over work a new rig would take away).
   */
  async loadDemoRig(rig: DemoRig, approve?: Approve): Promise<void> {
    const before = appStore.getState().rig;
    appStore.getState().setRig({ state: 'loading', name: rig.file });
    try {
      const response = await fetch(`rigs/${rig.file}`);
      if (!response.ok) throw new Error(`rigs/${rig.file}: HTTP ${response.status}`);
      let sidecar: SidecarText | undefined;
      if (rig.sidecar) {
        const side = await fetch(`rigs/${rig.sidecar}`);
        if (!side.ok) throw new Error(`rigs/${rig.sidecar}: HTTP ${side.status}`);
        sidecar = { name: rig.sidecar, text: await side.text() };
      }
      await this.loadRigData(await response.arrayBuffer(), rig.file, sidecar, rig, approve && { approve, before });
    } catch (error) {
      this.reportRigError(error);
    }
  }

  async loadRigFile(file: File, approve?: Approve): Promise<void> {
    const before = appStore.getState().rig;
    appStore.getState().setRig({ state: 'loading', name: file.name });
    try {
      await this.loadRigData(await file.arrayBuffer(), file.name, undefined, null, approve && { approve, before });
    } catch (error) {
      this.reportRigError(error);
    }
  }

  /**
   * Opens dropped or picked files: one .glb/.gltf with an optional NAME.rig.json; a .rig.json alone re-reads the
   * loaded rig with it.
   */
  async loadRigFiles(files: File[], approve?: Approve): Promise<void> {
    const rigFile = files.find((f) => /\.(glb|gltf)$/i.test(f.name));
    const sidecarFile = files.find((f) => /\.rig\.json$/i.test(f.name));
    const before = appStore.getState().rig;
    appStore.getState().setRig({ state: 'loading', name: rigFile?.name ?? sidecarFile?.name ?? 'file' });
    const asking = approve && { approve, before };
    try {
      const sidecar = sidecarFile ? { name: sidecarFile.name, text: await sidecarFile.text() } : undefined;
      if (rigFile) {
        await this.loadRigData(await rigFile.arrayBuffer(), rigFile.name, sidecar, null, asking);
      } else if (sidecar && this.rig) {
        await this.loadRigData(this.rig.data, this.rig.name, sidecar, null, asking);
      } else {
        const names = files.map((f) => f.name).join(', ') || 'nothing';
        throw new Error(`${names}: not a rig — open a .glb or .gltf file (and optionally its ${sidecarNameFor('NAME.glb')})`);
      }
    } catch (error) {
      this.reportRigError(error);
    }
  }

  /** Opens a rig from bytes kept elsewhere (a restored session); errors go to the rig status like any other. */
  async loadRigBytes(data: ArrayBuffer, name: string, sidecar?: SidecarText): Promise<void> {
    appStore.getState().setRig({ state: 'loading', name });
    try {
      await this.loadRigData(data, name, sidecar);
    } catch (error) {
      this.reportRigError(error);
    }
  }

  /** Counts the loads started: a load that finishes after a later one started is dropped (see loadRigData). */
  private loadSerial = 0;

  private async loadRigData(data: ArrayBuffer, name: string, sidecar?: SidecarText, demo: DemoRig | null = null, asking?: { approve: Approve; before: RigStatus }): Promise<void> {
    // The start-up demo rig can still be parsing (its texture transcoding) when the user picks another rig, which may
    // parse sooner: the rig asked for last is the one that stays, whichever finishes first.
    const serial = ++this.loadSerial;
    let loaded: Awaited<ReturnType<typeof loadRig>>;
    try {
      loaded = await loadRig(data, name, sidecar, this.textureDecoders());
    } catch (error) {
      if (serial !== this.loadSerial) return;
      throw error;
    }
    const { rig: model, gltf, notes } = loaded;
    if (serial !== this.loadSerial) {
      disposeScene(gltf.scene);
      return;
    }
    if (asking && !(await asking.approve())) {
      // Declined: the rig on screen stays, its status object too (so nothing that follows the rig rebuilds).
      disposeScene(gltf.scene);
      appStore.setState({ rig: asking.before });
      return;
    }
    this.rigSource = { demo, sidecar };
    const summary = summarizeRig(name, gltf.scene);
    const previous = this.rig;
    this.rig = { name, gltf, summary, model, data };
    slidersStore.getState().setRig(
      name,
      model.sliders.map((s) => ({ name: s.name, zone: s.zone, min: s.states[0], max: s.states[s.states.length - 1], rest: s.rest, states: s.states, hidden: s.hidden })),
    );
    this.driver = new SceneDriver(model, () => slidersStore.getState().values);
    this.driver.update();
    this.viewer?.setRig(gltf.scene);
    if (previous) disposeScene(previous.gltf.scene);
    this.loadedStatus = { state: 'loaded', rig: summary, notes };
    appStore.getState().setRig(this.loadedStatus);
  }

  /**
   * Another file opened since a rig file was refused (issue 31 item 3): the refusal is old news, the rig on screen
   * is the one loaded before, so its status comes back (the Rig panel's red line and the notice go).
   */
  clearRigRefusal(): void {
    const status = appStore.getState().rig;
    if (status.state === 'error' && this.rig && this.loadedStatus?.state === 'loaded' && this.loadedStatus.rig === this.rig.summary) appStore.setState({ rig: this.loadedStatus });
  }

  /** The loaders a rig's textures need here: KTX2 transcoded for the viewer's GPU (plain RGBA before it exists). */
  textureDecoders(): LoadGltfOptions {
    return { ktx2Loader: appKtx2Loader(this.viewer?.renderer) };
  }

  private reportRigError(error: unknown): void {
    const message = error instanceof Error ? error.message : String(error);
    appStore.getState().setRig({ state: 'error', message, previous: this.rig?.summary ?? null });
  }
}

function disposeScene(root: THREE.Object3D): void {
  root.traverse((o) => {
    const mesh = o as THREE.Mesh;
    if (!mesh.isMesh) return;
    mesh.geometry.dispose();
    const materials = Array.isArray(mesh.material) ? mesh.material : [mesh.material];
    for (const m of materials) {
      for (const value of Object.values(m)) if ((value as THREE.Texture | null)?.isTexture) (value as THREE.Texture).dispose();
      m.dispose();
    }
  });
}

export const appController = new AppController();
