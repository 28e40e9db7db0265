import { useState, type ReactNode } from 'react';

// Which disclosures the user opened or closed, kept over a reload (localStorage); one that was never touched takes
// its default. Its own small key, like the layout's sizes (store/layout-store.ts).
const STORAGE_KEY = 'glissoir.disclosures.v1';

function storedStates(): Record<string, boolean> {
  try {
    const value: unknown = JSON.parse(globalThis.localStorage?.getItem(STORAGE_KEY) ?? '{}');
    return value && typeof value === 'object' ? (value as Record<string, boolean>) : {};
  } catch {
    return {};
  }
}

function storeState(id: string, open: boolean): void {
  try {
    globalThis.localStorage?.setItem(STORAGE_KEY, JSON.stringify({ ...storedStates(), [id]: open }));
  } catch {
    // storage refused (private mode, quota): the state holds for this session
  }
}

/**
 * A fold's open state, the user's last choice kept over a reload: [open, the <details>' onToggle handler].
 * React sets `open` only when it changes, so a toggle the browser made is taken as it is.
 */
export function useDisclosure(id: string, defaultOpen: boolean): [boolean, (event: { currentTarget: HTMLDetailsElement }) => void] {
  const [open, setOpen] = useState(() => storedStates()[id] ?? defaultOpen);
  const onToggle = (event: { currentTarget: HTMLDetailsElement }) => {
    const now = event.currentTarget.open;
    if (now === open) return;
    setOpen(now);
    storeState(id, now);
  };
  return [open, onToggle];
}

/**
 * A section of the side panel that folds away (issue 31 item 12: the panel was 2,818 px of content at 1280×800):
 * the settings a step rarely needs, closed by default, so the step's own action stays near. A native
 * <details>/<summary>: Tab reaches the summary, Enter opens it, a screen reader says whether it is open. `note` is
 * shown beside the title while closed (what the settings are now), so nothing changed in them goes unseen.
 */
export function Disclosure(props: { id: string; title: string; note?: string; defaultOpen?: boolean; tooltip?: string; className?: string; children: ReactNode }) {
  const { id, title, note, defaultOpen = false, tooltip, className, children } = props;
  const [open, onToggle] = useDisclosure(id, defaultOpen);
  return (
    <details className={`disclosure${className ? ` ${className}` : ''}`} open={open} data-testid={`disclosure-${id}`} onToggle={onToggle}>
      <summary title={tooltip}>
        {title}
        {note && !open && <span className="disclosure-note"> · {note}</span>}
      </summary>
      <div className="disclosure-body">{children}</div>
    </details>
  );
}
