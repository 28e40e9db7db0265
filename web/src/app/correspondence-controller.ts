// The correspondence editor outside React: it follows the loaded rig (app store) and performance (performance
// store), keeps the map in correspondence-store, draws the tracked points and bindings in the viewer, and turns
// canvas clicks into bindings (raycast on the rig → nearest vertex of the hit triangle → VertexRef). Auto-suggest's
// Procrustes runs in the solver worker (request 'fitSimilarity').
import { percentOfFace } from '../timeline/fit-words';
import * as THREE from 'three';
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { MIN_ANCHORS, suggestBindings, type FitSimilarity, type SimilarityFit } from '../correspondence/auto-suggest';
import { addZone, applyLoadedMap, bindMany, bindPoint, boundCount, createMap, renameZone, setPointZone, unbindPoint, type EditableMap } from '../correspondence/map-editor';
import { parseMap, serializeMap } from '../correspondence/map-io';
import { medianNeutral } from '../correspondence/neutral';
import { nextToBind, pickingOrder } from '../correspondence/ordering';
import { findLayout, layoutIndexOf } from '../correspondence/layouts';
import { guessZonesFromPositions } from '../correspondence/positional-zones';
import type { VertexRef } from '../domain/correspondence';
import type { Performance } from '../domain/performance';
import { appStore } from '../store/app-store';
import { correspondenceStore } from '../store/correspondence-store';
import { performanceStore } from '../store/performance-store';
import { slidersStore } from '../store/sliders-store';
import { BindingsOverlay } from '../viewer/bindings-overlay';
import { besidePlacement, POINT_PX, similarityPlacement, TrackedPointCloud } from '../viewer/point-cloud';
import { skinBoxAtFace } from '../viewer/framing';
import type { RigViewer } from '../viewer/rig-viewer';
import { RigVertices } from '../viewer/rig-vertices';
import { appController } from './app-controller';
import { performanceController } from './performance-controller';

const CLICK_SLOP_PX = 5;

export class CorrespondenceController {
  private viewer: RigViewer | null = null;
  private detachViewer: (() => void) | null = null;
  private gltf: GLTF | null = null;
  rigName: string | null = null;
  rig: RigVertices | null = null;
  /** Where clicks bind (RigVertices.faceSkin): eyeballs, teeth and lashes are left out. */
  private skin: THREE.Mesh[] = [];
  private skinBox = new THREE.Box3();
  performance: Performance | null = null;
  neutral: Float64Array | null = null;
  cloud: TrackedPointCloud | null = null;
  private readonly overlay = new BindingsOverlay();
  private label: HTMLDivElement | null = null;
  /** The alignment of the cloud over the rig, from the bound points (for the "over" placement). */
  private alignment: { map: EditableMap; fit: SimilarityFit | null } | null = null;
  /** Time of the first binding click since the map was last reset, and of the map becoming full (ms). */
  readonly timing: { firstClick: number | null; full: number | null } = { firstClick: null, full: null };

  private started = false;

  /** Subscribes to the stores; called once, when the module loads (below). */
  start(): void {
    if (this.started) return;
    this.started = true;
    // A new rig or take, not a status change: a declined replacement puts the old status back (project-controller).
    appStore.subscribe((state, previous) => {
      if (state.rig !== previous.rig && state.rig.state === 'loaded' && appController.rig?.gltf !== this.gltf) this.onRig();
    });
    performanceStore.subscribe((state, previous) => {
      if (state.status !== previous.status && state.status.state === 'loaded' && state.status.performance !== this.performance) this.onPerformance(state.status.performance);
    });
    correspondenceStore.subscribe((state, previous) => {
      if (state.map !== previous.map || state.placement !== previous.placement) this.refreshPlacement();
      if (state.map !== previous.map && state.map && boundCount(state.map) === state.map.points.length && this.timing.firstClick !== null && this.timing.full === null) {
        this.timing.full = performance.now();
      }
      if (state.selected !== previous.selected) {
        this.cloud?.select(this.indexOf(state.selected));
        this.redraw();
      }
      // Bind mode with nothing selected would wait for a selection a new user does not know to make (issue 31 item
      // 9): the first point to bind is selected, so the next click on the rig binds it.
      if (state.bindMode && !previous.bindMode && state.selected === null && state.map) {
        const first = this.nextToPick(null);
        if (first) state.select(first);
        else state.setMessage({ kind: 'info', text: 'every point is bound: select one (list or cloud) to bind it elsewhere' });
      }
    });
  }

