// The correspondence map: each tracked point bound once per rig to one rig vertex, grouped in zones
// (METHOD.md "Correspondence"). Free of React and three.js. Stored as JSON (docs/formats.md):
//   {"format": "glissoir.map", "version": 1, "rig": "facecap.glb", "zones": [...],
//    "points": [{"name": "X_48", "mesh": "head", "primitive": 0, "vertex": 1234, "zone": "outerLips"}]}
// A vertex is addressed unambiguously in a multi-mesh rig by the glTF mesh (its name, or "#<index>" when the name
// is missing or shared), the primitive index inside that mesh, and the vertex index inside that primitive.

export interface VertexRef {
  /** glTF mesh name, or "#<mesh index>". */
  mesh: string;
  /** Primitive index within the glTF mesh. */
  primitive: number;
  /** Vertex index within the primitive's attributes. */
  vertex: number;
}

export interface PointBinding {
  /** Tracked point name, as in the performance. */
  name: string;
  /** The bound rig vertex; null while unbound. */
  vertex: VertexRef | null;
  /** Zone id (see DEFAULT_ZONES). */
  zone: string;
}

export interface Zone {
  id: string;
  label: string;
  /** Closed loops (eyes, lips, brows) are ordered clockwise; open ones top-to-bottom then left-to-right. */
  closed: boolean;
  /** The zone's weight in the solve's energy (1 when absent): what the map knows of its tracker on its rig (a
   *  MediaPipe map's lids and lips, docs/tracking.md "The eyes"). The solve settings' zone weights override it. */
  weight?: number;
}

export interface CorrespondenceMap {
  rig?: string;
  zones: Zone[];
  points: PointBinding[];
}

export const DEFAULT_ZONES: Zone[] = [
  // The thesis counts the brows among the cyclic zones (§3.2: "les Yeux, la Bouche ou les Sourcils").
  { id: 'browL', label: 'Brow L', closed: true },
  { id: 'browR', label: 'Brow R', closed: true },
  { id: 'eyeL', label: 'Eye L', closed: true },
  { id: 'eyeR', label: 'Eye R', closed: true },
  { id: 'forehead', label: 'Forehead', closed: false },
  { id: 'jaw', label: 'Jaw', closed: false },
  { id: 'nose', label: 'Nose', closed: false },
  { id: 'innerLips', label: 'Inner lips', closed: true },
  { id: 'outerLips', label: 'Outer lips', closed: true },
  { id: 'cheeks', label: 'Cheeks', closed: false },
];
