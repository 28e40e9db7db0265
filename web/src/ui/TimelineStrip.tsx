import { TimelinePanel } from './TimelinePanel';

/** The timeline strip under the viewer: frames of the loaded performance, curves, keys and error (TimelinePanel). */
export function TimelineStrip() {
  return <TimelinePanel />;
}
