import { useRef, type KeyboardEvent, type PointerEvent } from 'react';
import { useStore } from 'zustand';
import { LAYOUT_LIMITS, layoutStore, type LayoutSizes } from '../store/layout-store';

/**
 * A handle between two panels that resizes one of them: drag it, or focus it and use the arrow keys (Shift: larger
 * steps); a double-click puts the default size back. `grow` says which way the size grows with the pointer
 * (-1: the side panel grows as the handle moves left; the curve editor as it moves up).
 */
export function Splitter({ size, orientation, grow, label }: { size: keyof LayoutSizes; orientation: 'vertical' | 'horizontal'; grow: -1 | 1; label: string }) {
  const value = useStore(layoutStore, (s) => s[size]);
  const drag = useRef<{ start: number; from: number } | null>(null);
  const axis = (e: { clientX: number; clientY: number }) => (orientation === 'vertical' ? e.clientX : e.clientY);
  const down = (e: PointerEvent<HTMLDivElement>) => {
    e.currentTarget.setPointerCapture(e.pointerId);
    drag.current = { start: axis(e), from: layoutStore.getState()[size] };
    e.preventDefault();
  };
  const move = (e: PointerEvent<HTMLDivElement>) => {
    if (!drag.current) return;
    layoutStore.getState().set({ [size]: drag.current.from + grow * (axis(e) - drag.current.start) });
  };
  const up = () => {
    drag.current = null;
  };
  const key = (e: KeyboardEvent<HTMLDivElement>) => {
    const step = e.shiftKey ? 64 : 16;
    const keys: Record<string, number> = orientation === 'vertical' ? { ArrowLeft: -1, ArrowRight: 1 } : { ArrowUp: -1, ArrowDown: 1 };
    const dir = keys[e.key];
    if (!dir) return;
    e.preventDefault();
    e.stopPropagation(); // the arrows step the frame elsewhere: here they move the handle
    layoutStore.getState().set({ [size]: layoutStore.getState()[size] + grow * dir * step });
  };
  const [lo, hi] = LAYOUT_LIMITS[size];
  return (
    <div
      className={`splitter splitter-${orientation}`}
      role="separator"
      aria-orientation={orientation}
      aria-label={label}
      aria-valuemin={lo}
      aria-valuemax={hi}
      aria-valuenow={value}
      tabIndex={0}
      title={`${label}: drag to resize, double-click for the default size`}
      onPointerDown={down}
      onPointerMove={move}
      onPointerUp={up}
      onPointerCancel={up}
      onDoubleClick={() => layoutStore.getState().reset(size)}
      onKeyDown={key}
      data-testid={`splitter-${size}`}
    />
  );
}
