# `glissoir convert` (web/src/cli/convert-command.ts runs this with build/blender-venv's Python):
#   python convert.py IN.fbx|IN.blend|IN.obj OUT.glb TEXTURES(embed|none) SIDECAR.rig.json
# Writes a GLB with the morph targets (shape keys, by name), the skin and bones, and the textures Blender found
# (embedded, or none). When the file carries named pose takes (FBX takes / Blender actions that move bones), writes
# SIDECAR.rig.json (unless SIDECAR is '') proposing one bone slider per take: state 0 the rest pose, state 1 the
# take's last frame, each moved bone as a world-axis rotate + translate (docs/rigs.md), read back by the rig loader
# exactly as authored sliders are. Prints one line `GLISSOIR {json}`.
import json
import math
import os
import sys
import time

import bpy
from mathutils import Matrix

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from blender_io import fail, open_rig, report  # noqa: E402
from glissoir_curves.apply import GLTF_FROM_BLENDER, bone_rest_world  # noqa: E402

# A take moves a bone when its last frame turns it by more than this (radians) or moves it more than this (metres):
# Rocketbox's "Take 001", a single key meant as the rest pose, is off the bind pose by up to 0.03 mm in the file.
MOVED_ANGLE = 1e-3
MOVED_DISTANCE = 1e-4


def take_name(action):
    # The FBX importer names an action "OBJECT|TAKE|LAYER", "BaseLayer" being FBX's default layer; a take Blender
    # wrote is itself "OBJECT|ACTION". The take's own name is the last part that is not the default layer.
    parts = [p for p in action.name.split('|') if p != 'BaseLayer']
    return parts[-1]


def bone_state(arm, bone, basis):
    """A pose delta (matrix_basis, parent at rest) as the sidecar's world-axis rotate (degrees) + translate."""
    w = bone_rest_world(arm, bone)
    d = GLTF_FROM_BLENDER @ w @ basis @ w.inverted() @ GLTF_FROM_BLENDER.inverted()
    origin = GLTF_FROM_BLENDER @ w.to_translation()
    rot = d.to_3x3().normalized()
    # Blender's Euler order 'ZYX' is R = Rx Ry Rz, the order three.js calls 'XYZ' (rig-def.ts reads `rotate` so).
    euler = rot.to_euler('ZYX')
    moved = (d @ origin) - origin
    angle = rot.to_quaternion().angle
    if angle <= MOVED_ANGLE and moved.length <= MOVED_DISTANCE:
        return None
    return {'rotate': [round(math.degrees(a), 6) for a in euler], 'translate': [round(v, 7) for v in moved]}


def propose_sliders(scene):
    """One slider per named take that moves bones at its last frame."""
    sliders = []
    for arm in (o for o in scene.objects if o.type == 'ARMATURE'):
        arm.animation_data_create()
        for action in bpy.data.actions:
            slot = next((s for s in action.slots if s.target_id_type == 'OBJECT'), None)
            if slot is None or not action.name.startswith(f'{arm.name}|') and len(bpy.data.objects) > 1:
                continue
            if not any(fc.data_path.startswith('pose.bones') for fc in action_fcurves(action)):
                continue
            arm.animation_data.action = action
            arm.animation_data.action_slot = slot
            scene.frame_set(int(action.frame_range[1]))
            joints = {}
            for pb in arm.pose.bones:
                state = bone_state(arm, pb.name, pb.matrix_basis.copy())
                if state:
                    joints[pb.name] = state
            name = take_name(action)
            if joints and name not in (s['name'] for s in sliders):
                sliders.append({'name': name, 'states': [{'value': 0}, {'value': 1, 'joints': joints}]})
        arm.animation_data.action = None
        for pb in arm.pose.bones:
            pb.matrix_basis = Matrix()
    return sliders


def action_fcurves(action):
    return [fc for layer in action.layers for strip in layer.strips for bag in strip.channelbags for fc in bag.fcurves]


def main(src, out, textures, sidecar):
    started = time.perf_counter()
    open_rig(src)
    scene = bpy.context.scene
    opened = time.perf_counter()
    sliders = propose_sliders(scene)
    meshes = [o for o in scene.objects if o.type == 'MESH']
    shape_keys = sorted({kb.name for o in meshes if o.data.shape_keys for kb in o.data.shape_keys.key_blocks[1:]})
    bones = sum(len(o.data.bones) for o in scene.objects if o.type == 'ARMATURE')
    try:
        bpy.ops.export_scene.gltf(filepath=out, export_format='GLB', export_morph=True, export_skins=True,
                                  export_animations=False, export_image_format='AUTO' if textures == 'embed' else 'NONE')
    except RuntimeError as error:
        fail(f'{src}: Blender could not write {out}: {str(error).strip()}')
    written = time.perf_counter()
    if sliders and sidecar:
        with open(sidecar, 'w', encoding='utf-8') as f:
            json.dump({'format': 'glissoir.rig', 'version': 1, 'rig': os.path.basename(out),
                       'description': f'Proposed by glissoir convert from the pose takes of {os.path.basename(src)}: '
                                      'one slider per take, 0 at rest, 1 at the take\'s last frame.',
                       'sliders': sliders}, f, indent=1)
    report({'in': src, 'out': out, 'meshes': len(meshes), 'shapeKeys': len(shape_keys), 'bones': bones,
            'missingImages': sorted({i.filepath for i in bpy.data.images if i.source == 'FILE' and not i.has_data}),
            'takes': [s['name'] for s in sliders], 'sidecar': sidecar if sliders and sidecar else None,
            'seconds': {'open': opened - started, 'write': written - opened}})


if __name__ == '__main__':
    main(*sys.argv[1:])
