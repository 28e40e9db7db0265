// window.__glissoir: a typed, read-mostly view of the app for the Playwright tests (numbers, not pixels alone).
import type { AppController } from '../app/app-controller';
import * as THREE from 'three';
import { newKtx2Loader } from '../rig/ktx2-textures';
import { loadRig } from '../rig/load-rig';
import { findSlider } from '../rig/rig-model';
import { sliderActionPoints } from '../rig/slider-region';
import { appStore } from '../store/app-store';
import { headMotionNode } from '../app/head-motion';
import { playbackClock, timelineStore } from '../store/timeline-store';
import { timelineTestApi } from './timeline-test-hook';
import { correspondenceTestApi } from './correspondence-test-hook';
import { projectTestApi } from './project-test-hook';
import { slidersStore } from '../store/sliders-store';
import { VideoFollower } from '../video/video-follower';
import { flushVideoAutosave } from '../app/video-autosave';
import { currentPerformance, performanceStore } from '../store/performance-store';
import { trackingStore } from '../store/tracking-store';
import { trackRenderedTake, type RenderedTakeRequest } from '../app/rendered-take-controller';
import { correspondenceController } from '../app/correspondence-controller';
import { liveController } from '../app/live-controller';
import { liveStore } from '../store/live-store';
import { videoStore } from '../store/video-store';

/** Bytes as base64, for the numbers a spec reads back whole. */
function base64(bytes: Uint8Array): string {
  let binary = '';
  for (let i = 0; i < bytes.length; i += 0x8000) binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(binary);
}