  // ---- following the rig, the performance and the viewer ----

  private onRig(): void {
    const rig = appController.rig;
    if (!rig) return;
    this.gltf = rig.gltf;
    this.rigName = rig.name;
    this.gltf.scene.updateMatrixWorld(true);
    this.rig = new RigVertices(rig.gltf);
    this.attach(appController.viewer);
    const face = this.viewer?.faceBox() ?? new THREE.Box3().setFromObject(rig.gltf.scene);
    this.skin = this.rig.faceSkin(face);
    // The skin as posed (skinning applied) over the face's height, so "beside the face" clears the cheeks and ears
    // too, and not a body's arms.
    this.skinBox = skinBoxAtFace(this.skin, face);
    this.rebuild();
  }

  private onPerformance(performance: Performance): void {
    this.performance = performance;
    this.neutral = medianNeutral(performance);
    this.attach(appController.viewer);
    this.rebuild();
  }

  private attach(viewer: RigViewer | null): void {
    if (viewer === this.viewer) return;
    this.detachViewer?.();
    this.detachViewer = null;
    this.viewer = viewer;
    if (!viewer) return;
    viewer.overlay.add(this.overlay.object);
    if (this.cloud) viewer.overlay.add(this.cloud.object);
    const canvas = viewer.renderer.domElement;
    this.label = document.createElement('div');
    this.label.className = 'point-label';
    this.label.dataset.testid = 'point-label';
    this.label.hidden = true;
    canvas.parentElement?.appendChild(this.label);
    let down: { x: number; y: number } | null = null;
    const onDown = (e: PointerEvent) => {
      down = e.button === 0 ? { x: e.clientX, y: e.clientY } : null;
    };
    const onUp = (e: PointerEvent) => {
      if (down && Math.hypot(e.clientX - down.x, e.clientY - down.y) < CLICK_SLOP_PX) this.click(e.clientX, e.clientY, e.altKey);
      down = null;
    };
    const onMove = (e: PointerEvent) => this.hoverAt(e.clientX, e.clientY);
    const onLeave = () => this.hoverAt(NaN, NaN);
    canvas.addEventListener('pointerdown', onDown);
    canvas.addEventListener('pointerup', onUp);
    canvas.addEventListener('pointermove', onMove);
    canvas.addEventListener('pointerleave', onLeave);
    const onKey = (e: KeyboardEvent) => {
      const target = e.target as HTMLElement | null;
      if (target && (target.tagName === 'INPUT' || target.tagName === 'SELECT' || target.tagName === 'TEXTAREA')) return;
      const { selected, bindMode } = correspondenceStore.getState();
      // Esc leaves bind mode first, then deselects; B toggles bind mode.
      if (e.key === 'Escape' && bindMode) correspondenceStore.getState().setBindMode(false);
      else if (e.key === 'Escape' && selected) correspondenceStore.getState().select(null);
      if ((e.key === 'b' || e.key === 'B') && !e.ctrlKey && !e.metaKey && !e.altKey && correspondenceStore.getState().map)
        correspondenceStore.getState().setBindMode(!bindMode);
      if ((e.key === 'Delete' || e.key === 'Backspace') && selected) this.unbind(selected);
    };
    window.addEventListener('keydown', onKey);
    const removeHook = viewer.onBeforeRender(() => this.renderFrame());
    this.detachViewer = () => {
      canvas.removeEventListener('pointerdown', onDown);
      canvas.removeEventListener('pointerup', onUp);
      canvas.removeEventListener('pointermove', onMove);
      canvas.removeEventListener('pointerleave', onLeave);
      window.removeEventListener('keydown', onKey);
      removeHook();
      this.label?.remove();
      this.overlay.object.removeFromParent();
      this.cloud?.object.removeFromParent();
    };
  }

