// Keeps a rig's three.js scene posed from slider values: a render-loop callback that rebuilds the pose only when the
// values (or node overrides) changed since the last frame, so the viewer shows the TRUE rig at 60 fps.
import { applyPoseToScene } from './apply-pose';
import type { Rig } from './rig-model';
import { poseFromSliders, resolveOverrides, type NodeOverride, type NodeOverrides } from './rig-pose';

export class SceneDriver {
  private applied: ArrayLike<number> | null = null;
  private overrides: [number, NodeOverride][] | undefined;
  private overridesChanged = false;

  constructor(
    readonly rig: Rig,
    private readonly readValues: () => ArrayLike<number>,
  ) {}

  setOverrides(overrides: NodeOverrides | null): void {
    this.overrides = overrides ? resolveOverrides(this.rig, overrides) : undefined;
    this.overridesChanged = true;
  }

  /** Call before each rendered frame. Returns true when it posed the scene. */
  update(): boolean {
    const values = this.readValues();
    if (values === this.applied && !this.overridesChanged) return false;
    if (values.length !== this.rig.sliders.length) return false;
    // New values equal to those posed (a key set from the pose on screen, curves re-blended around the current frame):
    // no new pose and no frame to draw, which in software WebGL costs tens of ms the next reply waits behind.
    if (!this.overridesChanged && sameValues(values, this.applied)) {
      this.applied = values;
      return false;
    }
    applyPoseToScene(this.rig, poseFromSliders(this.rig, values, this.overrides));
    this.applied = values;
    this.overridesChanged = false;
    return true;
  }
}

function sameValues(a: ArrayLike<number>, b: ArrayLike<number> | null): boolean {
  if (!b || a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
  return true;
}
