# Test helper: the add-on as an artist uses it, headless: open RIG in a scene, register glissoir_curves, run its
# operator on CURVES (and RIG_DEF when given), and print the keys it put on the scene:
#   python addon_check.py RIG.fbx CURVES.json [RIG.rig.json]
# `GLISSOIR {json}`: status, the operator's message when it refused, shape-key keys by name, keyed bones.
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import glissoir_curves  # noqa: E402
from blender_io import open_rig, report  # noqa: E402


def main(rig, curves, rig_def=''):
    open_rig(rig)
    glissoir_curves.register()
    try:
        status, message = bpy.ops.glissoir.apply_curves(filepath=curves, rig_def=rig_def), ''
    except RuntimeError as error:  # an operator that reports an ERROR raises it in background mode
        status, message = {'CANCELLED'}, str(error)
    keys, bones = {}, []
    for obj in bpy.context.scene.objects:
        action = obj.animation_data.action if obj.animation_data else None
        if obj.type == 'MESH' and obj.data.shape_keys and obj.data.shape_keys.animation_data:
            action = obj.data.shape_keys.animation_data.action
        for bag in (b for layer in (action.layers if action else []) for s in layer.strips for b in s.channelbags):
            for fc in (fc for fc in bag.fcurves if '"' in fc.data_path):
                name = fc.data_path.split('"')[1]
                if fc.data_path.startswith('key_blocks'):
                    keys[name] = [list(k.co) for k in fc.keyframe_points]
                elif name not in bones:
                    bones.append(name)
    report({'status': sorted(status), 'message': message, 'shapeKeys': keys, 'bones': bones,
            'frameRange': [bpy.context.scene.frame_start, bpy.context.scene.frame_end]})


if __name__ == '__main__':
    main(*sys.argv[1:])
