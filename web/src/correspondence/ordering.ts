// The thesis' picking order inside a zone (§3.2, p. 709–711 of the seed text): "clockwise if the zone is cyclic
// (eyes, mouth, brows), top to bottom and left to right otherwise (forehead, chin, nose)". Free of React/three.js.
//
// Positions are the performance's neutral, Y up, face toward +Z, so the viewer in front of the face sees +X on its
// right. "Clockwise" and "left" are as that viewer sees them. Choices the thesis leaves open, made here:
// - a closed loop starts at its leftmost point and goes clockwise, i.e. over the top first;
// - an open zone is read like text: rows from the top, each row from the left; two points share a row when their
//   heights differ by less than ROW_TOLERANCE of the zone's size.

export const ROW_TOLERANCE = 0.12;

export interface OrderedPoint {
  /** Index of the point in the performance. */
  point: number;
  x: number;
  y: number;
}

/** The zone's points in picking order. Points without a position (NaN) go last, in their given order. */
export function pickingOrder(points: OrderedPoint[], closed: boolean): number[] {
  const known = points.filter((p) => Number.isFinite(p.x) && Number.isFinite(p.y));
  const unknown = points.filter((p) => !(Number.isFinite(p.x) && Number.isFinite(p.y)));
  const ordered = closed ? clockwise(known) : readingOrder(known);
  return [...ordered, ...unknown].map((p) => p.point);
}

function clockwise(points: OrderedPoint[]): OrderedPoint[] {
  if (points.length === 0) return [];
  const cx = points.reduce((s, p) => s + p.x, 0) / points.length;
  const cy = points.reduce((s, p) => s + p.y, 0) / points.length;
  // Clockwise on screen = decreasing angle; measured from the left (angle π) so the loop starts at the left.
  const key = (p: OrderedPoint) => {
    const fromLeft = Math.PI - Math.atan2(p.y - cy, p.x - cx); // 0 at the left, growing clockwise
    return ((fromLeft % (2 * Math.PI)) + 2 * Math.PI) % (2 * Math.PI);
  };
  return [...points].sort((a, b) => key(a) - key(b));
}

function readingOrder(points: OrderedPoint[]): OrderedPoint[] {
  if (points.length === 0) return [];
  const xs = points.map((p) => p.x);
  const ys = points.map((p) => p.y);
  const size = Math.max(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys));
  const tolerance = size * ROW_TOLERANCE;
  const byHeight = [...points].sort((a, b) => b.y - a.y);
  const rows: OrderedPoint[][] = [];
  for (const p of byHeight) {
    const row = rows[rows.length - 1];
    if (row && row[0].y - p.y < tolerance) row.push(p);
    else rows.push([p]);
  }
  return rows.flatMap((row) => row.sort((a, b) => a.x - b.x));
}

/**
 * The point bind mode selects for the next click (issue 31 item 9): after an anchor, or with nothing selected, the
 * next unbound anchor while one is left (the anchors are what auto-suggest needs, wherever they are in the zones);
 * otherwise the next unbound point after `after` in picking order (the first one, with nothing selected). Null when
 * every point is bound.
 */
export function nextToBind(sequence: string[], anchors: string[], isBound: (name: string) => boolean, after: string | null): string | null {
  const following = (names: string[], from: string | null) => {
    const start = from === null ? -1 : names.indexOf(from);
    for (let k = 1; k <= names.length; k++) {
      const candidate = names[(start + k + names.length) % names.length];
      if (!isBound(candidate)) return candidate;
    }
    return null;
  };
  if (after === null || anchors.includes(after)) {
    const anchor = following(anchors, after);
    if (anchor) return anchor;
  }
  return following(sequence, after);
}