  /** Shows or hides the take's points and bindings (live mode draws its own points in their place). */
  showTakePoints(on: boolean): void {
    this.overlay.object.visible = on;
    if (this.cloud) this.cloud.object.visible = on;
    this.takePointsShown = on;
    this.redraw();
  }
  private takePointsShown = true;
  takePointsVisible(): boolean {
    return this.takePointsShown;
  }

  /** A new rig or performance: a fresh map (a map binds one performance layout to one rig), or the shipped one. */
  private rebuild(): void {
    const store = correspondenceStore.getState();
    this.cloud?.dispose();
    this.cloud = null;
    this.alignment = null;
    this.timing.firstClick = null;
    this.timing.full = null;
    if (!this.performance || !this.neutral) {
      store.resetMap(null);
      return;
    }
    const map = createMap(this.performance, this.rigName ?? undefined, this.neutral);
    this.cloud = new TrackedPointCloud(this.performance, this.neutral, map.points.map((p) => p.zone));
    this.cloud.object.visible = this.takePointsShown;
    this.viewer?.overlay.add(this.cloud.object);
    store.resetMap(map);
    store.setMessage(null);
    this.refreshPlacement();
    void this.loadShippedMap();
  }

  private async loadShippedMap(): Promise<void> {
    const performance = this.performance;
    const fresh = correspondenceStore.getState().map;
    const file = this.rigName ? await performanceController.shippedMapFor(this.rigName, performance?.layout) : null;
    if (!file || this.performance !== performance || correspondenceStore.getState().map !== fresh) return;
    try {
      const response = await fetch(`rigs/${file}`);
      if (!response.ok) throw new Error(`rigs/${file}: HTTP ${response.status}`);
      const text = await response.text();
      if (this.performance !== performance) return; // another performance arrived meanwhile
      // It replaces only the fresh map it was fetched for: a map put there meanwhile (a project or an undo restored
      // with the rig) is the user's.
      if (correspondenceStore.getState().map !== fresh) return;
      this.applyMapText(text, file, false);
    } catch (error) {
      correspondenceStore.getState().setMessage({ kind: 'error', text: (error as Error).message });
    }
  }

  private refreshPlacement(): void {
    const viewer = this.viewer;
    const cloud = this.cloud;
    if (!viewer || !cloud || !this.neutral) return;
    const face = viewer.faceBox();
    if (!face.isEmpty() && !this.skinBox.isEmpty()) face.union(new THREE.Box3(new THREE.Vector3(this.skinBox.min.x, face.min.y, face.min.z), new THREE.Vector3(this.skinBox.max.x, face.max.y, face.max.z)));
    const { placement, map } = correspondenceStore.getState();
    if (placement === 'over' && map) {
      if (this.alignment?.map !== map) void this.align(map);
      const fit = this.alignment?.fit;
      if (fit) {
        cloud.setPlacement(similarityPlacement(fit));
        this.redraw();
        if (this.framed.get(cloud) !== 'over') viewer.frameFace();
        this.framed.set(cloud, 'over');
        return;
      }
    }
    const matrix = besidePlacement(this.neutral, face);
    cloud.setPlacement(matrix);
    this.redraw();
    const placed = new THREE.Box3();
    const p = new THREE.Vector3();
    for (let i = 0; i < this.neutral.length / 3; i++) {
      if (Number.isFinite(this.neutral[i * 3])) placed.expandByPoint(p.fromArray(this.neutral, i * 3).applyMatrix4(matrix));
    }
    if (this.framed.get(cloud) !== 'beside') viewer.frameFace(placed);
    this.framed.set(cloud, 'beside');
  }

  /** How the camera was last framed for a cloud: reframed only when the placement changes, not on every edit. */
  private readonly framed = new WeakMap<TrackedPointCloud, 'beside' | 'over'>();

