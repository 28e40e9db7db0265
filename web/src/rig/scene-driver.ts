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
    applyPoseToScene(this.rig, poseFromSliders(this.rig, values, this.overrides));
    this.applied = values;
    this.overridesChanged = false;
    return true;
  }
}
