// ARKit's 52 blendshape names in Live Link Face's CSV order, and the mapping from the spellings rigs use for them:
// ARKit's own camelCase (eyeBlinkLeft), facecap's `_L`/`_R` suffixes (eyeBlink_L), Rocketbox's numbered `AK_nn_`
// prefix (AK_09_EyeBlinkLeft). Matching is case-insensitive, as Live Link Face itself writes PascalCase.

export const LIVE_LINK_BLENDSHAPES = [
  'EyeBlinkLeft', 'EyeLookDownLeft', 'EyeLookInLeft', 'EyeLookOutLeft', 'EyeLookUpLeft', 'EyeSquintLeft', 'EyeWideLeft',
  'EyeBlinkRight', 'EyeLookDownRight', 'EyeLookInRight', 'EyeLookOutRight', 'EyeLookUpRight', 'EyeSquintRight', 'EyeWideRight',
  'JawForward', 'JawRight', 'JawLeft', 'JawOpen', 'MouthClose', 'MouthFunnel', 'MouthPucker', 'MouthRight', 'MouthLeft',
  'MouthSmileLeft', 'MouthSmileRight', 'MouthFrownLeft', 'MouthFrownRight', 'MouthDimpleLeft', 'MouthDimpleRight',
  'MouthStretchLeft', 'MouthStretchRight', 'MouthRollLower', 'MouthRollUpper', 'MouthShrugLower', 'MouthShrugUpper',
  'MouthPressLeft', 'MouthPressRight', 'MouthLowerDownLeft', 'MouthLowerDownRight', 'MouthUpperUpLeft', 'MouthUpperUpRight',
  'BrowDownLeft', 'BrowDownRight', 'BrowInnerUp', 'BrowOuterUpLeft', 'BrowOuterUpRight', 'CheekPuff', 'CheekSquintLeft',
  'CheekSquintRight', 'NoseSneerLeft', 'NoseSneerRight', 'TongueOut',
] as const;

/** The nine head and eye rotation columns that follow the blendshapes in a Live Link Face CSV. */
export const LIVE_LINK_ROTATIONS = [
  'HeadYaw', 'HeadPitch', 'HeadRoll', 'LeftEyeYaw', 'LeftEyePitch', 'LeftEyeRoll', 'RightEyeYaw', 'RightEyePitch', 'RightEyeRoll',
] as const;

const BY_LOWER = new Map(LIVE_LINK_BLENDSHAPES.map((name, i) => [name.toLowerCase(), i]));

/** Index in LIVE_LINK_BLENDSHAPES of a rig slider's ARKit shape, or -1 when the name is not an ARKit one. */
export function arkitIndex(sliderName: string): number {
  let name = sliderName.trim();
  name = name.replace(/^AK_\d+_/i, ''); // Rocketbox: AK_09_EyeBlinkLeft
  name = name.replace(/^.*[.:|]/, ''); // namespaces: blendShape1.eyeBlinkLeft, Face:eyeBlinkLeft
  const suffix = /^(.*?)_?(L|R)$/.exec(name); // facecap: eyeBlink_L
  if (suffix && /_[LR]$/.test(name)) name = `${suffix[1]}${suffix[2] === 'L' ? 'Left' : 'Right'}`;
  name = name.replace(/_/g, ''); // Cheek_Puff, EyeBlink_Left
  return BY_LOWER.get(name.toLowerCase()) ?? -1;
}

export interface ArkitMapping {
  /** For each of the 52 shapes, the slider index that drives it, or -1. */
  sliderOf: Int32Array;
  /** Sliders that map to no ARKit shape (left out of the export). */
  unmapped: string[];
  /** ARKit shapes no slider drives (written as 0). */
  missing: string[];
}

export function mapToArkit(sliderNames: string[]): ArkitMapping {
  const sliderOf = new Int32Array(LIVE_LINK_BLENDSHAPES.length).fill(-1);
  const unmapped: string[] = [];
  sliderNames.forEach((name, j) => {
    const k = arkitIndex(name);
    if (k < 0) {
      unmapped.push(name);
      return;
    }
    if (sliderOf[k] >= 0) {
      throw new Error(`live link export: sliders "${sliderNames[sliderOf[k]]}" and "${name}" both map to ARKit's ${LIVE_LINK_BLENDSHAPES[k]}`);
    }
    sliderOf[k] = j;
  });
  const missing = LIVE_LINK_BLENDSHAPES.filter((_, k) => sliderOf[k] < 0);
  return { sliderOf, unmapped, missing };
}
