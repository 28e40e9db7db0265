// A take with known truth through the whole chain (issue 27, docs/tracking.md "Known truth through the chain"): the
// rig on screen rendered with given slider curves (viewer/rendered-take.ts, a copy of the rig in its own scene),
// the frames tracked by Face Mesh in the tracker document exactly as a video's are
// (tracking/tracker-host.ts trackFrames), written as the same MediaPipe JSON (tracking/tracked-take.ts) and opened
// like any take file, so the shipped layout map binds it and Solve is the app's own. The caller compares the solve
// with the curves it rendered.
import { loadRig } from '../rig/load-rig';
import { restSliderValues } from '../rig/rig-model';
import { missingRanges, trackedTakeJson } from '../tracking/tracked-take';
import type { TrackerMode } from '../tracking/tracker-protocol';
import { facesOf, trackFrames, trackedVideoOf } from '../tracking/tracker-host';
import { describeRenderVariant, RigFrameRenderer, type RenderedTakeOptions } from '../viewer/rendered-take';
import { appController } from './app-controller';
import { projectController } from './project-controller';

export interface RenderedTakeRequest {
  /** How Face Mesh runs; absent: the default (tracker-protocol.ts). */
  tracker?: TrackerMode;
  /** The curves to render: slider names and their values, frame-major (frames × names). Sliders not named rest. */
  sliderNames: string[];
  values: number[];
  frames: number;
  fps: number;
  /** Per frame, the head's rotation as a quaternion (x, y, z, w), or none (the head still). */
  headRotations?: number[][] | null;
  render?: Partial<RenderedTakeOptions>;
  /** Frames to keep as PNG data URLs, to look at what the tracker saw. */
  snapshotFrames?: number[];
  /** The take's file name (default: the rig's name + `.rendered.mediapipe.json`). */
  fileName?: string;
}

export interface RenderedTakeResult {
  frames: number;
  /** Frames in which Face Mesh found the face. */
  found: number;
  missing: [number, number][];
  variant: string;
  /** The take as opened (MediaPipe JSON with face geometry), to save and solve again elsewhere. */
  json: string;
  fileName: string;
  opened: boolean;
  /** The sliders named in the request that the rig does not have (not rendered). */
  unknownSliders: string[];
  renderMilliseconds: number;
  trackMilliseconds: number;
  snapshots: { frame: number; png: string }[];
}

export async function trackRenderedTake(request: RenderedTakeRequest): Promise<RenderedTakeResult> {
  const shown = appController.rig;
  if (!shown) throw new Error('rendered take: no rig is open');
  // A copy of the rig from its bytes: posing it never touches the scene on screen.
  const { rig, gltf } = await loadRig(shown.data.slice(0), shown.name, appController.rigSource?.sidecar, appController.textureDecoders());
  const rest = restSliderValues(rig);
  const columns = request.sliderNames.map((name) => rig.sliders.findIndex((s) => s.name === name));
  const unknownSliders = request.sliderNames.filter((_, i) => columns[i] < 0);
  const width = request.sliderNames.length;
  if (request.values.length !== request.frames * width) throw new Error(`rendered take: ${request.values.length} values for ${request.frames} frames × ${width} sliders`);

  const renderer = new RigFrameRenderer(rig, gltf.scene, rest, request.render);
  const bitmaps: ImageBitmap[] = [];
  const snapshots: { frame: number; png: string }[] = [];
  const wanted = new Set(request.snapshotFrames ?? []);
  const renderStart = performance.now();
  try {
    const values = Float64Array.from(rest);
    for (let t = 0; t < request.frames; t++) {
      values.set(rest);
      columns.forEach((j, i) => {
        if (j >= 0) values[j] = request.values[t * width + i];
      });
      renderer.draw(values, request.headRotations?.[t] ?? null);
      if (wanted.has(t)) snapshots.push({ frame: t, png: renderer.canvas.toDataURL('image/png') });
      bitmaps.push(await renderer.bitmap());
    }
  } catch (error) {
    for (const b of bitmaps) b.close();
    throw error;
  } finally {
    renderer.dispose();
  }
  const renderMilliseconds = performance.now() - renderStart;

  const result = await trackFrames(bitmaps, () => undefined, undefined, request.tracker);
  const missing = missingRanges(facesOf(result));
  const found = result.landmarks.length - missing.reduce((n, [a, b]) => n + b - a + 1, 0);
  const fileName = request.fileName ?? `${shown.name.replace(/\.[^.]+$/, '')}.rendered.mediapipe.json`;
  const json = trackedTakeJson(
    trackedVideoOf(result, `${shown.name} rendered (${request.frames} frames)`, request.fps, Float64Array.from({ length: request.frames }, (_, t) => t / request.fps)),
  );
  const opened = found > 0 && (await projectController.openPerformanceFile(new File([json], fileName, { type: 'application/json' })));
  return {
    frames: request.frames,
    found,
    missing,
    variant: describeRenderVariant(renderer.options, renderer.textured),
    json,
    fileName,
    opened,
    unknownSliders,
    renderMilliseconds,
    trackMilliseconds: result.trackMilliseconds,
    snapshots,
  };
}
