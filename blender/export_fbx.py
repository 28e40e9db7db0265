# `glissoir export --format fbx` (web/src/cli/fbx-export.ts runs this with build/blender-venv's Python):
#   python export_fbx.py RIG.fbx CURVES.json OUT.fbx [RIG.rig.json]
# Opens the studio's FBX rig, keys the curves onto it with the add-on (glissoir_curves), and writes it back as FBX
# with every frame keyed (no key reduction, so the keys are the curves'). Prints one line `GLISSOIR {json}`.
import json
import os
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from glissoir_curves import CurvesError, apply_curves_file  # noqa: E402
from blender_io import fail, open_rig, report  # noqa: E402


def main(rig_path, curves_path, out_path, rig_def_path=''):
    started = time.perf_counter()
    open_rig(rig_path)
    try:
        keys, notes = apply_curves_file(bpy.context.scene, curves_path, rig_def_path)
    except CurvesError as error:
        fail(str(error))
    keyed = time.perf_counter()
    try:
        bpy.ops.export_scene.fbx(filepath=out_path, use_selection=False, add_leaf_bones=False, bake_anim=True,
                                 bake_anim_use_all_bones=False, bake_anim_use_nla_strips=False,
                                 bake_anim_use_all_actions=False, bake_anim_force_startend_keying=True,
                                 bake_anim_step=1.0, bake_anim_simplify_factor=0.0)
    except RuntimeError as error:
        fail(f'{out_path}: Blender could not write the FBX: {error}')
    report({'out': out_path, 'keys': keys, 'notes': notes,
            'seconds': {'openAndKey': keyed - started, 'write': time.perf_counter() - keyed}})


if __name__ == '__main__':
    main(*sys.argv[1:])
