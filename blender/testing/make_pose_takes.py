# Test helper: writes an FBX rig with named pose takes, as a studio's rig arrives:
#   python make_pose_takes.py RIG.fbx RIG.rig.json OUT.fbx SLIDER ...
# One take per named slider of the sidecar, keyed at frames 0 (rest) and 10 (the slider's last state), made with
# the add-on's own reading of the sidecar's states; `glissoir convert` should propose those sliders back.
import json
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from blender_io import open_rig, report  # noqa: E402
from glissoir_curves.apply import CurvesApplier  # noqa: E402


def main(rig, rig_def, out, *names):
    open_rig(rig)
    scene = bpy.context.scene
    with open(rig_def, encoding='utf-8') as f:
        sidecar = json.load(f)
    arm = next(o for o in scene.objects if o.type == 'ARMATURE')
    arm.animation_data_create()
    for name in names:
        last = next(s for s in sidecar['sliders'] if s['name'] == name)['states'][-1]['value']
        curves = {'frameCount': 2, 'sliders': [{'name': name, 'values': [0, last]}]}
        applier = CurvesApplier(scene.objects, curves, sidecar)
        applier.write()
        action = arm.animation_data.action
        action.name = name
        for fc in (fc for layer in action.layers for strip in layer.strips for bag in strip.channelbags for fc in bag.fcurves):
            fc.keyframe_points[1].co.x = 10  # a take of some length, as exported from a DCC
        action.use_fake_user = True
        arm.animation_data.action = None
    bpy.ops.export_scene.fbx(filepath=out, add_leaf_bones=False, bake_anim=True, bake_anim_use_all_actions=True,
                             bake_anim_use_nla_strips=False, bake_anim_simplify_factor=0.0)
    report({'out': out, 'takes': list(names)})


if __name__ == '__main__':
    main(*sys.argv[1:])
