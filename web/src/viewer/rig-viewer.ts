// The 3D viewer, free of React: a three.js renderer, camera, lights and orbit controls around one rig scene.
// It owns GPU resources, so it has dispose(). Per-frame values are written into the scene in the render loop.
//
// It renders on demand: every animation frame runs the before-render hooks and the orbit controls' damping, but
// draws only when one of them changed the scene or something asked for a frame (requestRender). An idle viewer
// then leaves the main thread free — where WebGL runs in software a single frame can take hundreds of
// milliseconds, and a continuous loop would hold every worker reply (a correction's re-blend) behind it.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { faceBounds } from './framing';

export class WebGLUnavailableError extends Error {}

export interface ScreenRect {
  x: number;
  y: number;
  width: number;
  height: number;
}

export class RigViewer {
  readonly renderer: THREE.WebGLRenderer;
  readonly scene = new THREE.Scene();
  readonly camera = new THREE.PerspectiveCamera(30, 1, 0.01, 1000);
  private readonly controls: OrbitControls;
  private readonly resizeObserver: ResizeObserver;
  private rig: THREE.Object3D | null = null;
  private face = new THREE.Box3();
  private readonly beforeRender = new Set<() => boolean | void>();
  private readonly afterRender = new Set<(drawnAt: number) => void>();
  private renderRequested = true;
  /** Frames actually drawn since the viewer was made (idle animation frames that draw nothing are not counted). */
  renderedFrames = 0;
  /** Scene-space group for overlays drawn over the rig (tracked points, bindings); never replaced by setRig. */
  readonly overlay = new THREE.Group();
  private readonly raycaster = new THREE.Raycaster();
  onContextLost: (() => void) | null = null;
  static readonly BACKGROUND = new THREE.Color(0x20242b);

  constructor(private readonly container: HTMLElement) {
    try {
      this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    } catch (error) {
      throw new WebGLUnavailableError(`WebGL is not available in this browser: ${(error as Error).message}`);
    }
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.renderer.outputColorSpace = THREE.SRGBColorSpace;
    this.scene.background = RigViewer.BACKGROUND;
    container.appendChild(this.renderer.domElement);
    this.renderer.domElement.dataset.testid = 'viewer-canvas';
    this.renderer.domElement.addEventListener('webglcontextlost', (event) => {
      event.preventDefault();
      this.onContextLost?.();
    });

    // Studio lighting: a soft sky/ground fill plus a warm key and a cool rim, so the face reads in 3D.
    this.scene.add(new THREE.HemisphereLight(0xf2f4ff, 0x40372f, 1.4));
    const key = new THREE.DirectionalLight(0xfff1e0, 2.2);
    key.position.set(1.5, 2, 3);
    const rim = new THREE.DirectionalLight(0xcfe0ff, 1.0);
    rim.position.set(-2, 1, -2);
    this.scene.add(key, rim, this.camera);
    this.overlay.name = 'overlay';
    this.scene.add(this.overlay);

    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = true;
    // The wheel zooms toward what is under the pointer, as Maya and Blender do (issue 31 item 10: it zoomed to the
    // view's centre, so a mouth corner zoomed at slid out of the view).
    this.controls.zoomToCursor = true;
    this.controls.addEventListener('change', () => this.requestRender());
    this.controls.addEventListener('start', () => (this.userMoved = true));
    // Which view the pointer is over decides what Home means (the reset of this view, or the take's first frame),
    // as in Blender, where a key acts on the region under the pointer.
    const canvas = this.renderer.domElement;
    canvas.addEventListener('pointerenter', () => (this.pointerOver = true));
    canvas.addEventListener('pointerleave', () => (this.pointerOver = false));
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
    this.resize();
    this.renderer.setAnimationLoop(() => this.tick());
  }

