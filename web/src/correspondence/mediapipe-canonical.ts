// MediaPipe Face Mesh's canonical face: the 468-vertex neutral face, in landmark order and in the face-local metric
// space (cm) of its face geometry, read from the pinned @mediapipe/face_mesh package's packed assets (the file
// /third_party/mediapipe/modules/face_geometry/data/geometry_pipeline_metadata_landmarks.binarypb inside
// face_mesh_solution_packed_assets.data, located by the loader script's file list). It is exactly symmetric about
// x = 0, so it gives the layout's mirror pairing (map-symmetry.ts). Bytes in, positions out: the caller reads the
// files (Node: node_modules/@mediapipe/face_mesh/). Free of React and three.js.

export const MEDIAPIPE_GEOMETRY_METADATA = '/third_party/mediapipe/modules/face_geometry/data/geometry_pipeline_metadata_landmarks.binarypb';

export class CanonicalFaceError extends Error {}

/**
 * The canonical face's 468 × 3 positions. loaderJs: face_mesh_solution_packed_assets_loader.js's text; packed: the
 * bytes of face_mesh_solution_packed_assets.data.
 */
export function readCanonicalFace(loaderJs: string, packed: Uint8Array): Float64Array {
  const at = loaderJs.indexOf(`"filename": "${MEDIAPIPE_GEOMETRY_METADATA}"`);
  const range = at < 0 ? null : /"start":\s*(\d+),\s*"end":\s*(\d+)/.exec(loaderJs.slice(at));
  if (!range) throw new CanonicalFaceError(`mediapipe-canonical: the loader script lists no ${MEDIAPIPE_GEOMETRY_METADATA}`);
  const metadata = packed.subarray(Number(range[1]), Number(range[2]));
  // GeometryPipelineMetadata { 1: canonical_mesh Mesh3d { 1: vertex_type, 2: primitive_type, 3: vertex_buffer
  // (float, 5 per vertex: x y z u v), 4: index_buffer } , 2: procrustes_landmark_basis, 3: input_source }.
  const mesh = fields(metadata).find((f) => f.field === 1 && f.bytes);
  if (!mesh?.bytes) throw new CanonicalFaceError('mediapipe-canonical: the geometry metadata has no canonical mesh');
  const floats: number[] = [];
  for (const f of fields(mesh.bytes)) {
    if (f.field !== 3) continue;
    if (f.float !== undefined) floats.push(f.float);
    else if (f.bytes) for (let o = 0; o + 4 <= f.bytes.length; o += 4) floats.push(new DataView(f.bytes.buffer, f.bytes.byteOffset + o, 4).getFloat32(0, true));
  }
  if (floats.length !== 468 * 5) throw new CanonicalFaceError(`mediapipe-canonical: the canonical mesh has ${floats.length} vertex floats, expected ${468 * 5}`);
  return Float64Array.from({ length: 468 * 3 }, (_, k) => floats[5 * Math.floor(k / 3) + (k % 3)]);
}

interface Field {
  field: number;
  bytes?: Uint8Array;
  float?: number;
}

/** The top-level fields of a protobuf message (varints skipped, 32-bit read as float). */
function fields(b: Uint8Array): Field[] {
  const out: Field[] = [];
  let i = 0;
  const varint = (): number => {
    let r = 0;
    let scale = 1;
    for (;;) {
      if (i >= b.length) throw new CanonicalFaceError('mediapipe-canonical: truncated protobuf');
      const c = b[i++];
      r += (c & 0x7f) * scale;
      scale *= 128;
      if (c < 0x80) return r;
    }
  };
  while (i < b.length) {
    const key = varint();
    const field = Math.floor(key / 8);
    const wire = key & 7;
    if (wire === 0) varint();
    else if (wire === 1) i += 8;
    else if (wire === 2) {
      const length = varint();
      out.push({ field, bytes: b.subarray(i, i + length) });
      i += length;
    } else if (wire === 5) {
      out.push({ field, float: new DataView(b.buffer, b.byteOffset + i, 4).getFloat32(0, true) });
      i += 4;
    } else throw new CanonicalFaceError(`mediapipe-canonical: protobuf wire type ${wire} not expected`);
  }
  return out;
}
