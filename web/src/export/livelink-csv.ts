// Live Link Face's CSV (Epic's iPhone app; Unreal's LiveLinkFaceImporter and many DCC scripts read it):
// `Timecode,BlendShapeCount,<52 ARKit shapes>,<9 head/eye rotations>`, one row per frame, timecode HH:MM:SS:FF.mmm at
// the take's rate. HeadYaw/HeadPitch/HeadRoll (radians, head-angles.ts) are the head motion the solve's whole-face
// realignment removed, when the curves carry it. The solve has no eye rotation, so LeftEye/RightEye yaw and pitch are
// derived from the eyeLook sliders by eye-angles.ts's model, calibrated on facecap's recorded take, when the rig has
// all eight; the eye rolls, and whatever cannot be derived, are written as 0.
import { LIVE_LINK_BLENDSHAPES, LIVE_LINK_ROTATIONS, mapToArkit } from './arkit-names';
import { eyeAngles } from './eye-angles';
import { headAngles } from './head-angles';
import { formatValue, type SliderCurves, validateCurves } from './slider-curves';
import { formatLiveLinkTimecode } from '../timeline/timecode';

export const LIVE_LINK_HEADER = ['Timecode', 'BlendShapeCount', ...LIVE_LINK_BLENDSHAPES, ...LIVE_LINK_ROTATIONS];

export interface LiveLinkExport {
  text: string;
  /** Sliders left out (no ARKit name) and ARKit shapes written as 0 (no slider). */
  unmapped: string[];
  missing: string[];
  /** Rotation columns that carry values (HeadYaw … from the curves' head, LeftEyeYaw … from the eyeLook sliders). */
  derivedRotations: string[];
}

/** Requires an ARKit-named rig: at least `minimumMapped` of the 52 shapes driven by a slider (default 26). */
export function writeLiveLinkCsv(curves: SliderCurves, minimumMapped = 26): LiveLinkExport {
  validateCurves(curves, 'live link export');
  const mapping = mapToArkit(curves.sliderNames);
  const mapped = LIVE_LINK_BLENDSHAPES.length - mapping.missing.length;
  if (mapped < minimumMapped) {
    throw new Error(
      `live link export: only ${mapped} of ARKit's 52 shapes found among the rig's sliders (need ${minimumMapped}); ` +
        `this does not look like an ARKit-named rig`,
    );
  }
  const n = curves.sliderNames.length;
  const eyes = eyeAngles(curves, mapping);
  const count = String(LIVE_LINK_BLENDSHAPES.length + LIVE_LINK_ROTATIONS.length);
  const lines = [LIVE_LINK_HEADER.join(',')];
  for (let t = 0; t < curves.frameCount; t++) {
    const row = [formatLiveLinkTimecode(Math.max(0, curves.startTime) + t / curves.fps, curves.fps), count];
    for (let k = 0; k < LIVE_LINK_BLENDSHAPES.length; k++) {
      const j = mapping.sliderOf[k];
      row.push(j < 0 ? '0' : formatValue(curves.values[t * n + j]));
    }
    const head = curves.head;
    const angles = head ? headAngles(head[4 * t], head[4 * t + 1], head[4 * t + 2], head[4 * t + 3]) : null;
    row.push(...(angles ? [angles.yaw, angles.pitch, angles.roll].map(formatValue) : ['0', '0', '0']));
    for (const eye of eyes ? [eyes.left, eyes.right] : [null, null]) {
      row.push(...(eye ? [formatValue(eye.yaw[t]), formatValue(eye.pitch[t])] : ['0', '0']), '0');
    }
    lines.push(row.join(','));
  }
  const derivedRotations = [
    ...(curves.head ? ['HeadYaw', 'HeadPitch', 'HeadRoll'] : []),
    ...(eyes ? ['LeftEyeYaw', 'LeftEyePitch', 'RightEyeYaw', 'RightEyePitch'] : []),
  ];
  return { text: `${lines.join('\n')}\n`, unmapped: mapping.unmapped, missing: mapping.missing, derivedRotations };
}

export interface LiveLinkTake {
  timecodes: string[];
  /** The 52 blendshape columns by name, one value per row. */
  shapes: Record<string, Float64Array>;
  /** The head and eye rotation columns present (HeadYaw …), radians, one value per row. */
  rotations: Record<string, Float64Array>;
}

/** Reads a Live Link Face CSV (ours or the app's) by column name; errors name the line and column. */
export function readLiveLinkCsv(text: string, fileName: string): LiveLinkTake {
  const lines = text.split(/\r?\n/).filter((l) => l.length > 0);
  const header = (lines[0] ?? '').split(',').map((c) => c.trim());
  if (header[0] !== 'Timecode' || header[1] !== 'BlendShapeCount') {
    throw new Error(`${fileName}: line 1 must start with "Timecode,BlendShapeCount"`);
  }
  const rows = lines.length - 1;
  const shapes: Record<string, Float64Array> = {};
  const columns = LIVE_LINK_BLENDSHAPES.map((name) => {
    const c = header.findIndex((h) => h.toLowerCase() === name.toLowerCase());
    if (c < 0) throw new Error(`${fileName}: line 1 has no column "${name}"`);
    shapes[name] = new Float64Array(rows);
    return c;
  });
  const rotations: Record<string, Float64Array> = {};
  const rotationColumns = LIVE_LINK_ROTATIONS.map((name) => [name, header.findIndex((h) => h.toLowerCase() === name.toLowerCase())] as const).filter(([, c]) => c >= 0);
  for (const [name] of rotationColumns) rotations[name] = new Float64Array(rows);
  const timecodes: string[] = [];
  for (let r = 0; r < rows; r++) {
    const cells = lines[r + 1].split(',');
    if (!/^\d\d:\d\d:\d\d:\d\d(\.\d+)?$/.test(cells[0])) {
      throw new Error(`${fileName}: line ${r + 2}, column 1: "${cells[0]}" is not a HH:MM:SS:FF.mmm timecode`);
    }
    timecodes.push(cells[0]);
    LIVE_LINK_BLENDSHAPES.forEach((name, k) => {
      const v = Number(cells[columns[k]]);
      if (!Number.isFinite(v)) throw new Error(`${fileName}: line ${r + 2}, column ${columns[k] + 1} ("${name}"): not a number`);
      shapes[name][r] = v;
    });
    for (const [name, c] of rotationColumns) {
      const v = Number(cells[c]);
      if (!Number.isFinite(v)) throw new Error(`${fileName}: line ${r + 2}, column ${c + 1} ("${name}"): not a number`);
      rotations[name][r] = v;
    }
  }
  return { timecodes, shapes, rotations };
}
