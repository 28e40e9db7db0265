// Loads performances into the app: the demo ones listed in rigs/index.json ("performances"), or a file the user
// picks or drops, through the importers (web/src/performance/import-performance.ts). Writes performance-store.
import type { Performance } from '../domain/performance';
import { importPerformance } from '../performance/import-performance';
import { currentPerformance, performanceStore } from '../store/performance-store';

export interface DemoPerformance {
  id: string;
  name: string;
  file: string;
  credit: string;
  /** Shipped correspondence maps of this performance, by rig file name. */
  maps?: Record<string, string>;
}

interface DemoIndex {
  performances?: DemoPerformance[];
  defaultPerformance?: string;
}

export class PerformanceController {
  /** The demo entry of the loaded performance (null for a user's file). */
  demo: DemoPerformance | null = null;
  private index: Promise<DemoIndex> | null = null;

  async listDemoPerformances(): Promise<{ performances: DemoPerformance[]; default: string | null }> {
    this.index ??= fetch('rigs/index.json').then(async (response) => {
      if (!response.ok) throw new Error(`rigs/index.json: HTTP ${response.status}`);
      return (await response.json()) as DemoIndex;
    });
    const index = await this.index;
    return { performances: index.performances ?? [], default: index.defaultPerformance ?? null };
  }

  async loadDemoPerformance(entry: DemoPerformance): Promise<void> {
    performanceStore.getState().setStatus({ state: 'loading', name: entry.file });
    try {
      const response = await fetch(`rigs/${entry.file}`);
      if (!response.ok) throw new Error(`rigs/${entry.file}: HTTP ${response.status}`);
      this.accept(importPerformance(await response.arrayBuffer(), entry.file), entry);
    } catch (error) {
      this.reportError(error);
    }
  }

  async loadPerformanceFile(file: File): Promise<void> {
    performanceStore.getState().setStatus({ state: 'loading', name: file.name });
    try {
      this.accept(importPerformance(await file.arrayBuffer(), file.name), null);
    } catch (error) {
      this.reportError(error);
    }
  }

  private accept(performance: Performance, demo: DemoPerformance | null): void {
    this.demo = demo;
    performanceStore.getState().setStatus({ state: 'loaded', performance });
  }

  private reportError(error: unknown): void {
    const message = error instanceof Error ? error.message : String(error);
    performanceStore.getState().setStatus({ state: 'error', message, previous: currentPerformance(performanceStore.getState()) });
  }
}

export const performanceController = new PerformanceController();