export function installTestHook(controller: AppController): void {
  const hook = {
    state: () => appStore.getState(),
    faceRect: () => controller.viewer?.faceScreenRect() ?? null,
    /** The textures on the shown rig's materials: which slot, 'compressed' (KTX2, transcoded) or 'image' (PNG, JPEG, WebP), its size. */
    rigTextures: () => {
      const found: { mesh: string; slot: string; type: string; width: number; height: number }[] = [];
      controller.rig?.gltf.scene.traverse((o) => {
        const mesh = o as THREE.Mesh;
        if (!mesh.isMesh) return;
        for (const material of Array.isArray(mesh.material) ? mesh.material : [mesh.material]) {
          for (const [slot, value] of Object.entries(material)) {
            const texture = value as THREE.Texture | null;
            if (!texture?.isTexture) continue;
            const image = texture.image as { width?: number; height?: number } | null;
            const mip = (texture as THREE.CompressedTexture).mipmaps?.[0] as { width?: number; height?: number } | undefined;
            found.push({ mesh: mesh.name, slot, type: (texture as THREE.CompressedTexture).isCompressedTexture ? 'compressed' : 'image', width: image?.width ?? mip?.width ?? 0, height: image?.height ?? mip?.height ?? 0 });
          }
        }
      });
      return found;
    },
    /** Takes the base colour maps off the shown rig (false) or puts them back (true), and redraws: textured vs not. */
    showRigTextures: (on: boolean) => {
      controller.rig?.gltf.scene.traverse((o) => {
        const mesh = o as THREE.Mesh;
        if (!mesh.isMesh) return;
        for (const material of (Array.isArray(mesh.material) ? mesh.material : [mesh.material]) as THREE.MeshStandardMaterial[]) {
          const data = material.userData as { hiddenMap?: THREE.Texture | null };
          if (!on && material.map) [data.hiddenMap, material.map] = [material.map, null];
          else if (on && data.hiddenMap) [material.map, data.hiddenMap] = [data.hiddenMap, null];
          material.needsUpdate = true;
        }
      });
      controller.viewer?.requestRender();
    },
    /**
     * Milliseconds to load a demo rig's bytes as the app does: textures decoded by the app's KTX2 loader (warm), by
     * a new one (cold: its worker started, the transcoder's .wasm fetched and compiled), or skipped.
     */
    timeRigLoad: async (file: string, textures: 'warm' | 'cold' | 'skipped') => {
      const data = await (await fetch(`rigs/${file}`)).arrayBuffer();
      const cold = textures === 'cold' ? newKtx2Loader(controller.viewer?.renderer) : null;
      const start = performance.now();
      const options = textures === 'warm' ? controller.textureDecoders() : { ktx2Loader: cold };
      const { gltf, notes } = await loadRig(data, file, undefined, options);
      const milliseconds = performance.now() - start;
      cold?.dispose();
      gltf.scene.traverse((o) => (o as THREE.Mesh).geometry?.dispose());
      return { milliseconds, notes };
    },
    /** Frames the viewer has drawn (it draws on demand, so an idle view adds none). */
    viewerFrames: () => controller.viewer?.renderedFrames ?? null,
    /**
     * The head node's turn in the scene from its rest rotation (radians), and the solved head rotation's angle at the
     * timeline's frame (head-motion.ts); null without a head node.
     */
    headTurn: () => {
      const rig = controller.rig;
      const found = rig && headMotionNode(rig.model);
      if (!rig || !found) return null;
      const node = rig.model.nodes[found.node];
      const turn = node.object.quaternion.angleTo(new THREE.Quaternion(...node.restRotation));
      const head = timelineStore.getState().curves?.head;
      const frame = playbackClock.frame;
      const expected = head ? new THREE.Quaternion().fromArray(head, 4 * frame).angleTo(new THREE.Quaternion()) : null;
      return { node: node.name, turn, expected };
    },
    /** Whether the points and bindings are drawn over the rig (P). */
    viewerOverlayVisible: () => controller.viewer?.overlay.visible ?? null,
    /**
     * The world point under a page point (CSS pixels) on the plane through the orbit's centre facing the camera: the
     * depth a wheel zoom toward the pointer keeps still (the wheel's zoom-to-pointer test).
     */
    viewerPointAt: (clientX: number, clientY: number) => {
      const viewer = controller.viewer;
      if (!viewer) return null;
      const rect = viewer.renderer.domElement.getBoundingClientRect();
      const ndc = new THREE.Vector2(((clientX - rect.left) / rect.width) * 2 - 1, -((clientY - rect.top) / rect.height) * 2 + 1);
      const ray = new THREE.Raycaster();
      ray.setFromCamera(ndc, viewer.camera);
      const normal = viewer.camera.getWorldDirection(new THREE.Vector3());
      const plane = new THREE.Plane().setFromNormalAndCoplanarPoint(normal, viewer.orbitTarget);
      const at = ray.ray.intersectPlane(plane, new THREE.Vector3());
      return at ? at.toArray() : null;
    },
    /** A world point on the page (CSS pixels). */
    viewerProject: (point: [number, number, number]) => {
      const viewer = controller.viewer;
      if (!viewer) return null;
      const at = viewer.projectToCanvas(new THREE.Vector3(...point));
      const rect = viewer.renderer.domElement.getBoundingClientRect();
      return { x: at.x + rect.left, y: at.y + rect.top };
    },
    /** The unit vector from the orbit's centre to the camera ([0, 0, 1]: the front view). */
    viewDirection: () => {
      const viewer = controller.viewer;
      if (!viewer) return null;
      return viewer.camera.position.clone().sub(viewer.orbitTarget).normalize().toArray();
    },
    timeline: timelineTestApi(),
    correspondence: correspondenceTestApi(),
    project: projectTestApi(),
    /** Each tracked point's mean height (Y, metres) over the take on screen, by name: is the take upright? */
    performancePointHeights: () => {
      const p = currentPerformance(performanceStore.getState());
      if (!p) return null;
      const k = p.pointNames.length;
      const out: Record<string, number> = {};
      p.pointNames.forEach((name, i) => {
        let sum = 0;
        let n = 0;
        for (let t = 0; t < p.frameCount; t++) {
          const y = p.positions[(t * k + i) * 3 + 1];
          if (Number.isFinite(y)) (sum += y), n++;
        }
        if (n) out[name] = sum / n;
      });
      return out;
    },
    /** The reference video: what the follower put it on and what the browser presented; the autosave flushed. */
    video: () => VideoFollower.state(),
    flushVideoAutosave: () => flushVideoAutosave(),
    /** The face tracker's state, and the take on screen as the tracker's tests read it. */
    tracking: () => {
      const s = trackingStore.getState();
      const p = currentPerformance(performanceStore.getState());
      const K = p?.pointNames.length ?? 0;
      const faceless: number[] = [];
      for (let t = 0; p && t < p.frameCount; t++) {
        let any = false;
        for (let i = 0; i < K * 3 && !any; i++) any = Number.isFinite(p.positions[t * K * 3 + i]);
        if (!any) faceless.push(t);
      }
      return {
        phase: s.phase,
        frames: s.frames,
        total: s.total,
        framesPerSecond: s.framesPerSecond,
        message: s.message?.text ?? null,
        missing: s.lastTake?.missing ?? null,
        lastTakeFramesPerSecond: s.lastTake?.framesPerSecond ?? null,
        take: p ? { source: p.source, frames: p.frameCount, points: K, fps: p.fps, layout: p.layout ?? null, faceless, camera: p.camera ?? null } : null,
      };
    },
    /**
     * The rig on screen rendered with known curves, tracked by Face Mesh like a video and opened as the take
     * (app/rendered-take-controller.ts): the chain's truth case, e2e/video-truth.spec.ts.
     */
    trackRenderedTake: (request: RenderedTakeRequest) => trackRenderedTake(request),
    /** The reference video's bytes (base64), name and frame times, for a spec that checks them with ffprobe. */
    referenceVideo: () => {
      const v = videoStore.getState().video;
      if (!v) return null;
      return { name: v.name, duration: v.duration, frameTimes: v.frameTable ? Array.from(v.frameTable.times) : null, fps: videoStore.getState().fps, offsetFrames: videoStore.getState().offsetFrames, base64: base64(new Uint8Array(v.bytes)) };
    },
    /** Live mode: its phase, figures and message, and each live frame solved (capture time, when drawn, sliders by
     * name for `sliders`, or all). */
    live: (sliders?: string[]) => {
      const s = liveStore.getState();
      const names = liveController.sliderNames;
      const pick = (sliders ?? names).map((n) => names.indexOf(n));
      return {
        phase: s.phase,
        message: s.message?.text ?? null,
        figures: s.figures,
        identity: s.identity,
        // The tracker's mode and the live camera (estimated on the first capture's frames in mode 'refined').
        tracker: liveController.mode,
        camera: liveController.camera,
        recording: s.recording,
        interrupted: s.interrupted.map((r) => ({ name: r.name, frames: r.frames })),
        // The live points in the viewer (live-viewer-points.ts): frames drawn, Face Mesh's point 1 (the nose tip)
        // where it is drawn now (world), and whether the take's points are shown.
        viewerPoints: {
          framesDrawn: liveController.viewerPoints?.framesDrawn ?? 0,
          noseTip: liveController.viewerPoints?.worldPosition(1)?.toArray() ?? null,
          takePointsShown: correspondenceController.takePointsVisible(),
        },
        frames: liveController.history.map((f) => ({
          index: f.index,
          recorded: f.recorded,
          captureTime: f.captureTime,
          drawnAt: f.drawnAt,
          filtered: f.filtered,
          identityUpdates: f.identityUpdates,
          sliders: Object.fromEntries(pick.map((j, i) => [(sliders ?? names)[i], j >= 0 ? f.sliders[j] : NaN])),
        })),
      };
    },
    /** The points of the take on screen and of the live solve's last capture (solver order), as base64 Float32
     * frame-major, to replay a live run in Node. */
    livePoints: () => {
      const floats = (a: Float32Array) => base64(new Uint8Array(a.buffer, a.byteOffset, a.byteLength));
      const p = currentPerformance(performanceStore.getState());
      const c = liveController.lastCapture;
      return {
        take: p ? { pointNames: p.pointNames, frameCount: p.frameCount, positions: floats(p.positions) } : null,
        capture: c ? { pointNames: c.pointNames, frameCount: c.frameCount, positions: floats(c.positions) } : null,
      };
    },
    /** The rig's sliders as the slider panel has them (range and rest), for building curves to render. */
    sliderInfo: () => slidersStore.getState().sliders.map((s) => ({ name: s.name, zone: s.zone, min: s.min, max: s.max, rest: s.rest })),
    sliderNames: () => slidersStore.getState().sliders.map((s) => s.name),
    sliderValues: () => Array.from(slidersStore.getState().values),
    /** Sets a slider by name; returns false if the rig has no such slider. */
    setSlider: (name: string, value: number) => {
      const index = slidersStore.getState().sliders.findIndex((s) => s.name === name);
      if (index >= 0) slidersStore.getState().setValue(index, value);
      return index >= 0;
    },
    resetSliders: () => slidersStore.getState().reset(),
    /** Mean milliseconds to pose the scene from new slider values (the per-frame CPU cost of driving the rig). */
    poseUpdateMs: (iterations = 100) => {
      const driver = controller.driver;
      if (!driver) return null;
      const store = slidersStore.getState();
      const start = performance.now();
      for (let i = 0; i < iterations; i++) {
        store.setValue(i % store.sliders.length, (i % 10) / 10);
        driver.update();
      }
      return (performance.now() - start) / iterations;
    },
    /** Canvas-pixel box (CSS pixels) around the rest vertices a slider moves most (e.g. the chin for jaw open). */
    sliderScreenRect: (name: string) => {
      const rig = controller.rig?.model;
      const viewer = controller.viewer;
      if (!rig || !viewer) return null;
      const j = findSlider(rig, name);
      if (j < 0) return null;
      const points = sliderActionPoints(rig, j);
      if (points.length === 0) return null;
      const canvas = viewer.renderer.domElement;
      const p = new THREE.Vector3();
      let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
      for (let i = 0; i < points.length; i += 3) {
        p.set(points[i], points[i + 1], points[i + 2]).project(viewer.camera);
        const x = ((p.x + 1) / 2) * canvas.clientWidth;
        const y = ((1 - p.y) / 2) * canvas.clientHeight;
        [x0, y0, x1, y1] = [Math.min(x0, x), Math.min(y0, y), Math.max(x1, x), Math.max(y1, y)];
      }
      return { x: x0, y: y0, width: x1 - x0, height: y1 - y0 };
    },
  };
  (window as unknown as { __glissoir: typeof hook }).__glissoir = hook;
}
