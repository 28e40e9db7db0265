// The newest problems, in full, where the user looks (ui/NoticeBar.tsx): every part of the app that can refuse
// something (a rig, a take, a project, a video, a solve) reports here, and its notice goes away when that part is
// fine again (the next load of that kind worked) or when the user dismisses it. Framework-free.
import { createStore } from 'zustand/vanilla';
import { projectStore } from '../project/project-store';
import { appStore } from './app-store';
import { currentPerformance, performanceStore } from './performance-store';
import { timelineStore } from './timeline-store';
import { videoStore } from './video-store';

export type NoticeSource = 'rig' | 'performance' | 'project' | 'video' | 'solve' | 'autosave';

export interface Notice {
  id: number;
  source: NoticeSource;
  text: string;
}

export interface NoticeState {
  /** Newest first. */
  notices: Notice[];
}

export const noticeStore = createStore<NoticeState>()(() => ({ notices: [] }));
let nextId = 1;

/** Shows `text` as the newest notice of `source` (one per source: a newer one replaces it). */
export function report(source: NoticeSource, text: string): void {
  const rest = noticeStore.getState().notices.filter((n) => n.source !== source);
  noticeStore.setState({ notices: [{ id: nextId++, source, text }, ...rest].slice(0, 8) });
}

/** That part is fine again: its notice goes. */
export function resolve(source: NoticeSource): void {
  const notices = noticeStore.getState().notices;
  if (notices.some((n) => n.source === source)) noticeStore.setState({ notices: notices.filter((n) => n.source !== source) });
}

export function dismiss(id: number): void {
  noticeStore.setState({ notices: noticeStore.getState().notices.filter((n) => n.id !== id) });
}

let started = false;

/** Follows the stores that can refuse something (once). */
export function startNotices(): void {
  if (started) return;
  started = true;
  appStore.subscribe((s, p) => {
    if (s.rig === p.rig) return;
    if (s.rig.state === 'error') report('rig', `${s.rig.message}${s.rig.previous ? ` — kept ${s.rig.previous.name}` : ''}`);
    else if (s.rig.state === 'loaded') resolve('rig');
  });
  performanceStore.subscribe((s, p) => {
    if (s.status === p.status) return;
    if (s.status.state === 'error') report('performance', `${s.status.message} — ${s.status.previous ? `kept ${s.status.previous.source}` : 'no performance loaded'}`);
    else if (s.status.state === 'loaded' && currentPerformance(s) !== currentPerformance(p)) resolve('performance');
  });
  projectStore.subscribe((s, p) => {
    if (s.message === p.message) return;
    if (s.message?.kind === 'error') report('project', s.message.text);
  });
  // What the autosave could not keep (the browser's storage full: issue 31 item 14) is said where the user looks,
  // not only in the project panel's status line; it goes once everything is saved again.
  projectStore.subscribe((s, p) => {
    if (s.autosave === p.autosave) return;
    const before = p.autosave.state === 'error' ? p.autosave.message : null;
    if (s.autosave.state === 'error' && s.autosave.message !== before) report('autosave', s.autosave.message);
    else if (s.autosave.state === 'saved') resolve('autosave');
  });
  videoStore.subscribe((s, p) => {
    if (s.message === p.message) return;
    if (s.message?.kind === 'error') report('video', s.message.text);
    else if (s.message?.kind === 'info') resolve('video');
  });
  timelineStore.subscribe((s, p) => {
    if (s.solve === p.solve) return;
    if (s.solve.state === 'error') report('solve', `solve: ${s.solve.message}`);
    else if (s.solve.state === 'done') resolve('solve');
  });
}
