// The loaded rig's sliders and their current values, framework-free (zustand vanilla) so that the viewer's render
// loop, the test hook and React all read the same values. Values change at human speed (a drag, a playback tick):
// the viewer applies them to the three.js scene in its render loop, not through React renders.
import { createStore } from 'zustand/vanilla';

export interface SliderInfo {
  name: string;
  zone: string;
  min: number;
  max: number;
  rest: number;
  states: number[];
  hidden: boolean;
}

export interface SlidersState {
  /** The rig these sliders belong to (file name), null before any rig. */
  rigName: string | null;
  sliders: SliderInfo[];
  /** Current value of each slider, in rig.sliders order. A new array on every change. */
  values: Float64Array;
  /** Sliders (indices) holding a pose the artist made and did not key (timeline/playback-driver.ts): the cue. */
  unkeyed: number[];
  setUnkeyed(sliders: number[]): void;
  setRig(rigName: string, sliders: SliderInfo[]): void;
  setValue(index: number, value: number): void;
  /** Sets every value at once (e.g. a frame of solved curves), in rig.sliders order. */
  setValues(values: ArrayLike<number>): void;
  /** Every slider back to its rest value (the neutral face). */
  reset(): void;
}

const clamp = (s: SliderInfo, v: number) => Math.min(s.max, Math.max(s.min, v));

export const slidersStore = createStore<SlidersState>()((set, get) => ({
  rigName: null,
  sliders: [],
  values: new Float64Array(0),
  unkeyed: [],
  setUnkeyed: (unkeyed) => set({ unkeyed }),
  setRig: (rigName, sliders) => set({ rigName, sliders, values: Float64Array.from(sliders, (s) => s.rest), unkeyed: [] }),
  setValue: (index, value) => {
    const { sliders, values } = get();
    if (index < 0 || index >= sliders.length || !Number.isFinite(value)) return;
    const next = Float64Array.from(values);
    next[index] = clamp(sliders[index], value);
    set({ values: next });
  },
  setValues: (values) => {
    const { sliders } = get();
    if (values.length !== sliders.length) throw new Error(`setValues: ${values.length} values for ${sliders.length} sliders`);
    set({ values: Float64Array.from(sliders, (s, j) => clamp(s, values[j])) });
  },
  reset: () => set({ values: Float64Array.from(get().sliders, (s) => s.rest) }),
}));