  /** Fits the cloud's neutral onto the bound vertices (for drawing it over the face). */
  private async align(map: EditableMap): Promise<void> {
    this.alignment = { map, fit: null };
    if (!this.rig || !this.neutral || boundCount(map) < 3) return;
    const src: number[] = [];
    const dst: number[] = [];
    map.points.forEach((pt, i) => {
      const at = pt.vertex && this.rig!.worldPosition(pt.vertex);
      if (!at || !Number.isFinite(this.neutral![i * 3])) return;
      src.push(this.neutral![i * 3], this.neutral![i * 3 + 1], this.neutral![i * 3 + 2]);
      dst.push(at.x, at.y, at.z);
    });
    const fit = await this.fit(Float64Array.from(src), Float64Array.from(dst)).catch(() => null);
    if (this.alignment?.map !== map) return;
    this.alignment = { map, fit };
    this.refreshPlacement();
  }

  private readonly fit: FitSimilarity = async (src, dst) => {
    const solver = appController.solver;
    if (!solver) throw new Error('the solver is not running');
    return solver.request('fitSimilarity', { src, dst, allowScale: true });
  };

  /** What the overlays were last drawn from; the viewer draws a frame only when one of these changed. */
  private drawnFrom: unknown[] = [];

  /** Redraws the overlays at the next animation frame (after a change made outside the hook). */
  private redraw(): void {
    this.drawnFrom = [];
    this.viewer?.requestRender();
  }

  /** The viewer's before-render hook: brings the points and bindings up to date; true when they changed. */
  private renderFrame(): boolean {
    const { map, selected, hovered, allLinks } = correspondenceStore.getState();
    const frame = performanceStore.getState().frame;
    // The bindings are drawn at the posed vertices, so the slider values are part of what they depend on.
    // The values by content: new values equal to the pose drawn (a key set from it) change no binding (issue 31 item 11).
    const values = slidersStore.getState().values;
    const drawnValues = this.drawnFrom[7] as Float64Array | undefined;
    const sameValues = !!drawnValues && drawnValues.length === values.length && values.every((v, j) => v === drawnValues[j]);
    const inputs = [map, selected, hovered, allLinks, frame, this.cloud, this.rig, sameValues ? drawnValues : values];
    if (inputs.length === this.drawnFrom.length && inputs.every((v, i) => v === this.drawnFrom[i])) return false;
    this.drawnFrom = inputs;
    this.cloud?.setFrame(frame);
    if (map && this.rig) {
      // The driver's hook has just posed the bones; their world matrices are otherwise refreshed only by the render
      // that follows, and the skinned vertices read here would lag one pose behind.
      appController.driver?.update(); // idempotent: makes sure the pose is written first, whatever the hooks' order
      this.gltf?.scene.updateMatrixWorld();
      this.overlay.update(map.points, this.rig, this.cloud, { selected: this.indexOf(selected), hovered: this.indexOf(hovered), allLinks });
    }
    return true;
  }

  private indexOf(name: string | null): number {
    const map = correspondenceStore.getState().map;
    return name && map ? map.points.findIndex((p) => p.name === name) : -1;
  }

  // ---- pointer ----

  private pointAt(clientX: number, clientY: number): number {
    if (!this.viewer || !this.cloud || Number.isNaN(clientX)) return -1;
    // Hidden points (P) are not under the pointer: no hover, no label, no pick (issue 31 item 12: labels showed).
    if (!this.viewer.overlay.visible || !this.takePointsShown) return -1;
    // The marker's radius (plus a little), from pixels to world units at the cloud's distance, to performance units.
    const camera = this.viewer.camera;
    const distance = camera.position.distanceTo(this.cloud.worldPosition(0));
    const worldPerPixel = (2 * distance * Math.tan(THREE.MathUtils.degToRad(camera.fov) / 2)) / Math.max(1, this.viewer.renderer.domElement.clientHeight);
    const threshold = ((POINT_PX / 2 + 2) * worldPerPixel) / this.cloud.placementScale;
    const hits = this.viewer.raycast(clientX, clientY, [this.cloud.points], threshold);
    // The point nearest the pointer, not the nearest to the camera.
    const best = hits.reduce<THREE.Intersection | null>((b, h) => (!b || (h.distanceToRay ?? 0) < (b.distanceToRay ?? 0) ? h : b), null);
    return best?.index ?? -1;
  }