  /** Replaces the displayed rig and frames the camera on its face. The caller keeps ownership of the old one. */
  setRig(rig: THREE.Object3D): void {
    if (this.rig) this.scene.remove(this.rig);
    this.rig = rig;
    this.scene.add(rig);
    this.face = faceBounds(rig);
    this.frameFace();
    this.requestRender();
  }

  /**
   * Frames the face, and also `extra` when given (e.g. the tracked points shown beside the rig): the box fills the
   * view's width or height, whichever it meets first, with a small margin. Remembered for reframe() (F) and for a
   * resize before the user moved the camera.
   */
  frameFace(extra?: THREE.Box3): void {
    this.framedExtra = extra?.clone() ?? null;
    this.userMoved = false;
    this.applyFrame();
  }

  /**
   * Frames what was framed last (the face, and the points beside it) from the direction the user is looking: the view
   * key F, as Maya's "frame", which fits the distance and the centre and keeps the orbit.
   */
  reframe(): void {
    this.stopOrbit();
    this.userMoved = false;
    this.applyFrame(this.camera.position.clone().sub(this.controls.target));
  }

  /** Back to the default view, the face and its points from the front: Home over the view. */
  resetView(): void {
    this.stopOrbit();
    this.frameFace(this.framedExtra ?? undefined);
  }

  /**
   * Ends an orbit's glide (the damping's remaining turn and pan) where it was heading, so that a framing is the last
   * move: the view then stays as framed instead of drifting on by what the drag left.
   */
  private stopOrbit(): void {
    this.controls.enableDamping = false;
    this.controls.update();
    this.controls.enableDamping = true;
  }

  /** The point the camera orbits about (the framed box's centre after a framing). */
  get orbitTarget(): THREE.Vector3 {
    return this.controls.target;
  }

  /** The pointer is over the 3D view (Home then resets the view rather than going to the first frame). */
  pointerOver = false;

  private framedExtra: THREE.Box3 | null = null;
  /** The user orbited, zoomed or panned since the last framing: a resize keeps their view. */
  private userMoved = false;

