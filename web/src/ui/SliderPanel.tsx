import { useMemo, useState } from 'react';
import { useStore } from 'zustand';
import { slidersStore, type SliderInfo } from '../store/sliders-store';
import { timelineStore } from '../store/timeline-store';
import { shownSliders } from './corrections-shown';
import './SliderPanel.css';

const NO_NAMES: string[] = [];
/** The sliders the last solve's map barely sees (held near rest), by name; none before a solve. */
const unseenOf = (s: ReturnType<typeof timelineStore.getState>) => (s.solve.state === 'done' ? (s.solve.summary.unseenSliders ?? NO_NAMES) : NO_NAMES);

function SliderRow({ index, slider, unseen }: { index: number; slider: SliderInfo; unseen: boolean }) {
  const value = useStore(slidersStore, (s) => s.values[index] ?? slider.rest);
  // Posed by the artist and not keyed: kept over frame steps until keyed or discarded (playback-driver.ts). A key's
  // taking it shows with the key's re-blend (corrections-shown.ts).
  const unkeyed = useStore(shownSliders, (s) => s.unkeyed.includes(index));
  const id = `slider-${index}`;
  const step = (slider.max - slider.min) / 1000;
  return (
    <div className={`slider-row${value === slider.rest ? '' : ' moved'}${unkeyed ? ' unkeyed' : ''}`} data-testid="slider-row" data-slider={slider.name} data-unkeyed={unkeyed || undefined}>
      <label htmlFor={id} title={`${slider.name}: ${slider.min} … ${slider.max}, states ${slider.states.join(', ')}; double-click to reset`}>
        {unseen && (
          <span className="slider-unseen" data-testid="slider-unseen" title="the tracked points barely move when this slider moves; it is held near rest">
            not seen
          </span>
        )}
        {slider.name}
        {unkeyed && (
          <span className="slider-unkeyed" title="posed and not keyed: K keys it, discard (or revert sliders) puts the curves back">
            {' '}unkeyed
          </span>
        )}
        {(slider.min !== 0 || slider.max !== 1) && <span className="slider-range"> {slider.min}…{slider.max}</span>}
      </label>
      <input
        id={id}
        type="range"
        min={slider.min}
        max={slider.max}
        step={step}
        value={value}
        list={slider.states.length > 2 ? `${id}-states` : undefined}
        onChange={(event) => slidersStore.getState().setValue(index, Number(event.target.value))}
        onDoubleClick={() => slidersStore.getState().setValue(index, slider.rest)}
      />
      {slider.states.length > 2 && (
        <datalist id={`${id}-states`}>
          {slider.states.map((s) => (
            <option key={s} value={s} />
          ))}
        </datalist>
      )}
      <output htmlFor={id}>{value.toFixed(2)}</output>
    </div>
  );
}

/** Side panel: the loaded rig's sliders grouped by zone, searchable, driving the rig live; reset to neutral. */
export function SliderPanel() {
  const sliders = useStore(slidersStore, (s) => s.sliders);
  const [query, setQuery] = useState('');
  const unseenNames = useStore(timelineStore, unseenOf);
  const unseen = useMemo(() => new Set(unseenNames), [unseenNames]);
  const zones = useMemo(() => {
    const needle = query.trim().toLowerCase();
    const groups = new Map<string, { index: number; slider: SliderInfo }[]>();
    sliders.forEach((slider, index) => {
      if (slider.hidden || (needle && !slider.name.toLowerCase().includes(needle))) return;
      const list = groups.get(slider.zone) ?? [];
      list.push({ index, slider });
      groups.set(slider.zone, list);
    });
    return [...groups.entries()];
  }, [sliders, query]);
  const hidden = sliders.filter((s) => s.hidden).length;
  // The zones start folded (issue 31 item 12: 52 sliders open were 1,150 px of the side panel); a search opens every
  // zone it matches, and a zone holding an unkeyed pose says so on its fold.
  const [opened, setOpened] = useState<ReadonlySet<string>>(() => new Set());
  const searching = query.trim() !== '';
  const unkeyed = useStore(shownSliders, (s) => s.unkeyed);

  return (
    <section className="panel" aria-label="Sliders" data-testid="slider-panel">
      <h2>
        Sliders ({sliders.length - hidden}
        {hidden > 0 ? `, ${hidden} hidden` : ''})
      </h2>
      <div className="slider-panel-tools">
        <input type="search" placeholder="Search sliders" value={query} onChange={(e) => setQuery(e.target.value)} data-testid="slider-search" />
        <button type="button" onClick={() => slidersStore.getState().reset()} data-testid="slider-reset" title="Every slider back to its rest value">
          Reset
        </button>
      </div>
      {sliders.length === 0 && <p className="muted">No sliders: load a rig.</p>}
      {sliders.length > 0 && zones.length === 0 && <p className="muted">No slider matches “{query}”.</p>}
      {zones.map(([zone, rows]) => (
        <details
          className="slider-zone"
          key={zone}
          open={searching || opened.has(zone)}
          onToggle={(e) => {
            const open = (e.currentTarget as HTMLDetailsElement).open;
            if (searching || open === opened.has(zone)) return;
            const next = new Set(opened);
            if (open) next.add(zone);
            else next.delete(zone);
            setOpened(next);
          }}
          data-testid="slider-zone"
          data-zone={zone}
        >
          <summary>
            {zone} ({rows.length})
            {rows.some((r) => unkeyed.includes(r.index)) && <span className="slider-unkeyed"> · unkeyed</span>}
          </summary>
          {rows.map(({ index, slider }) => (
            <SliderRow key={`${slider.name}-${index}`} index={index} slider={slider} unseen={unseen.has(slider.name)} />
          ))}
        </details>
      ))}
    </section>
  );
}
