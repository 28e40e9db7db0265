# What the command scripts share: opening a rig file in an empty scene, Blender's errors as messages that name the
# file, and the one report line the CLI reads (`GLISSOIR {json}` on stdout; Blender prints its own lines around it).
import json
import os
import sys

import bpy


def fail(message):
    sys.stdout.flush()
    print(f'GLISSOIR_ERROR {message}', file=sys.stderr, flush=True)
    sys.exit(1)


def report(value):
    print(f'GLISSOIR {json.dumps(value)}', flush=True)


def open_rig(path):
    """FBX, .blend or OBJ into an empty scene; a failed import exits with Blender's own message."""
    if not os.path.isfile(path):
        fail(f'{path}: no such file')
    ext = os.path.splitext(path)[1].lower()
    try:
        if ext == '.blend':
            bpy.ops.wm.open_mainfile(filepath=path)
            return
        bpy.ops.wm.read_factory_settings(use_empty=True)
        if ext == '.fbx':
            bpy.ops.import_scene.fbx(filepath=path)
        elif ext == '.obj':
            bpy.ops.wm.obj_import(filepath=path)
        else:
            fail(f'{path}: not an .fbx, .blend or .obj file')
    except RuntimeError as error:
        # Blender raises the operator's report as "Error: ..." text.
        fail(f'{path}: Blender could not read it: {str(error).strip()}')
    if not any(o.type == 'MESH' for o in bpy.context.scene.objects):
        fail(f'{path}: Blender read no mesh from it')
