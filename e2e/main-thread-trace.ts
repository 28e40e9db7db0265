// What the page's main thread runs in a window (Chromium's tracing through CDP): each task, its length and what took
// its time (scripts by function and file, style, layout, paint, animation frames, worker messages). The re-blend
// latency spec prints it from each key press to the redraw, to say what the worker's reply waited behind.
import type { CDPSession, Page } from '@playwright/test';

interface TraceEvent {
  name: string;
  ph: string;
  ts: number;
  dur?: number;
  pid: number;
  tid: number;
  args?: { name?: string; data?: { functionName?: string; url?: string; type?: string; frame?: string } };
}

const CATEGORIES = ['devtools.timeline', 'disabled-by-default-devtools.timeline', 'v8.execute', 'blink.user_timing', 'toplevel'];

export class MainThreadTrace {
  private events: TraceEvent[] = [];
  private constructor(private cdp: CDPSession) {
    cdp.on('Tracing.dataCollected', (e) => void this.events.push(...(e.value as unknown as TraceEvent[])));
  }

  static async start(page: Page): Promise<MainThreadTrace> {
    const cdp = await page.context().newCDPSession(page);
    const trace = new MainThreadTrace(cdp);
    // The JavaScript's own time by function too: sampled (the trace names only the outermost call).
    await cdp.send('Profiler.enable');
    await cdp.send('Profiler.setSamplingInterval', { interval: 250 });
    await cdp.send('Profiler.start');
    await cdp.send('Tracing.start', { traceConfig: { includedCategories: CATEGORIES }, transferMode: 'ReportEvents' });
    return trace;
  }

  /** Ends the trace; the main thread's tasks from the keydown on, `windowMs` long, one line each. */
  async stop(windowMs: number): Promise<string> {
    const done = new Promise<void>((resolve) => this.cdp.once('Tracing.tracingComplete', () => resolve()));
    await this.cdp.send('Tracing.end');
    await done;
    const { profile } = await this.cdp.send('Profiler.stop');
    await this.cdp.detach();
    return `${describeTasks(this.events, windowMs)}\n  JavaScript by self time (ms): ${describeProfile(profile)}`;
  }
}

function label(e: TraceEvent): string {
  const d = e.args?.data;
  if (e.name === 'FunctionCall' || e.name === 'EvaluateScript') return `${d?.functionName || '(anon)'}@${(d?.url ?? '').split('/').pop()}`;
  if (e.name === 'EventDispatch' || e.name === 'TimerFire') return `${e.name}:${d?.type ?? ''}`;
  return e.name;
}

