// Wires the parts of the app together outside React: the solver worker, the viewer and the loaded rig. React
// components call its actions; it writes results into the store. Holding the rig here (not in React state) keeps
// the previous rig on screen when a new one fails to load.
import type * as THREE from 'three';
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { loadGltf } from '../rig/load-gltf';
import { summarizeRig } from '../rig/rig-summary';
import { SolverClient } from '../solver/solver-client';
import { appStore, type RigSummary } from '../store/app-store';
import type { RigViewer } from '../viewer/rig-viewer';

export interface DemoRig {
  id: string;
  name: string;
  file: string;
  credit: string;
}

export class AppController {
  solver: SolverClient | null = null;
  viewer: RigViewer | null = null;
  rig: { name: string; gltf: GLTF; summary: RigSummary } | null = null;

  startSolver(): void {
    if (this.solver) return;
    const store = appStore.getState();
    try {
      this.solver = new SolverClient((message) => appStore.getState().setSolver({ state: 'error', message }));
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
    this.viewer = viewer;
    if (viewer && this.rig) viewer.setRig(this.rig.gltf.scene);
  }

  async listDemoRigs(): Promise<{ rigs: DemoRig[]; default: string }> {
    const response = await fetch('rigs/index.json');
    if (!response.ok) throw new Error(`rigs/index.json: HTTP ${response.status}`);
    return (await response.json()) as { rigs: DemoRig[]; default: string };
  }

  async loadDemoRig(rig: DemoRig): Promise<void> {
    appStore.getState().setRig({ state: 'loading', name: rig.file });
    try {
      const response = await fetch(`rigs/${rig.file}`);
      if (!response.ok) throw new Error(`rigs/${rig.file}: HTTP ${response.status}`);
      await this.loadRigData(await response.arrayBuffer(), rig.file);
    } catch (error) {
      this.reportRigError(error);
    }
  }

  async loadRigFile(file: File): Promise<void> {
    appStore.getState().setRig({ state: 'loading', name: file.name });
    try {
      await this.loadRigData(await file.arrayBuffer(), file.name);
    } catch (error) {
      this.reportRigError(error);
    }
  }

  private async loadRigData(data: ArrayBuffer, name: string): Promise<void> {
    const { gltf, notes } = await loadGltf(data, name);
    const summary = summarizeRig(name, gltf.scene);
    if (summary.meshes === 0) throw new Error(`${name}: the file holds no mesh`);
    const previous = this.rig;
    this.rig = { name, gltf, summary };
    this.viewer?.setRig(gltf.scene);
    if (previous) disposeScene(previous.gltf.scene);
    appStore.getState().setRig({ state: 'loaded', rig: summary, notes });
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
    for (const m of materials) m.dispose();
  });
}

export const appController = new AppController();