  /**
   * Fits the framed box in the view, looking along -`direction` (default: from the front, down -z). The points beside
   * the face count only while they are shown (P): F with the points hidden frames the face alone (issue 31 item 10).
   */
  private applyFrame(direction?: THREE.Vector3): void {
    if (this.face.isEmpty()) return;
    const box = this.framedExtra && this.overlay.visible ? this.face.clone().union(this.framedExtra) : this.face;
    const center = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3());
    const tanV = Math.tan(THREE.MathUtils.degToRad(this.camera.fov) / 2);
    const tanH = tanV * this.camera.aspect;
    // The camera's axes looking along -back (up kept, as the orbit keeps it).
    const back = direction && direction.lengthSq() > 0 ? direction.clone().normalize() : new THREE.Vector3(0, 0, 1);
    const right = new THREE.Vector3().crossVectors(this.camera.up, back);
    if (right.lengthSq() < 1e-12) right.set(1, 0, 0);
    right.normalize();
    const up = new THREE.Vector3().crossVectors(back, right);
    // The nearest distance at which every corner of the box is inside the view with an 8% margin: a corner at
    // (x, y) across the view and d toward the camera is seen at depth D - d, so D >= 1.08 |x| / tanH + d (and y).
    let distance = 0;
    const corner = new THREE.Vector3();
    for (let c = 0; c < 8; c++) {
      corner.set(c & 1 ? size.x / 2 : -size.x / 2, c & 2 ? size.y / 2 : -size.y / 2, c & 4 ? size.z / 2 : -size.z / 2);
      const fit = Math.max(Math.abs(corner.dot(right)) / tanH, Math.abs(corner.dot(up)) / tanV) * 1.08 + corner.dot(back);
      distance = Math.max(distance, fit);
    }
    const radius = Math.max(size.x, size.y, size.z) * 0.5;
    this.camera.near = Math.max(distance / 100, 1e-4);
    this.camera.far = (distance + radius) * 100;
    this.camera.position.copy(center).addScaledVector(back, distance);
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(center);
    this.controls.update();
    this.requestRender();
  }

  /** Asks for one frame to be drawn at the next animation frame: call it after changing the scene from outside a hook. */
  requestRender(): void {
    this.renderRequested = true;
  }

  /**
   * Runs a callback at every animation frame, before drawing (to write slider values into the scene). It returns
   * true when it changed the scene, which makes that frame draw. Returns a remover.
   */
  onBeforeRender(callback: () => boolean | void): () => void {
    this.beforeRender.add(callback);
    return () => this.beforeRender.delete(callback);
  }

  /** Runs a callback after each frame drawn, with the time it was drawn (live mode's latency: camera frame → rig
   * drawn). Returns a remover. */
  onAfterRender(callback: (drawnAt: number) => void): () => void {
    this.afterRender.add(callback);
    return () => this.afterRender.delete(callback);
  }

  /** The face box projected to canvas pixels (CSS pixels, origin top-left), for tests and overlays. */
  faceScreenRect(): ScreenRect {
    const canvas = this.renderer.domElement;
    const min = new THREE.Vector2(Infinity, Infinity);
    const max = new THREE.Vector2(-Infinity, -Infinity);
    const corner = new THREE.Vector3();
    for (let i = 0; i < 8; i++) {
      corner.set(i & 1 ? this.face.max.x : this.face.min.x, i & 2 ? this.face.max.y : this.face.min.y, i & 4 ? this.face.max.z : this.face.min.z);
      corner.project(this.camera);
      const x = ((corner.x + 1) / 2) * canvas.clientWidth;
      const y = ((1 - corner.y) / 2) * canvas.clientHeight;
      min.min(new THREE.Vector2(x, y));
      max.max(new THREE.Vector2(x, y));
    }
    return { x: min.x, y: min.y, width: max.x - min.x, height: max.y - min.y };
  }

  /** World box of the rig's face (empty before a rig is set). */
  faceBox(): THREE.Box3 {
    return this.face.clone();
  }

  /** Objects under a canvas point (CSS pixels relative to the page), nearest first. */
  raycast(clientX: number, clientY: number, objects: THREE.Object3D[], pointThreshold = 0): THREE.Intersection[] {
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((clientX - rect.left) / rect.width) * 2 - 1, -((clientY - rect.top) / rect.height) * 2 + 1);
    this.raycaster.setFromCamera(ndc, this.camera);
    this.raycaster.params.Points = { threshold: pointThreshold };
    return this.raycaster.intersectObjects(objects, false);
  }

  /** A world point projected to canvas pixels (CSS pixels, origin at the canvas' top-left). */
  projectToCanvas(world: THREE.Vector3): { x: number; y: number } {
    const canvas = this.renderer.domElement;
    const p = world.clone().project(this.camera);
    return { x: ((p.x + 1) / 2) * canvas.clientWidth, y: ((1 - p.y) / 2) * canvas.clientHeight };
  }

  private resize(): void {
    const width = Math.max(1, this.container.clientWidth);
    const height = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(width, height);
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
    if (!this.userMoved) this.applyFrame(); // the framing follows the view's new shape until the user moves the camera
    this.requestRender(); // resizing clears the canvas
  }

  private tick(): void {
    let changed = this.renderRequested;
    for (const callback of this.beforeRender) if (callback() === true) changed = true;
    if (this.controls.update()) changed = true; // damping still moving the camera
    if (!changed) return;
    this.renderRequested = false;
    this.renderer.render(this.scene, this.camera);
    this.renderedFrames++;
    if (this.afterRender.size) {
      const drawnAt = performance.now();
      for (const callback of this.afterRender) callback(drawnAt);
    }
  }

  dispose(): void {
    this.renderer.setAnimationLoop(null);
    this.resizeObserver.disconnect();
    this.controls.dispose();
    this.renderer.dispose();
    this.renderer.domElement.remove();
  }
}
