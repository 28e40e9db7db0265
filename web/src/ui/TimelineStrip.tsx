/** The timeline strip under the viewer: frames of the loaded performance. */
export function TimelineStrip() {
  return (
    <section className="timeline" aria-label="Timeline" data-testid="timeline">
      <span className="muted">No performance loaded — the timeline shows its frames once one is.</span>
    </section>
  );
}
