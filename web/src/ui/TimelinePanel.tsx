import { useEffect } from 'react';
import { useStore } from 'zustand';
import { timelineStore } from '../store/timeline-store';
import { startFitOverlay } from '../timeline/fit-overlay-controller';
import { startCorrectionSync } from '../timeline/solve-controller';
import { handleTimelineKey, startTimeline } from '../timeline/timeline-controller';
import { CurveEditor, CurveSliderList } from './CurveEditor';
import { TimelineTransport } from './TimelineTransport';
import './Timeline.css';

/** The timeline: transport, slider list and curve editor with keys and error strip; keyboard shortcuts. */
export function TimelinePanel() {
  const take = useStore(timelineStore, (s) => s.take);
  useEffect(() => {
    startTimeline();
    startCorrectionSync();
    startFitOverlay();
    const onKey = (event: KeyboardEvent) => handleTimelineKey(event);
    window.addEventListener('keydown', onKey);
    return () => window.removeEventListener('keydown', onKey);
  }, []);
  if (!take) {
    return (
      <section className="timeline" aria-label="Timeline" data-testid="timeline">
        <span className="muted">No performance loaded — the timeline shows its frames once one is.</span>
      </section>
    );
  }
  return (
    <section className="timeline timeline-full" aria-label="Timeline" data-testid="timeline">
      <TimelineTransport />
      <div className="timeline-body">
        <CurveSliderList />
        <CurveEditor />
      </div>
    </section>
  );
}
