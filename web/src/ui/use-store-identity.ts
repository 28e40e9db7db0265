// A store's large objects (the take's curves and solve: 5,220 × 52 doubles each, 2.2 MB) seen by React through a
// number, not the object. A component subscribed to the object itself keeps it in its hook state, and React's
// alternate fiber keeps the previous render's until the component renders again: one superseded generation of the
// curves held for nothing (4.5 MB of the soak's heap, docs/corrections.md). Subscribed to `identityOf(s.curves)`
// instead, it renders when the curves are replaced and reads them from the store with getState() (never into a
// variable a closure of the render captures: every closure of a render shares one scope).

const ids = new WeakMap<object, number>();
let next = 1;

/** A number for an object's identity (0 for none): a new object, a new number; the object is not kept alive. */
export function identityOf(value: object | null | undefined): number {
  if (!value) return 0;
  let id = ids.get(value);
  if (id === undefined) {
    id = next++;
    ids.set(value, id);
  }
  return id;
}
