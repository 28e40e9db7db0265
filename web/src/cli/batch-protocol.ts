// The messages between `glissoir batch` and its worker threads (batch-worker.ts): plain data, structured-cloned.
import type { SolveJob, SolveSummary } from './solve-job';

export interface WorkerRequest {
  id: number;
  job: SolveJob;
}

export type WorkerReply = { id: number; ok: true; summary: SolveSummary } | { id: number; ok: false; error: string };
