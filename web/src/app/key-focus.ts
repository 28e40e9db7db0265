// What has the keyboard focus when a shortcut is pressed: a text field the user types in (its keys are its own), or
// anything else — a slider, a select, a button, nothing — where the app's keys (transport, K, F) act on the app, not
// on that control (an animator's arrows step the frame whatever was touched last).
export function focusKind(target: EventTarget | null): 'text' | 'other' {
  const element = target as HTMLElement | null;
  if (!element || !element.tagName) return 'other';
  if (element.isContentEditable || element.tagName === 'TEXTAREA') return 'text';
  if (element.tagName !== 'INPUT') return 'other';
  const type = (element as HTMLInputElement).type;
  return type === 'range' || type === 'checkbox' || type === 'button' || type === 'radio' || type === 'color' || type === 'file' ? 'other' : 'text';
}

let pointerOverView: () => boolean = () => false;

/** The 3D view says whether the pointer is over it (app-controller.ts attaches it; null when it goes). */
export function setPointerOverView(query: (() => boolean) | null): void {
  pointerOverView = query ?? (() => false);
}

/**
 * Home acts on the region under the pointer, as in Blender: over the 3D view it resets the view, anywhere else it
 * goes to the take's first frame (End always goes to the last).
 */
export function homeResetsView(): boolean {
  return pointerOverView();
}
