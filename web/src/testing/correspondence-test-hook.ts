// The correspondence part of window.__glissoir (test-hook.ts): numbers the Playwright tests read, and canvas
// positions to click, so a test binds points through the real UI (select a row, click the canvas).
import { correspondenceController } from '../app/correspondence-controller';
import { boundCount } from '../correspondence/map-editor';
import type { VertexRef } from '../domain/correspondence';
import { correspondenceStore } from '../store/correspondence-store';
import { currentPerformance, performanceStore } from '../store/performance-store';

export function correspondenceTestApi() {
  return {
    performance: () => {
      const p = currentPerformance(performanceStore.getState());
      return p ? { source: p.source, points: p.pointNames.length, frames: p.frameCount, layout: p.layout ?? null } : null;
    },
    frame: () => performanceStore.getState().frame,
    setFrame: (frame: number) => performanceStore.getState().setFrame(frame),
    boundCount: () => {
      const map = correspondenceStore.getState().map;
      return map ? boundCount(map) : 0;
    },
    pointCount: () => correspondenceStore.getState().map?.points.length ?? 0,
    selected: () => correspondenceStore.getState().selected,
    binding: (name: string) => correspondenceStore.getState().map?.points.find((p) => p.name === name)?.vertex ?? null,
    suggestionCount: () => correspondenceStore.getState().suggestion?.bindings.length ?? 0,
    /** Canvas pixel (CSS, from the canvas' top-left) where a click binds exactly this vertex, or null. */
    clickPointFor: (ref: VertexRef) => correspondenceController.clickPointFor(ref),
    /** Canvas pixel of a tracked point as drawn now. */
    pointCanvasPosition: (name: string) => correspondenceController.pointCanvasPosition(name),
    /** Milliseconds from the first binding click to a full map, or null while not full. */
    clickToFullMs: () => {
      const { firstClick, full } = correspondenceController.timing;
      return firstClick !== null && full !== null ? full - firstClick : null;
    },
    resetTiming: () => correspondenceController.resetTiming(),
    /** Distance in rig units between the vertex a point is bound to and another vertex (null if either is missing). */
    distanceToVertex: (name: string, ref: VertexRef) => {
      const bound = correspondenceStore.getState().map?.points.find((p) => p.name === name)?.vertex;
      const rig = correspondenceController.rig;
      const a = bound && rig?.worldPosition(bound);
      const b = rig?.worldPosition(ref);
      return a && b ? a.distanceTo(b) : null;
    },
  };
}