  private hoverAt(clientX: number, clientY: number): void {
    const index = this.pointAt(clientX, clientY);
    const map = correspondenceStore.getState().map;
    const name = index >= 0 && map ? map.points[index].name : null;
    if (correspondenceStore.getState().hovered !== name) correspondenceStore.getState().hover(name);
    if (!this.label || !this.viewer) return;
    this.label.hidden = !name;
    if (name && map) {
      const rect = this.viewer.renderer.domElement.getBoundingClientRect();
      const zone = map.zones.find((z) => z.id === map.points[index].zone)?.label ?? map.points[index].zone;
      this.label.textContent = `${name} · ${zone}${map.points[index].vertex ? '' : ' · unbound'}`;
      this.label.style.left = `${clientX - rect.left + 12}px`;
      this.label.style.top = `${clientY - rect.top - 8}px`;
    }
  }

  /**
   * A click: on a tracked point selects it; on the rig, in bind mode (or with Alt), binds the selected point to the
   * nearest vertex. Out of bind mode a click on the rig changes nothing: it is the start of an orbit.
   */
  click(clientX: number, clientY: number, alt = false): void {
    const store = correspondenceStore.getState();
    const index = this.pointAt(clientX, clientY);
    if (index >= 0 && store.map) {
      store.select(store.map.points[index].name);
      return;
    }
    if (!this.viewer || !this.rig || !store.map || !store.selected) return;
    if (!store.bindMode && !alt) return;
    const hit = this.viewer.raycast(clientX, clientY, this.skin)[0];
    const vertex = hit && this.rig.pickedVertex(hit);
    if (!vertex) return;
    this.timing.firstClick ??= performance.now();
    this.bind(store.selected, vertex);
  }

  // ---- edits (also called by the UI) ----

  bind(name: string, vertex: VertexRef): void {
    const store = correspondenceStore.getState();
    if (!store.map) return;
    const was = store.map.points.find((p) => p.name === name)?.vertex;
    store.editMap(`${was ? 'rebind' : 'bind'} ${name}`, bindPoint(store.map, name, vertex));
    store.setSuggestion(null);
    store.setMessage({ kind: 'info', text: `${name} → ${vertex.mesh}/${vertex.primitive}/${vertex.vertex}` });
    // In bind mode the next point in picking order is selected, ready for the next click; bind mode ends with the map.
    const next = this.nextToPick(name);
    store.select(store.bindMode ? next : name);
    if (!next) store.setBindMode(false);
  }

  unbind(name: string): void {
    const store = correspondenceStore.getState();
    if (store.map) store.editMap(`unbind ${name}`, unbindPoint(store.map, name));
  }

  /**
   * The point to bind after `name` (null: nothing selected): the next unbound anchor after an anchor, else the
   * thesis' order (ordering.ts nextToBind): the next unbound point after `name` in its zone, else in the next zones.
   */
  nextToPick(name: string | null): string | null {
    const map = correspondenceStore.getState().map;
    if (!map) return null;
    const bound = new Set(map.points.flatMap((p) => (p.vertex ? [p.name] : [])));
    const anchors = this.anchorsToBindFirst(map).map((a) => a.name);
    return nextToBind(this.pickingSequence(map), anchors, (n) => bound.has(n), name);
  }

  /** Every point name, zone by zone (zones in map order), each zone in picking order. */
  pickingSequence(map: EditableMap): string[] {
    const neutral = this.neutral;
    return map.zones.flatMap((zone) => {
      const members = map.points.flatMap((p, i) => (p.zone === zone.id ? [{ point: i, x: neutral ? neutral[i * 3] : NaN, y: neutral ? neutral[i * 3 + 1] : NaN }] : []));
      return pickingOrder(members, zone.closed).map((i) => map.points[i].name);
    });
  }

