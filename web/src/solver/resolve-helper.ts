// The solver worker's helper (beyond the thesis; the corrections issue asks a key's whole-take update back within a
// second for 5,220 frames): a second worker with its own session, given every request that changes the session in
// the same order as the worker handles them, so that it holds the same solve bit for bit. After keys taught, it
// re-solves the last part of the take (fast-solve-steps.ts resolveParts) while the worker re-solves the first: the
// re-solve's time halves on a machine with two cores or more. The helper is never trusted blindly: it answers only
// when it has done every request before, and the worker takes its part only when the solve it taught from is the
// worker's own (solver-service.ts teachFingerprint); otherwise the worker re-solves that part itself, with the same
// curves, so the helper changes how fast the answer comes, never what it is. It starts at the first key, and is then
// given what the worker did since the rig was opened.
import type { ResolveHelper } from './solver-service';
import { transferablesOf, type SolverRequests, type SolverRequestType } from './protocol';

/** The requests that change a session's state: the helper gets each, in order. */
export const MIRRORED_REQUESTS: ReadonlySet<SolverRequestType> = new Set<SolverRequestType>([
  'openRigSpace',
  'loadPerformance',
  'estimateNeutral',
  'solve',
  'setCorrection',
  'removeCorrection',
  'clearCorrections',
  'setCorrectionOptions',
]);

/** The mirrored requests that take long (a solve): while one runs on the helper it is behind, and not asked. The
 * others (a key set) take milliseconds, and the helper answers them before the part, in order. */
const LONG_REQUESTS: ReadonlySet<SolverRequestType> = new Set<SolverRequestType>(['openRigSpace', 'loadPerformance', 'estimateNeutral', 'solve']);

/**
 * Takes longer than this are not given to the helper: its copy of the take and of every solve would double the
 * memory and, on a machine with two cores, slow the solve the user waits for (the 100,000-frame spec's solve took 3.8 min
 * with it, against 1.5-2.2 min in earlier runs under other load), while a key's re-solve of such a take takes many seconds either way. 20,000 frames: 5.5 minutes at
 * 60 fps, longer than a take usually is.
 */
export const HELPER_MAX_FRAMES = 20_000;

/** How the helper is reached: solver-client.ts over the helper worker, or a service in the same thread (tests). */
export interface HelperTransport {
  request<T extends SolverRequestType>(type: T, payload: SolverRequests[T]['request'], transfer: Transferable[], signal: AbortSignal): Promise<SolverRequests[T]['response']>;
}

export class MirroredHelper implements ResolveHelper {
  private transport: HelperTransport | null = null;
  /** Long mirrored requests the helper has not answered yet: while any is, it is behind and not asked for a part. */
  private longPending = 0;
  private readonly cancels = new Map<number, AbortController>();
  private teachAbort: AbortController | null = null;
  /** The take on the worker is too long for the helper (HELPER_MAX_FRAMES): nothing is mirrored until the next take. */
  private offline = false;
  /**
   * Every mirrored request since the last rig, kept until the helper starts: it starts at the first key (a session
   * with no key never needs it, and costs no second solve) and is then given them all, in order.
   */
  private log: { id: number; type: SolverRequestType; payload: unknown }[] = [];

  /** startHelper: starts the helper worker (solver.worker.ts), or the service of a test. */
  constructor(private readonly startHelper: () => HelperTransport) {}

  get started(): boolean {
    return this.transport !== null;
  }

  /** Starts the helper and gives it what the worker has done since the last rig (a no-op once started). */
  start(): void {
    if (this.transport) return;
    this.transport = this.startHelper();
    const log = this.log;
    this.log = [];
    for (const entry of log) this.send(entry.id, entry.type, entry.payload as never);
  }

  /**
   * Before the worker handles request `id`. The payload is kept as it is (the worker copies what it needs into its
   * session and keeps no reference to it); the helper gets its own copy when it is sent.
   */
  mirror<T extends SolverRequestType>(id: number, type: T, payload: SolverRequests[T]['request']): void {
    if (!MIRRORED_REQUESTS.has(type)) return;
    // A new rig always goes (the helper must not keep an old one); a take decides whether the helper follows.
    if (type === 'loadPerformance') this.offline = (payload as SolverRequests['loadPerformance']['request']).frameCount > HELPER_MAX_FRAMES;
    if (this.offline && type !== 'openRigSpace') return;
    if (!this.transport) {
      if (type === 'openRigSpace') this.log = [];
      this.log.push({ id, type, payload });
      if (type === 'setCorrection') this.start();
      return;
    }
    this.send(id, type, payload);
  }

  private send<T extends SolverRequestType>(id: number, type: T, payload: SolverRequests[T]['request']): void {
    const copy = structuredClone(payload);
    const controller = new AbortController();
    const long = LONG_REQUESTS.has(type);
    this.cancels.set(id, controller);
    if (long) this.longPending++;
    this.transport!
      .request(type, copy, transferablesOf(copy), controller.signal)
      // The worker reports the same refusal to the app; a helper that failed is caught by the fingerprint.
      .catch(() => undefined)
      .finally(() => {
        if (long) this.longPending--;
        this.cancels.delete(id);
      });
  }

  /** The app cancelled request `id` (a solve): the helper's copy stops too. */
  cancel(id: number): void {
    this.cancels.get(id)?.abort();
  }

  /** Not started yet, or still busy with a solve (or another long request) the worker has finished. */
  get behind(): boolean {
    return !this.transport || this.longPending > 0;
  }

  teachPart(request: SolverRequests['teachPart']['request']): Promise<SolverRequests['teachPart']['response']> | null {
    if (!this.transport || this.behind || this.offline) return null;
    this.teachAbort = new AbortController();
    return this.transport.request('teachPart', request, [], this.teachAbort.signal);
  }

  cancelTeachPart(): void {
    this.teachAbort?.abort();
  }
}
