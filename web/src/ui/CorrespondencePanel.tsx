import { useMemo, useRef, useState, type ChangeEvent } from 'react';
import { useStore } from 'zustand';
import { correspondenceController } from '../app/correspondence-controller';
import { findLayout } from '../correspondence/layouts';
import { boundCount } from '../correspondence/map-editor';
import { correspondenceStore } from '../store/correspondence-store';
import { zoneColor } from '../viewer/point-cloud';
import { Disclosure } from './Disclosure';
import './CorrespondencePanel.css';

const hex = (c: number) => `#${c.toString(16).padStart(6, '0')}`;

/** The correspondence editor: tracked points by zone in the thesis' picking order, binding status and actions. */
export function CorrespondencePanel() {
  const map = useStore(correspondenceStore, (s) => s.map);
  const selected = useStore(correspondenceStore, (s) => s.selected);
  const hovered = useStore(correspondenceStore, (s) => s.hovered);
  const suggestion = useStore(correspondenceStore, (s) => s.suggestion);
  const message = useStore(correspondenceStore, (s) => s.message);
  const placement = useStore(correspondenceStore, (s) => s.placement);
  const bindMode = useStore(correspondenceStore, (s) => s.bindMode);
  const allLinks = useStore(correspondenceStore, (s) => s.allLinks);
  const [newZone, setNewZone] = useState('');
  const [renaming, setRenaming] = useState<{ id: string; label: string } | null>(null);
  const fileInput = useRef<HTMLInputElement>(null);

  const sequence = useMemo(() => (map ? correspondenceController.pickingSequence(map) : []), [map]);
  if (!map) {
    return (
      <section className="panel correspondence" data-testid="correspondence-panel">
        <h2>Correspondence</h2>
        <p className="muted">Load a performance to bind its tracked points to the rig.</p>
      </section>
    );
  }
  const bound = boundCount(map);
  const proposed = new Map((suggestion?.bindings ?? []).map((b) => [b.name, b]));
  const layout = findLayout(map.points.map((p) => p.name), map.layout);
  const anchors = correspondenceController.anchorsToBindFirst(map);
  const byName = new Map(map.points.map((p) => [p.name, p]));
  const store = correspondenceStore.getState();

  const save = () => {
    const file = correspondenceController.mapFile();
    if (!file) return;
    const url = URL.createObjectURL(new Blob([file.text], { type: 'application/json' }));
    const a = document.createElement('a');
    a.href = url;
    a.download = file.name;
    a.click();
    setTimeout(() => URL.revokeObjectURL(url), 1000);
  };
  const load = async (event: ChangeEvent<HTMLInputElement>) => {
    const file = event.target.files?.[0];
    event.target.value = '';
    if (file) correspondenceController.applyMapText(await file.text(), file.name);
  };

  return (
    <section className="panel correspondence" data-testid="correspondence-panel">
      <h2>Correspondence</h2>
      <div className="corr-summary">
        <span data-testid="bound-count">
          {bound} / {map.points.length} bound
        </span>
        {layout && <span className="muted"> · {layout.label}</span>}
      </div>
      <div className="corr-actions">
        <button data-testid="auto-suggest" disabled={bound < correspondenceController.minAnchors || bound === map.points.length} onClick={() => void correspondenceController.autoSuggest()} title={`needs ${correspondenceController.minAnchors} bound points`}>
          Auto-suggest
        </button>
        {suggestion && (
          <>
            <button data-testid="accept-suggestions" className="primary" onClick={() => correspondenceController.acceptSuggestion()}>
              Accept {suggestion.bindings.length}
            </button>
            <button onClick={() => store.setSuggestion(null)}>Dismiss</button>
          </>
        )}
        <button data-testid="save-map" onClick={save}>
          Save map
        </button>
        <button data-testid="load-map" onClick={() => fileInput.current?.click()}>
          Load map…
        </button>
        <input ref={fileInput} type="file" accept=".json" hidden onChange={(e) => void load(e)} data-testid="map-file-input" />
        <button onClick={() => correspondenceController.clearMap()} data-testid="clear-map">
          Clear
        </button>
        <button
          className={bindMode ? 'primary' : undefined}
          aria-pressed={bindMode}
          onClick={() => store.setBindMode(!bindMode)}
          title="Bind mode (B): a click on the rig binds the selected point, then the next one is selected; Esc leaves it. Out of it a click on the face only orbits (Alt+click binds once)."
          data-testid="bind-mode"
        >
          {bindMode ? 'Binding… (Esc)' : 'Bind (B)'}
        </button>
      </div>
      <div className="corr-view">
        <label>
          <input type="radio" checked={placement === 'beside'} onChange={() => store.setPlacement('beside')} /> points beside
        </label>
        <label>
          <input type="radio" checked={placement === 'over'} onChange={() => store.setPlacement('over')} data-testid="placement-over" /> over the face
        </label>
        <label>
          <input type="checkbox" checked={allLinks} onChange={(e) => store.setAllLinks(e.target.checked)} data-testid="all-links" /> all links
        </label>
      </div>
      {message && (
        <p className={message.kind === 'error' ? 'error' : 'muted'} data-testid="correspondence-message" title={message.detail}>
          {message.text}
        </p>
      )}
      {/* How to bind, while there is binding to do (issue 31 item 12: with every point bound it was the panel's longest part). */}
      {(bound < map.points.length || bindMode || selected) && (
        <p className="muted corr-help" data-testid="correspondence-help">
          {bindMode
            ? selected
              ? `Bind mode: click the rig where ${selected} goes (Esc: leave bind mode, Delete: unbind).`
              : 'Bind mode: select a point (list or cloud), then click the rig where it goes.'
            : selected
              ? `${selected} selected. Press Bind (B) and click the rig where it goes, or Alt+click; Delete unbinds.`
              : 'Select a point (list or cloud), press Bind (B), then click the rig where it goes.'}{' '}
          Order: clockwise in closed zones, top to bottom then left to right in open ones.
          {bound < correspondenceController.minAnchors && anchors.length > 0 && (
            <>
              {' '}Bind first{layout ? '' : ' (suggested from where the points are)'}:{' '}
              {anchors.map(({ name, label }, k) => (
                <button
                  key={name}
                  className="link"
                  onClick={() => {
                    // Choosing an anchor to bind is asking to bind it: bind mode on.
                    store.select(name);
                    store.setBindMode(true);
                  }}
                  data-testid={`anchor-${name}`}
                >
                  {name} ({label}){k < anchors.length - 1 ? ',' : ''}
                </button>
              ))}
            </>
          )}
        </p>
      )}
      {/* The points zone by zone: open while points are left to bind, folded once all are (each state its own default). */}
      <Disclosure
        id={bound < map.points.length ? 'correspondence-zones-binding' : 'correspondence-zones-bound'}
        key={bound < map.points.length ? 'binding' : 'bound'}
        title={`points by zone (${map.zones.length})`}
        defaultOpen={bound < map.points.length}
        tooltip="The tracked points in the thesis' picking order, zone by zone: select, move to another zone, rename a zone (double-click), add one"
      >
        <div className="zones">
          {map.zones.map((zone) => {
            const names = sequence.filter((n) => byName.get(n)?.zone === zone.id);
            const zoneBound = names.filter((n) => byName.get(n)?.vertex).length;
            return (
              <details key={zone.id} className="zone" open={names.includes(selected ?? '')} data-testid={`zone-${zone.id}`}>
                <summary>
                  <span className="swatch" style={{ background: hex(zoneColor(zone.id)) }} />
                  {renaming?.id === zone.id ? (
                    <input
                      autoFocus
                      value={renaming.label}
                      onChange={(e) => setRenaming({ id: zone.id, label: e.target.value })}
                      onBlur={() => {
                        correspondenceController.renameZone(zone.id, renaming.label.trim() || zone.label);
                        setRenaming(null);
                      }}
                      onKeyDown={(e) => e.key === 'Enter' && (e.target as HTMLInputElement).blur()}
                      data-testid={`rename-${zone.id}`}
                    />
                  ) : (
                    <span onDoubleClick={() => setRenaming({ id: zone.id, label: zone.label })} title="double-click to rename">
                      {zone.label}
                    </span>
                  )}
                  <span className="muted">
                    {' '}
                    {zone.closed ? '⟳' : '↓→'} {zoneBound}/{names.length}
                  </span>
                </summary>
                <ol className="points">
                  {names.map((name) => {
                    const point = byName.get(name)!;
                    const proposal = proposed.get(name);
                    return (
                      <li
                        key={name}
                        className={`${name === selected ? 'selected' : ''} ${name === hovered ? 'hovered' : ''}`}
                        onClick={() => store.select(name === selected ? null : name)}
                        data-testid={`point-row-${name}`}
                      >
                        <span className="point-name">{name}</span>
                        <span className="point-vertex">
                          {point.vertex ? `${point.vertex.mesh}/${point.vertex.primitive}/${point.vertex.vertex}` : proposal ? <em>→ {proposal.vertex.vertex}?</em> : '—'}
                        </span>
                        {point.vertex && (
                          <button
                            className="link"
                            title="unbind"
                            onClick={(e) => {
                              e.stopPropagation();
                              correspondenceController.unbind(name);
                            }}
                          >
                            ×
                          </button>
                        )}
                        {name === selected && (
                          <select value={point.zone} onClick={(e) => e.stopPropagation()} onChange={(e) => correspondenceController.movePoint(name, e.target.value)} title="move to zone">
                            {map.zones.map((z) => (
                              <option key={z.id} value={z.id}>
                                {z.label}
                              </option>
                            ))}
                          </select>
                        )}
                      </li>
                    );
                  })}
                </ol>
              </details>
            );
          })}
        </div>
        <form
          className="add-zone"
          onSubmit={(e) => {
            e.preventDefault();
            if (newZone.trim()) correspondenceController.addZone(newZone.trim(), false);
            setNewZone('');
          }}
        >
          <input value={newZone} onChange={(e) => setNewZone(e.target.value)} placeholder="new zone" data-testid="new-zone-name" />
          <button type="submit">Add zone</button>
        </form>
      </Disclosure>
    </section>
  );
}