  async autoSuggest(): Promise<void> {
    const store = correspondenceStore.getState();
    const map = store.map;
    if (!map || !this.rig || !this.neutral) return;
    const rig = this.rig;
    // Candidates: the primitives the anchors are bound to (the face skin), so no point lands on an eye or a tooth.
    const primitives = map.points.flatMap((p) => (p.vertex ? [{ mesh: p.vertex.mesh, primitive: p.vertex.primitive }] : []));
    try {
      const suggestion = await suggestBindings(map, this.neutral, rig.candidates(primitives), (ref) => rig.worldPosition(ref)?.toArray() ?? null, this.fit);
      store.setSuggestion(suggestion);
      store.setMessage({ kind: 'info', text: `auto-suggest: ${suggestion.bindings.length} points proposed from ${suggestion.anchors.length} anchors, which land on their vertices to within ${this.faceShare(suggestion.anchorRms)} once the take is lined up with the rig`, detail: `anchor fit RMS ${suggestion.anchorRms.toPrecision(3)} rig units (Procrustes from the anchors)` });
    } catch (error) {
      store.setMessage({ kind: 'error', text: (error as Error).message });
    }
  }

  /** A distance in rig units as a share of the face's width on screen (the words the solve panel uses), or in rig units. */
  private faceShare(distance: number): string {
    const box = appController.viewer?.faceBox();
    const width = box && !box.isEmpty() ? box.max.x - box.min.x : 0;
    return width > 0 ? `${percentOfFace(distance, width)} of the face width` : `${distance.toPrecision(2)} rig units`;
  }

  acceptSuggestion(): void {
    const store = correspondenceStore.getState();
    if (!store.map || !store.suggestion) return;
    const count = store.suggestion.bindings.length;
    store.editMap(`accept ${count} suggestions`, bindMany(store.map, store.suggestion.bindings));
    store.setSuggestion(null);
    // The suggestions bound the points left: the binding pass is over, so bind mode ends and nothing stays selected;
    // left on, the next click on the face rebound whichever point the picking order had selected, unseen.
    store.setBindMode(false);
    store.select(null);
    store.setMessage({ kind: 'info', text: `${count} suggested points bound; bind mode is off (B turns it back on)` });
  }

  addZone(label: string, closed: boolean): void {
    const store = correspondenceStore.getState();
    if (store.map) store.editMap(`add zone ${label}`, addZone(store.map, label, closed).map);
  }

  renameZone(id: string, label: string): void {
    const store = correspondenceStore.getState();
    if (store.map) store.editMap(`rename zone ${id}`, renameZone(store.map, id, label));
  }

  movePoint(name: string, zone: string): void {
    const store = correspondenceStore.getState();
    if (!store.map) return;
    const map = setPointZone(store.map, name, zone);
    store.editMap(`move ${name} to ${zone}`, map);
    this.cloud?.setZones(map.points.map((p) => p.zone));
    this.redraw();
  }

  /** The map as JSON text, with a file name for saving. */
  mapFile(): { name: string; text: string } | null {
    const map = correspondenceStore.getState().map;
    if (!map) return null;
    const perf = (this.performance?.layout ?? this.performance?.source ?? 'points').replace(/\.[^.]+$/, '');
    const rig = (this.rigName ?? 'rig').replace(/\.[^.]+$/, '');
    return { name: `${perf}-${rig}.map.json`, text: serializeMap({ ...map, rig: this.rigName ?? map.rig }) };
  }

  /** Loads a saved map onto the current performance (by point name) and reports what it could not bind. */
  applyMapText(text: string, fileName: string, asEdit = true): void {
    const store = correspondenceStore.getState();
    if (!store.map) return;
    try {
      const loaded = parseMap(text, fileName);
      const applied = applyLoadedMap(store.map, loaded);
      if (asEdit) store.editMap(`load ${fileName}`, applied.map);
      else store.resetMap(applied.map);
      this.cloud?.setZones(applied.map.points.map((p) => p.zone));
      this.redraw();
      const notes = [
        loaded.rig && this.rigName && loaded.rig !== this.rigName ? `made for ${loaded.rig}, not ${this.rigName}` : '',
        applied.unbound.length ? `${applied.unbound.length} points left unbound` : '',
        applied.unknown.length ? `${applied.unknown.length} names not in this performance (${applied.unknown.slice(0, 3).join(', ')}…)` : '',
      ].filter(Boolean);
      const bad = this.rig ? applied.map.points.filter((p) => p.vertex && !this.rig!.worldPosition(p.vertex)) : [];
      if (bad.length) notes.push(`${bad.length} vertices not in this rig (e.g. ${bad[0].name} → ${bad[0].vertex!.mesh}/${bad[0].vertex!.primitive}/${bad[0].vertex!.vertex})`);
      store.setMessage({ kind: notes.length ? 'error' : 'info', text: `${fileName}: ${boundCount(applied.map)} of ${applied.map.points.length} points bound${notes.length ? `; ${notes.join('; ')}` : ''}` });
    } catch (error) {
      store.setMessage({ kind: 'error', text: (error as Error).message });
    }
  }

