// A face video tracked headless (docs/tracking.md, "From the command line"): the app's own tracker document — the
// same page, script and Face Mesh files the build ships (tracking/vite-tracker-plugin.ts trackerFiles, the glue
// without eval), served from memory on a local port — opened in Debian's Chromium through Playwright, the video
// handed to it and tracked frame by frame exactly as the app does (the frames from the file's sample tables, each
// seeked to the middle of its interval), the frames written as the MediaPipe JSON the app saves (tracked-take.ts).
// A file the browser cannot decode is refused by name. Node only; used by `glissoir track` and `glissoir batch`.
import { readFileSync } from 'node:fs';
import { createServer, type Server } from 'node:http';
import type { AddressInfo } from 'node:net';
import { basename, extname } from 'node:path';
import { chromium, type Browser } from '@playwright/test';
import { CHROMIUM_ARGS, CHROMIUM_PATH } from '../node/chromium';
import { missingRanges, trackedTakeJson } from '../tracking/tracked-take';
import { TRACKER_PAGE } from '../tracking/tracker-page';
import { DEFAULT_TRACKER_MODE, type FromTracker, type TrackerMode } from '../tracking/tracker-protocol';
import { trackerFiles } from '../tracking/vite-tracker-plugin';
import { codecName, readVideoFrameTable, videoSeekPlan } from '../video/mp4-frames';

export interface TrackVideoOptions {
  /** Track only the first N frames. */
  maxFrames?: number;
  /** The rate of a video without sample tables (WebM); MP4 and QuickTime give their own frame times. */
  fps?: number;
  /** How Face Mesh is run (tracker-protocol.ts TrackerMode); absent: DEFAULT_TRACKER_MODE. */
  mode?: TrackerMode;
  onProgress?: (frames: number, total: number, framesPerSecond: number) => void;
}

export interface TrackedVideoFile {
  /** The take: MediaPipe JSON with face geometry, as the app's tracker saves it. */
  json: string;
  frames: number;
  /** Frames with a face. */
  faces: number;
  /** Runs of frames without a face, [first, last]. */
  missing: [number, number][];
  width: number;
  height: number;
  fps: number;
  loadSeconds: number;
  trackSeconds: number;
  framesPerSecond: number;
}

/** How long one frame may take before the tracker counts as stuck (a frame takes 0.1–0.3 s here). */
const STALL_SECONDS = 60;

const TYPES: Record<string, string> = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.mp4': 'video/mp4', '.m4v': 'video/mp4', '.mov': 'video/quicktime', '.webm': 'video/webm' };

/** Serves the tracker's files and the video (at `video`) on 127.0.0.1. */
async function serve(files: Map<string, string | Buffer>, video: Buffer, videoName: string): Promise<{ server: Server; url: string }> {
  const server = createServer((request, response) => {
    const path = decodeURIComponent(new URL(request.url ?? '/', 'http://host').pathname).slice(1);
    const body = path === 'video' ? video : files.get(path);
    if (body === undefined) return void response.writeHead(404).end();
    const type = TYPES[extname(path === 'video' ? videoName : path).toLowerCase()] ?? 'application/octet-stream';
    response.writeHead(200, { 'Content-Type': type }).end(body);
  });
  await new Promise<void>((ready) => server.listen(0, '127.0.0.1', ready));
  return { server, url: `http://127.0.0.1:${(server.address() as AddressInfo).port}/` };
}

// The page side, as plain JavaScript (it runs in the tracker's page, not here). PROBE fetches the video into a Blob
// and waits for its first picture; TRACK hands it to the tracker with the seek times and forwards every message.
const PROBE = `async () => {
  const blob = await (await fetch('video')).blob();
  window.__glissoirVideo = blob;
  const video = document.createElement('video');
  video.muted = true;
  video.preload = 'auto';
  video.src = URL.createObjectURL(blob);
  return await new Promise((resolve) => {
    video.onloadeddata = () => resolve({ duration: video.duration, width: video.videoWidth, height: video.videoHeight });
    video.onerror = () => {
      const code = video.error ? video.error.code : 0;
      resolve({ error: code === 4 ? 'this browser cannot play its format or codec' : code === 3 ? 'its data could not be decoded' : 'the browser could not read it', detail: video.error ? video.error.message : '' });
    };
  });
}`;
const TRACK = `(seekTimes, mode) => window.glissoirTracker.track({ type: 'track', source: { kind: 'video', video: window.__glissoirVideo, seekTimes }, mode }, (m) =>
  window.glissoirTrackerPost(m.type === 'frame' ? { type: 'frame', index: m.index, mesh: m.mesh && Array.from(m.mesh), pose: m.pose && Array.from(m.pose), landmarks: m.landmarks ? Array.from(m.landmarks) : null } : m))`;

type Probe = { duration: number; width: number; height: number } | { error: string; detail: string };
type Posted = Exclude<FromTracker, { type: 'frame' }> | { type: 'frame'; index: number; mesh: number[] | null; pose: number[] | null; landmarks: number[] | null };

