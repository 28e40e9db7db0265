// Eye yaw and pitch for Live Link Face's eye columns, derived from the solved eyeLook sliders. The solve has no eye
// rotation of its own (the tracked points are on the skin), but ARKit reports its eye transforms in step with its
// eyeLook weights, so a linear model carries the one into the other. Per eye, relative to the head, roll 0:
//   yaw   = ±(OUT · eyeLookOut − IN · eyeLookIn)   + for the subject's left eye, − for the right
//   pitch =    DOWN · eyeLookDown − UP · eyeLookUp
// in head-angles.ts's conventions (about the rig's axes, Y up, the face looking along +Z): a positive yaw turns the
// gaze toward the subject's left (+X), which is "out" for the left eye and "in" for the right; a positive pitch looks
// down. Left is the subject's left, as in ARKit's names and Live Link's LeftEye columns.
//
// The gains are a least-squares fit on facecap's recorded take (facecap_weights.csv against the eye rotations of
// facecap_pose.csv, 335 frames, both eyes sharing each gain); eye-angles.test.ts recomputes the fit from the shared
// data and checks these constants against it. Against the recorded rotations the model is off by 0.03° on average and
// 0.08° at worst, on both eyes and both axes: less than the 0.12° one 1/255 step of a recorded weight is worth, so
// to the take's precision its eye rotations are this model. Limits: the take never looks up (eyeLookUp stays 0) and
// hardly looks out with the right eye (eyeLookOut_R ≤ 0.012), so UP is DOWN by symmetry and OUT is measured on the
// left eye alone; the gains are those of the app that recorded facecap's take, and another capture app may turn the
// eyes by other angles for the same weights; and the columns are no better than the solved eyeLook sliders.
import { type ArkitMapping, LIVE_LINK_BLENDSHAPES } from './arkit-names';
import type { SliderCurves } from './slider-curves';

/** Degrees of eye rotation per unit of eyeLook weight (see the header for where they come from). */
export const EYE_LOOK_OUT_DEG = 29.99;
export const EYE_LOOK_IN_DEG = 30.01;
export const EYE_LOOK_DOWN_DEG = 29.99;
/** Not measurable on facecap's take, which never looks up: taken equal to looking down. */
export const EYE_LOOK_UP_DEG = EYE_LOOK_DOWN_DEG;

/** The ARKit shapes the eye angles need; without all eight the eye columns stay 0. */
export const EYE_LOOK_SHAPES = [
  'EyeLookOutLeft', 'EyeLookInLeft', 'EyeLookDownLeft', 'EyeLookUpLeft',
  'EyeLookOutRight', 'EyeLookInRight', 'EyeLookDownRight', 'EyeLookUpRight',
] as const;

export interface EyeTrack {
  /** Radians per frame. */
  yaw: Float64Array;
  pitch: Float64Array;
}

export interface EyeAngles {
  /** The subject's left eye (Live Link's LeftEye…). */
  left: EyeTrack;
  right: EyeTrack;
}

/** Per-frame eye angles from the curves' eyeLook sliders, or null when the mapping lacks one of EYE_LOOK_SHAPES. */
export function eyeAngles(curves: SliderCurves, mapping: ArkitMapping): EyeAngles | null {
  const slider = (shape: (typeof EYE_LOOK_SHAPES)[number]) => mapping.sliderOf[LIVE_LINK_BLENDSHAPES.indexOf(shape)];
  if (EYE_LOOK_SHAPES.some((shape) => slider(shape) < 0)) return null;
  const n = curves.sliderNames.length;
  const degree = Math.PI / 180;
  const eye = (side: 'Left' | 'Right', toward: 1 | -1): EyeTrack => {
    const [out, inward, down, up] = (['Out', 'In', 'Down', 'Up'] as const).map((look) => slider(`EyeLook${look}${side}`));
    const yaw = new Float64Array(curves.frameCount);
    const pitch = new Float64Array(curves.frameCount);
    for (let t = 0; t < curves.frameCount; t++) {
      const w = (j: number) => curves.values[t * n + j];
      yaw[t] = toward * (EYE_LOOK_OUT_DEG * w(out) - EYE_LOOK_IN_DEG * w(inward)) * degree;
      pitch[t] = (EYE_LOOK_DOWN_DEG * w(down) - EYE_LOOK_UP_DEG * w(up)) * degree;
    }
    return { yaw, pitch };
  };
  return { left: eye('Left', 1), right: eye('Right', -1) };
}