function describeTasks(events: TraceEvent[], windowMs: number): string {
  const main = events.find((e) => e.ph === 'M' && e.name === 'thread_name' && e.args?.name === 'CrRendererMain');
  if (!main) return 'no main thread in the trace';
  const onMain = events.filter((e) => e.pid === main.pid && e.tid === main.tid && e.ph === 'X' && e.dur !== undefined);
  const key = onMain.find((e) => e.name === 'EventDispatch' && e.args?.data?.type === 'keydown');
  if (!key) return 'no keydown in the trace';
  const from = key.ts - 1000, to = key.ts + windowMs * 1000;
  // Tasks are traced under two names, one inside the other: each kept once, the outermost.
  const tasks = onMain.filter((e) => e.name === 'ThreadControllerImpl::RunTask' || e.name === 'RunTask').sort((a, b) => a.ts - b.ts || b.dur! - a.dur!).filter((t, i, all) => i === 0 || t.ts >= all[i - 1].ts + all[i - 1].dur!).filter((t) => t.ts >= from && t.ts <= to);
  const lines: string[] = [];
  for (const task of tasks) {
    const end = task.ts + task.dur!;
    if (task.dur! < 500) continue;  // under 0.5 ms: not what a reply waits behind
    const inside = onMain.filter((e) => e !== task && e.ts >= task.ts && e.ts + e.dur! <= end);
    // Self time by label: each event's duration less its direct children's (events nest: a stack in start order).
    const self = new Map<string, number>();
    const sorted = [...inside].sort((x, y) => x.ts - y.ts || y.dur! - x.dur!);
    const stack: { e: TraceEvent; children: number }[] = [];
    const close = (entry: { e: TraceEvent; children: number }) => {
      const l = label(entry.e);
      self.set(l, (self.get(l) ?? 0) + Math.max(0, entry.e.dur! - entry.children));
    };
    for (const e of sorted) {
      while (stack.length && stack[stack.length - 1].e.ts + stack[stack.length - 1].e.dur! < e.ts + e.dur!) close(stack.pop()!);
      if (stack.length) stack[stack.length - 1].children += e.dur!;
      stack.push({ e, children: 0 });
    }
    while (stack.length) close(stack.pop()!);
    const top = [...self].filter(([, us]) => us >= 300).sort((a, b) => b[1] - a[1]).slice(0, 6).map(([l, us]) => `${l} ${(us / 1000).toFixed(1)}`);
    const kinds = [...new Set(inside.filter((e) => ['EventDispatch', 'FireAnimationFrame', 'TimerFire', 'FunctionCall', 'Paint', 'Layout', 'UpdateLayoutTree', 'HandlePostMessage'].includes(e.name)).map((e) => e.name === 'EventDispatch' ? `${e.name}:${e.args?.data?.type}` : e.name))].slice(0, 5);
    lines.push(`+${((task.ts - key.ts) / 1000).toFixed(1)} ms ${(task.dur! / 1000).toFixed(1)} ms [${kinds.join(' ')}] ${top.join(', ')}`);
  }
  return lines.join('\n');
}

interface Profile {
  startTime: number;
  endTime: number;
  nodes: { id: number; callFrame: { functionName: string; url: string; lineNumber: number; columnNumber: number }; children?: number[] }[];
  samples?: number[];
  timeDeltas?: number[];
}

/** The profile's functions by self time, with where each is (minified builds: the line and column say which). */
function describeProfile(profile: Profile): string {
  const byId = new Map(profile.nodes.map((n) => [n.id, n]));
  const parent = new Map<number, number>();
  for (const n of profile.nodes) for (const c of n.children ?? []) parent.set(c, n.id);
  const name = (id: number) => {
    const f = byId.get(id)!.callFrame;
    return `${f.functionName || '(anon)'}@${f.url.split('/').pop()}:${f.lineNumber + 1}:${f.columnNumber + 1}`;
  };
  const self = new Map<string, number>();
  const callers = new Map<string, Map<string, number>>();
  const samples = profile.samples ?? [], deltas = profile.timeDeltas ?? [];
  for (let i = 0; i < samples.length; i++) {
    const f = byId.get(samples[i])!.callFrame;
    if (f.functionName === '(idle)' || f.functionName === '(program)') continue;
    const l = name(samples[i]);
    const us = deltas[i + 1] ?? deltas[i] ?? 0;
    self.set(l, (self.get(l) ?? 0) + us);
    // Who called it, three frames up: which code path the time belongs to.
    let up = parent.get(samples[i]);
    const chain: string[] = [];
    for (let d = 0; d < 3 && up !== undefined && byId.get(up)!.callFrame.functionName !== '(root)'; d++, up = parent.get(up)) chain.push(name(up).split('@')[0] + '@' + name(up).split(':').slice(-2).join(':'));
    const c = callers.get(l) ?? new Map<string, number>();
    c.set(chain.join(' < '), (c.get(chain.join(' < ')) ?? 0) + us);
    callers.set(l, c);
  }
  const top = [...self].sort((a, b) => b[1] - a[1]).slice(0, 14);
  return `over ${((profile.endTime - profile.startTime) / 1000).toFixed(0)} ms: ` + top.map(([l, us]) => {
    const via = [...callers.get(l)!].sort((a, b) => b[1] - a[1])[0]?.[0];
    return `${l} ${(us / 1000).toFixed(1)}${via ? ` (from ${via})` : ''}`;
  }).join(', ');
}
