// Loads performances into the app: the demo ones listed in rigs/index.json ("performances"), or a file the user
// picks or drops, through the importers (web/src/performance/import-performance.ts). Writes performance-store.
import type { Performance } from '../domain/performance';
import { currentPerformance, performanceStore, type PerformanceState } from '../store/performance-store';
import type { ImportOptions } from '../performance/import-options';
import { importQuestions, type ImportAnswers, type ImportQuestions } from '../performance/import-questions';
import type { Approve } from './app-controller';
import { defaultImporter, type PerformanceImporter } from './performance-importer';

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
  /** Shipped maps for any take in a known layout (e.g. a video tracked in the app): layout id → rig file → map. */
  layoutMaps?: Record<string, Record<string, string>>;
}

export class PerformanceController {
  constructor(private readonly importer: PerformanceImporter = defaultImporter()) {}

  /** The demo entry of the loaded performance (null for a user's file). */
  demo: DemoPerformance | null = null;
  /** The file the last take came from, in its original bytes (a bundle carries them: app/bundle-controller.ts). */
  imported: { name: string; bytes: ArrayBuffer; performance: Performance } | null = null;
  private index: Promise<DemoIndex> | null = null;
  /** Each load takes a ticket; only the newest one may land, so a slow earlier load never replaces a later choice. */
  private latestLoad = 0;

  private demoIndex(): Promise<DemoIndex> {
    this.index ??= fetch('rigs/index.json').then(async (response) => {
      if (!response.ok) throw new Error(`rigs/index.json: HTTP ${response.status}`);
      return (await response.json()) as DemoIndex;
    });
    return this.index;
  }

  async listDemoPerformances(): Promise<{ performances: DemoPerformance[]; default: string | null }> {
    const index = await this.demoIndex();
    return { performances: index.performances ?? [], default: index.defaultPerformance ?? null };
  }

  /** The shipped map for the take on screen and a rig: the demo take's own, else its layout's; null when none. */
  async shippedMapFor(rigName: string, layout: string | undefined): Promise<string | null> {
    const own = this.demo?.maps?.[rigName];
    if (own) return own;
    return layout ? this.layoutMapFor(rigName, layout) : null;
  }

  /** The shipped map that binds a layout's points to a rig, whatever take is on screen; null when none. */
  async layoutMapFor(rigName: string, layout: string): Promise<string | null> {
    const index = await this.demoIndex().catch(() => null);
    return index?.layoutMaps?.[layout]?.[rigName] ?? null;
  }

  /**
   * approve (every load the user starts): asked once the take has parsed, before it replaces the one on screen;
   * when it answers false nothing changes (project-controller.ts asks the user over work a new take would take away).
   */
  async loadDemoPerformance(entry: DemoPerformance, approve?: Approve): Promise<void> {
    const ticket = ++this.latestLoad;
    const before = performanceStore.getState().status;
    performanceStore.getState().setStatus({ state: 'loading', name: entry.file, previous: currentPerformance(performanceStore.getState()) });
    try {
      const response = await fetch(`rigs/${entry.file}`);
      if (!response.ok) throw new Error(`rigs/${entry.file}: HTTP ${response.status}`);
      const performance = await this.importAsking(await response.arrayBuffer(), entry.file, ticket);
      if (!performance || ticket !== this.latestLoad) return this.declined(ticket, before);
      if (!(await this.approved(approve, ticket, before))) return;
      this.accept(performance, entry);
    } catch (error) {
      if (ticket === this.latestLoad) this.reportError(error);
    }
  }

  async loadPerformanceFile(file: File, approve?: Approve): Promise<void> {
    const ticket = ++this.latestLoad;
    const before = performanceStore.getState().status;
    performanceStore.getState().setStatus({ state: 'loading', name: file.name, previous: currentPerformance(performanceStore.getState()) });
    try {
      const performance = await this.importAsking(await file.arrayBuffer(), file.name, ticket);
      if (!performance || ticket !== this.latestLoad) return this.declined(ticket, before);
      if (!(await this.approved(approve, ticket, before))) return;
      this.accept(performance, null);
    } catch (error) {
      if (ticket === this.latestLoad) this.reportError(error);
    }
  }

  /** A performance set another way (a project opened or restored) wins over any load still in flight. */
  supersedePendingLoads(): void {
    this.latestLoad++;
  }

  /**
   * Asked when a file leaves something open that the take needs (its axes, unit or rate: import-questions.ts): the
   * answers, or null when the user cancels. Unset (Node, the CLI's own path), nothing is asked and the take lands
   * as the file gives it, with the importer's warning.
   */
  askImport: ((questions: ImportQuestions) => Promise<ImportAnswers | null>) | null = null;

  /** Imports, asking what the file leaves open and importing again with the answers; null: cancelled or superseded. */
  private async importAsking(data: ArrayBuffer, fileName: string, ticket: number): Promise<Performance | null> {
    let options: ImportOptions = {};
    for (;;) {
      const result = await this.importer(data, fileName, options);
      data = result.data;
      if (ticket !== this.latestLoad) return null;
      const questions = this.askImport ? importQuestions(fileName, result.performance, result.error, options) : null;
      if (!questions) {
        if (result.error !== null) throw new Error(result.error);
        if (result.performance) this.imported = { name: fileName, bytes: data, performance: result.performance };
        return result.performance;
      }
      const answers = await this.askImport!(questions);
      if (!answers || ticket !== this.latestLoad) return null;
      options = { ...options, ...answers };
    }
  }

  /** A load that did not land (cancelled in a question, or superseded): the status from before it, if still ours. */
  private declined(ticket: number, before: PerformanceState['status']): void {
    if (ticket === this.latestLoad && performanceStore.getState().status.state === 'loading') performanceStore.setState({ status: before });
  }

  /** Whether the parsed take may land; declined, the status from before the load comes back (the same object). */
  private async approved(approve: Approve | undefined, ticket: number, before: PerformanceState['status']): Promise<boolean> {
    if (!approve) return true;
    const yes = await approve();
    if (ticket !== this.latestLoad) return false;
    if (!yes) performanceStore.setState({ status: before });
    return yes;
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
