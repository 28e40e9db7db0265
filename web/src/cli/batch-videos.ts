// Videos as `glissoir batch` takes (docs/batch.md): each video among the jobs is tracked first, one after another
// (track-video.ts: the app's tracker in Debian's Chromium, as `glissoir track` runs it), into
// `<out>/<name>.mediapipe.json` beside its curves; the job then solves that take like any other. The tracked take is
// kept: a re-run tracks again only a video newer than it (or with --force). A video that cannot be tracked is that
// take's error line; the others go on.
import { existsSync, mkdirSync, statSync, writeFileSync } from 'node:fs';
import { basename, dirname, extname, join } from 'node:path';
import { VIDEO_EXTENSIONS } from './batch-takes';
import type { TakeLine } from './batch-command';
import type { SolveJob } from './solve-job';

/** What a video's take came from: tracked now, or kept from an earlier run (newer than the video). */
export type VideoTracking =
  | { video: string; status: 'tracked'; frames: number; faces: number; noFace: [number, number][]; framesPerSecond: number }
  | { video: string; status: 'kept' };

export const isVideo = (path: string) => VIDEO_EXTENSIONS.has(extname(path).toLowerCase());

/** Where a video job's tracked take goes: beside its curves. */
export function trackedTakePath(job: SolveJob): string {
  return join(dirname(job.out), `${basename(job.performance, extname(job.performance))}.mediapipe.json`);
}

/**
 * Tracks the jobs' videos; returns the jobs to solve (a video's job now solves its tracked take), the error lines of
 * the videos that failed, and what each tracked take came from (by take path), for the take's line.
 */
export async function trackVideoJobs(jobs: SolveJob[], force: boolean): Promise<{ jobs: SolveJob[]; failed: TakeLine[]; tracked: Map<string, VideoTracking> }> {
  const videos = jobs.filter((job) => isVideo(job.performance));
  const tracked = new Map<string, VideoTracking>();
  if (videos.length === 0) return { jobs, failed: [], tracked };
  const { trackVideoFile } = await import('./track-video');
  const { trackProgress } = await import('./track-command');
  const failed: TakeLine[] = [];
  const out: SolveJob[] = [];
  for (const job of jobs) {
    if (!isVideo(job.performance)) {
      out.push(job);
      continue;
    }
    const take = trackedTakePath(job);
    try {
      if (!force && existsSync(take) && statSync(take).mtimeMs > statSync(job.performance).mtimeMs) {
        tracked.set(take, { video: job.performance, status: 'kept' });
      } else {
        const result = await trackVideoFile(job.performance, { onProgress: trackProgress(basename(job.performance)) });
        mkdirSync(dirname(take), { recursive: true });
        writeFileSync(take, result.json);
        const framesPerSecond = Number(result.framesPerSecond.toFixed(2));
        tracked.set(take, { video: job.performance, status: 'tracked', frames: result.frames, faces: result.faces, noFace: result.missing, framesPerSecond });
      }
      out.push({ ...job, performance: take });
    } catch (error) {
      failed.push({ take: job.performance, status: 'error', error: (error as Error).message, out: job.out });
    }
  }
  return { jobs: out, failed, tracked };
}