/** Tracks `path`; rejects with an error naming the file when it cannot be read or decoded, or no face is found. */
export async function trackVideoFile(path: string, options: TrackVideoOptions = {}): Promise<TrackedVideoFile> {
  const name = basename(path);
  let bytes: Buffer;
  try {
    bytes = readFileSync(path);
  } catch (error) {
    throw new Error(`${name}: cannot read it (${(error as NodeJS.ErrnoException).code ?? (error as Error).message})`);
  }
  const table = readVideoFrameTable(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer);
  const files = await trackerFiles();
  const { server, url } = await serve(files, bytes, name);
  let browser: Browser | null = null;
  try {
    browser = await chromium.launch({ executablePath: CHROMIUM_PATH, args: CHROMIUM_ARGS });
    const page = await browser.newPage();
    const pageErrors: string[] = [];
    page.on('pageerror', (error) => pageErrors.push(error.message));
    let onPosted: (message: Posted) => void = () => undefined;
    await page.exposeFunction('glissoirTrackerPost', (message: Posted) => onPosted(message));
    await page.goto(`${url}${TRACKER_PAGE}`);
    const probe = (await page.evaluate(`(${PROBE})()`)) as Probe;
    // No picture: the sample tables name the codec when there is one (HEVC loads, but shows nothing here).
    if ('error' in probe || !probe.width) {
      if (table?.codec && !/^avc/.test(table.codec)) throw new Error(`${name}: its video is ${codecName(table.codec)}, which this browser (Chromium) cannot decode; re-encode it as H.264 MP4, e.g. ffmpeg -i ${name} -c:v libx264 -crf 18 out.mp4`);
      if ('error' in probe) throw new Error(`${name}: not a video this browser (Chromium) can decode: ${probe.error}${probe.detail ? ` (${probe.detail})` : ''}`);
      throw new Error(`${name}: no picture (an audio-only file?)`);
    }
    if (!table && !options.fps) throw new Error(`${name}: it has no sample tables to give its frame times (not MP4 or QuickTime): give its rate with --fps`);
    // The app's plan (app/tracking-controller.ts): the same frames and seek times.
    const plan = videoSeekPlan(table, probe.duration, options.fps ?? 0, options.maxFrames);
    const { frames, seekTimes } = plan;
    const count = seekTimes.length;
    const meshes: (Float32Array | null)[] = new Array(count).fill(null);
    const poses: (Float32Array | null)[] = new Array(count).fill(null);
    const landmarks: (Float32Array | null)[] = new Array(count).fill(null);
    const mode = options.mode ?? DEFAULT_TRACKER_MODE;
    let initialized = 0;
    const done = new Promise<{ loadSeconds: number; trackSeconds: number }>((resolve, reject) => {
      let watchdog: ReturnType<typeof setTimeout> | null = null;
      let received = 0;
      const arm = () => {
        if (watchdog) clearTimeout(watchdog);
        watchdog = setTimeout(() => reject(new Error(`${name}: the tracker gave no answer for ${STALL_SECONDS} s after frame ${received} of ${count}${pageErrors.length ? ` (${pageErrors.join('; ')})` : ''}`)), STALL_SECONDS * 1000);
      };
      arm();
      onPosted = (message) => {
        arm();
        if (message.type === 'initialized') initialized = message.milliseconds / 1000;
        else if (message.type === 'frame') {
          meshes[message.index] = message.mesh && Float32Array.from(message.mesh);
          poses[message.index] = message.pose && Float32Array.from(message.pose);
          landmarks[message.index] = message.landmarks && Float32Array.from(message.landmarks);
          received = message.index + 1;
          options.onProgress?.(received, count, received / Math.max(1e-3, (performance.now() - started) / 1000));
        } else if (message.type === 'done' || message.type === 'error' || message.type === 'cancelled') {
          if (watchdog) clearTimeout(watchdog);
          if (message.type === 'done') resolve({ loadSeconds: initialized, trackSeconds: message.milliseconds / 1000 });
          else reject(new Error(`${name}: ${message.type === 'error' ? message.message : 'tracking was cancelled'}`));
        }
      };
    });
    const started = performance.now();
    page.evaluate(`(${TRACK})(${JSON.stringify(seekTimes)}, ${JSON.stringify(mode)})`).catch((error: Error) => onPosted({ type: 'error', message: error.message }));
    const { loadSeconds, trackSeconds } = await done;
    const found = mode === 'refined' ? landmarks : meshes;
    const missing = missingRanges(found);
    const faces = count - missing.reduce((n, [a, b]) => n + b - a + 1, 0);
    if (faces === 0) throw new Error(`${name}: no face found in any of its ${count} frames`);
    const json = trackedTakeJson({ name, width: probe.width, height: probe.height, fps: frames.fps, frameTimes: frames.times.subarray(0, count), meshes, poses, ...(mode === 'refined' ? { landmarks } : {}) });
    return { json, frames: count, faces, missing, width: probe.width, height: probe.height, fps: frames.fps, loadSeconds, trackSeconds, framesPerSecond: count / Math.max(1e-3, trackSeconds) };
  } finally {
    await browser?.close();
    await new Promise<void>((closed) => {
      server.close(() => closed());
      server.closeAllConnections();
    });
  }
}
