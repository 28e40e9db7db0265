import { useEffect, useState } from 'react';
import { focusKind } from '../app/key-focus';
import { useEscapeKey } from './use-escape-key';

/** Every key and mouse gesture the app answers to, in one place (docs/tutorial.md, "Keyboard", says the same). */
const SHORTCUTS: [string, string][] = [
  ['Space', 'play / pause'],
  ['← / →  (Shift: 10)', 'step a frame (ten frames)'],
  ['Home / End', 'first / last frame (Home over the 3D view: reset the view to the front)'],
  ['K', 'set a correction key at this frame from the sliders'],
  ['Ctrl+Z / Ctrl+Shift+Z', 'undo / redo any edit (the top bar says which)'],
  ['F', 'frame the face and the tracked points, keeping the angle you orbited to'],
  ['P', 'show / hide the tracked points and bindings over the rig'],
  ['B, Esc', 'correspondence: bind mode on / off (Alt+click binds once)'],
  ['Delete', 'unbind the selected point'],
  ['drag in the curves', 'scrub; right drag or Alt+drag pans; wheel zooms time, Shift+wheel zooms values'],
  ['drag a key ◆', 'move the key to another frame'],
  ['double-click a curve', 'show it alone (again: all back); S beside a slider does the same'],
  ['double-click a key ◆', 'jump to its frame'],
  ['?', 'this help'],
];

/** The shortcuts overlay: "?" (or the transport's ? button) opens it, Esc or ? closes it. */
export function ShortcutsHelp() {
  const [open, setOpen] = useState(false);
  useEffect(() => {
    const onKey = (event: KeyboardEvent) => {
      if (event.key !== '?' || event.ctrlKey || event.metaKey || event.altKey || focusKind(event.target) === 'text') return;
      event.preventDefault();
      setOpen((o) => !o);
    };
    const onAsk = () => setOpen(true);
    window.addEventListener('keydown', onKey);
    window.addEventListener('glissoir:help', onAsk);
    return () => {
      window.removeEventListener('keydown', onKey);
      window.removeEventListener('glissoir:help', onAsk);
    };
  }, []);
  useEscapeKey(open, () => setOpen(false));
  if (!open) return null;
  return (
    <div className="dialog-backdrop" data-testid="shortcuts-help" onClick={() => setOpen(false)}>
      <div className="dialog shortcuts" role="dialog" aria-modal="true" aria-label="Keys and gestures" onClick={(e) => e.stopPropagation()}>
        <h2>Keys and gestures</h2>
        <table>
          <tbody>
            {SHORTCUTS.map(([key, what]) => (
              <tr key={key}>
                <th>{key}</th>
                <td>{what}</td>
              </tr>
            ))}
          </tbody>
        </table>
        <div className="dialog-buttons">
          <button type="button" onClick={() => setOpen(false)}>
            Close
          </button>
        </div>
      </div>
    </div>
  );
}

/** Opens the overlay from a button. */
export function openShortcutsHelp(): void {
  window.dispatchEvent(new Event('glissoir:help'));
}
