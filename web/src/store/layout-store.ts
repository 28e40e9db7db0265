// The workspace's sizes the user drags (framework-free zustand store): the side panel's width and the curve
// editor's height, kept in localStorage so a reload keeps them, clamped so no panel can be dragged away.
import { createStore } from 'zustand/vanilla';

export const LAYOUT_DEFAULTS = { sideWidth: 320, plotHeight: 210 } as const;
export const LAYOUT_LIMITS = { sideWidth: [260, 720], plotHeight: [110, 520] } as const;
const STORAGE_KEY = 'glissoir.layout.v1';

export type LayoutSizes = { sideWidth: number; plotHeight: number };

export interface LayoutState extends LayoutSizes {
  set(partial: Partial<LayoutSizes>): void;
  reset(which: keyof LayoutSizes): void;
}

/** Sizes within their limits (and a number: a stored value edited by hand falls back to the default). */
export function clampLayout(sizes: Partial<Record<keyof LayoutSizes, unknown>>): LayoutSizes {
  const one = (key: keyof LayoutSizes) => {
    const v = sizes[key];
    const [lo, hi] = LAYOUT_LIMITS[key];
    return typeof v === 'number' && Number.isFinite(v) ? Math.round(Math.min(hi, Math.max(lo, v))) : LAYOUT_DEFAULTS[key];
  };
  return { sideWidth: one('sideWidth'), plotHeight: one('plotHeight') };
}

function stored(): LayoutSizes {
  try {
    return clampLayout(JSON.parse(globalThis.localStorage?.getItem(STORAGE_KEY) ?? '{}') as Record<string, unknown>);
  } catch {
    return { ...LAYOUT_DEFAULTS };
  }
}

function save(sizes: LayoutSizes): void {
  try {
    globalThis.localStorage?.setItem(STORAGE_KEY, JSON.stringify(sizes));
  } catch {
    // storage refused (private mode, quota): the sizes hold for this session
  }
}

export const layoutStore = createStore<LayoutState>()((set, get) => ({
  ...stored(),
  set: (partial) => {
    const next = clampLayout({ ...get(), ...partial });
    set(next);
    save(next);
  },
  reset: (which) => get().set({ [which]: LAYOUT_DEFAULTS[which] }),
}));