  /**
   * The points to bind first so auto-suggest can run: the known layout's anchors (eye corners, nose tip, mouth
   * corners), or for a set of no known layout the ones its geometry suggests (positional-zones.ts).
   */
  anchorsToBindFirst(map: EditableMap): { name: string; label: string }[] {
    const layout = findLayout(map.points.map((p) => p.name), map.layout);
    if (layout) {
      return layout.anchors.flatMap((a) => {
        const name = map.points.find((p) => layoutIndexOf(p.name) === a.index)?.name;
        return name ? [{ name, label: a.label }] : [];
      });
    }
    if (!this.neutral || !this.performance || this.performance.pointNames.length !== map.points.length) return [];
    const names = this.performance.pointNames;
    return guessZonesFromPositions(this.neutral, names.length).anchors.map((a) => ({ name: names[a.index], label: a.label }));
  }

  get minAnchors(): number {
    return MIN_ANCHORS;
  }

  /** Canvas-relative pixel where a click binds exactly `ref` (for tests): a spot just inside a triangle at the vertex. */
  clickPointFor(ref: VertexRef): { x: number; y: number } | null {
    const viewer = this.viewer;
    const mesh = this.rig?.meshOf(ref);
    if (!viewer || !mesh || !this.rig) return null;
    const index = mesh.geometry.index;
    const rect = viewer.renderer.domElement.getBoundingClientRect();
    const v = this.rig.worldPosition(ref)!;
    const corner = new THREE.Vector3();
    const triangles = index ? index.count / 3 : mesh.geometry.getAttribute('position').count / 3;
    for (let t = 0; t < triangles; t++) {
      const ids = [0, 1, 2].map((c) => (index ? index.getX(t * 3 + c) : t * 3 + c));
      if (!ids.includes(ref.vertex)) continue;
      const centroid = new THREE.Vector3();
      for (const id of ids) centroid.add(mesh.getVertexPosition(id, corner).applyMatrix4(mesh.matrixWorld));
      centroid.divideScalar(3);
      for (const toward of [0.15, 0.3, 0.45]) {
        const screen = viewer.projectToCanvas(v.clone().lerp(centroid, toward));
        const picks = (dx: number, dy: number) => {
          const hit = viewer.raycast(screen.x + rect.left + dx, screen.y + rect.top + dy, this.skin)[0];
          const picked = hit && this.rig!.pickedVertex(hit);
          return !!picked && picked.mesh === ref.mesh && picked.primitive === ref.primitive && picked.vertex === ref.vertex;
        };
        if (picks(0, 0)) return screen;
      }
    }
    return null;
  }

  /** Current canvas position of a tracked point (for tests). */
  pointCanvasPosition(name: string): { x: number; y: number } | null {
    const i = this.indexOf(name);
    if (i < 0 || !this.cloud || !this.viewer) return null;
    return this.viewer.projectToCanvas(this.cloud.worldPosition(i));
  }

  /** Restarts the binding clock (tests time a full map from the first click). */
  resetTiming(): void {
    this.timing.firstClick = null;
    this.timing.full = null;
  }

  /** An empty map for the current performance and rig (start over). */
  clearMap(): void {
    if (!this.performance) return;
    const store = correspondenceStore.getState();
    store.editMap('clear map', createMap(this.performance, this.rigName ?? undefined, this.neutral));
    store.setSuggestion(null);
    store.setMessage({ kind: 'info', text: 'map cleared (Undo brings it back)' });
    this.resetTiming();
  }
}

export const correspondenceController = new CorrespondenceController();
correspondenceController.start();
