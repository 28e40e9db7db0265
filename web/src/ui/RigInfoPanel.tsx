import { useAppStore } from './use-app-store';

/** Side panel: what the loaded rig holds, and any note from loading it (dropped textures). */
export function RigInfoPanel() {
  const rig = useAppStore((s) => s.rig);
  const summary = rig.state === 'loaded' ? rig.rig : rig.state === 'error' ? rig.previous : null;
  return (
    <section className="panel" aria-label="Rig">
      <h2>Rig</h2>
      {rig.state === 'error' && (
        <p className="error" role="alert" data-testid="rig-error">
          {rig.message}
          {rig.previous ? ` — keeping ${rig.previous.name}` : ''}
        </p>
      )}
      {summary ? (
        <dl className="facts" data-testid="rig-facts">
          <dt>File</dt>
          <dd>{summary.name}</dd>
          <dt>Meshes</dt>
          <dd>{summary.meshes}</dd>
          <dt>Vertices</dt>
          <dd>{summary.vertices}</dd>
          <dt>Morph targets</dt>
          <dd>{summary.morphTargets}</dd>
          <dt>Joints</dt>
          <dd>{summary.joints}</dd>
        </dl>
      ) : (
        <p className="muted">{rig.state === 'loading' ? `Loading ${rig.name}…` : 'No rig loaded.'}</p>
      )}
      {rig.state === 'loaded' && rig.notes.map((note) => <p className="muted" key={note}>{note}</p>)}
    </section>
  );
}
