// A head rotation quaternion as the yaw, pitch and roll (radians) the Live Link Face columns carry, about the rig's
// axes (glTF: Y up, the face looking along +Z): R = R_y(yaw) R_x(pitch) R_z(roll), right-handed, so a positive yaw
// turns the face toward its left (+X), a positive pitch lowers it (toward -Y), a positive roll tips the top of the
// head toward the actor's right (-X).

export interface HeadAngles {
  yaw: number;
  pitch: number;
  roll: number;
}

/** Yaw, pitch and roll of the unit quaternion (x, y, z, w); at ±90° pitch the roll is folded into the yaw. */
export function headAngles(x: number, y: number, z: number, w: number): HeadAngles {
  const m13 = 2 * (x * z + y * w);
  const m23 = 2 * (y * z - x * w);
  const m33 = 1 - 2 * (x * x + y * y);
  const m21 = 2 * (x * y + z * w);
  const m22 = 1 - 2 * (x * x + z * z);
  const pitch = Math.asin(-Math.max(-1, Math.min(1, m23)));
  if (Math.abs(m23) < 0.9999999) return { yaw: Math.atan2(m13, m33), pitch, roll: Math.atan2(m21, m22) };
  const m11 = 1 - 2 * (y * y + z * z);
  const m31 = 2 * (x * z - y * w);
  return { yaw: Math.atan2(-m31, m11), pitch, roll: 0 };
}
