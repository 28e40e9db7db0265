# Test helper: reads an FBX back with Blender and prints what the tests compare with the curves:
#   python read_fbx.py FILE.fbx [BONE ...]
# `GLISSOIR {json}`: fps, every shape-key key (name -> [[frame, value], ...]), and for each named bone its rest and
# per-frame posed world matrices in glTF axes (Y up), from the scene evaluated at each keyed frame.
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from blender_io import open_rig, report  # noqa: E402
from glissoir_curves.apply import GLTF_FROM_BLENDER  # noqa: E402


def rows(m):
    return [list(r) for r in m]


def main(path, *bones):
    open_rig(path)
    scene = bpy.context.scene
    out = {'fps': scene.render.fps / scene.render.fps_base, 'shapeKeys': {}, 'bones': {}}
    frames = set()
    for obj in scene.objects:
        keys = obj.data.shape_keys if obj.type == 'MESH' else None
        action = keys.animation_data.action if keys and keys.animation_data else None
        if not action:
            continue
        for bag in (cb for layer in action.layers for strip in layer.strips for cb in strip.channelbags):
            for fc in bag.fcurves:
                name = fc.data_path.split('"')[1]
                out['shapeKeys'][name] = [list(k.co) for k in fc.keyframe_points]
                frames.update(int(round(k.co[0])) for k in fc.keyframe_points)
    arm = next((o for o in scene.objects if o.type == 'ARMATURE'), None)
    if arm and bones:
        if arm.animation_data and arm.animation_data.action:
            lo, hi = arm.animation_data.action.frame_range
            frames.update(range(int(lo), int(hi) + 1))
        world = lambda m: GLTF_FROM_BLENDER @ arm.matrix_world @ m  # noqa: E731
        out['bones'] = {b: {'rest': rows(world(arm.data.bones[b].matrix_local)), 'frames': {}} for b in bones}
        for f in sorted(frames):
            scene.frame_set(f)
            for b in bones:
                out['bones'][b]['frames'][f] = rows(world(arm.pose.bones[b].matrix))
    report(out)


if __name__ == '__main__':
    main(*sys.argv[1:])
