# Applies a glissoir.curves file (docs/formats-curves.md) to the rig in a Blender scene by slider names: a morph
# slider keys the shape key of that name (or the name a sidecar's `adjust.rename` gave it), a sidecar slider
# (NAME.rig.json, docs/rigs.md) keys the bones and shape keys of its states, and the curves' head rotation keys the
# head bone. Shared by the add-on's operator and `glissoir export --format fbx` (blender/export_fbx.py).
#
# Axes: a sidecar's `rotate`, `pivot`, `translate` and the head rotation are in the glTF rig's world axes (Y up);
# Blender's world is Z up, and the glTF exporter maps Blender (x, y, z) to glTF (x, z, -y). So a world delta D in
# glTF axes is C^-1 D C in Blender's. Each state becomes the bone's pose delta in its own rest frame (matrix_basis)
# with its parent at rest, M = W^-1 D W (W the bone's rest world matrix), exactly as web/src/rig/rig-def.ts turns it
# into the joint's local transform: between states rotations slerp and locations lerp, several sliders on one bone
# multiply rotations in slider order and add locations (docs/rigs.md, "How sliders combine").
import math
import re

import bpy
from mathutils import Matrix, Quaternion, Vector

GLTF_FROM_BLENDER = Matrix(((1, 0, 0, 0), (0, 0, 1, 0), (0, -1, 0, 0), (0, 0, 0, 1)))
BLENDER_FROM_GLTF = GLTF_FROM_BLENDER.inverted()
# The joint that carries the head rotation, as web/src/export/head-node.ts picks it ("Bip01 Head", "mixamorig:Head").
HEAD_JOINT = re.compile(r'(^|[^a-z])head$', re.IGNORECASE)
# Keys are linear between frames, as the GLB bake's samplers; foreach_set takes the enum's integer value.
LINEAR = bpy.types.Keyframe.bl_rna.properties['interpolation'].enum_items['LINEAR'].value


class CurvesError(Exception):
    pass


def world_delta_gltf(rotate_deg, centre, translate):
    """x -> R (x - c) + c + t in glTF world axes; R = Rx Ry Rz, three.js's Euler 'XYZ' as rig-def.ts reads `rotate`."""
    rx, ry, rz = (math.radians(a) for a in rotate_deg)
    r = Matrix.Rotation(rx, 4, 'X') @ Matrix.Rotation(ry, 4, 'Y') @ Matrix.Rotation(rz, 4, 'Z')
    c = Vector(centre)
    return Matrix.Translation(c + Vector(translate)) @ r @ Matrix.Translation(-c)


def bone_rest_world(arm, bone):
    return arm.matrix_world @ arm.data.bones[bone].matrix_local


def delta_in_bone(arm, bone, delta_gltf):
    """A world delta (glTF axes) as the bone's matrix_basis with its parent at rest: (location, quaternion)."""
    w = bone_rest_world(arm, bone)
    m = w.inverted() @ BLENDER_FROM_GLTF @ delta_gltf @ GLTF_FROM_BLENDER @ w
    return m.to_translation(), m.to_quaternion()


def joint_state_delta(arm, bone, state, where):
    if any(k in state for k in ('rotation', 'translation', 'scale')):
        raise CurvesError(f'{where}: joint "{bone}" gives an absolute glTF rotation/translation/scale; '
                          'Blender takes the world-axis form (rotate, pivot, translate)')
    origin = GLTF_FROM_BLENDER @ bone_rest_world(arm, bone).to_translation()
    return delta_in_bone(arm, bone, world_delta_gltf(state.get('rotate', (0, 0, 0)), state.get('pivot', origin),
                                                     state.get('translate', (0, 0, 0))))


def find_armature(objects, bone):
    for obj in objects:
        if obj.type == 'ARMATURE' and bone in obj.data.bones:
            return obj
    return None


def sample_states(values, x):
    """The segment (a, b) of the states holding x (clamped) and the fraction t along it."""
    x = min(max(x, values[0]), values[-1])
    for a in range(len(values) - 1):
        if x <= values[a + 1]:
            return a, a + 1, (x - values[a]) / (values[a + 1] - values[a])
    return len(values) - 1, len(values) - 1, 0.0


class CurvesApplier:
    """Turns curves into per-frame shape-key weights and bone deltas, then writes them as keys."""

    def __init__(self, objects, curves, rig_def=None, source='curves'):
        self.objects = list(objects)
        self.curves = curves
        self.source = source
        self.frames = int(curves['frameCount'])
        self.weights = {}  # shape key name -> [P]
        self.bones = {}  # (armature name, bone) -> [(location, quaternion)] * P
        self.notes = []
        rig_def = rig_def or {'sliders': []}
        self.shape_keys = {kb.name for obj in self.objects if obj.type == 'MESH' and obj.data.shape_keys
                           for kb in obj.data.shape_keys.key_blocks[1:]}
        renamed = {adj['rename']: name for name, adj in rig_def.get('adjust', {}).items() if 'rename' in adj}
        defs = {s['name']: s for s in rig_def.get('sliders', [])}
        for i, slider in enumerate(curves['sliders']):
            name = slider['name']
            where = f'{source}: sliders[{i}] ("{name}")'
            if name in defs:
                self.add_def_slider(defs[name], slider['values'], where)
            elif renamed.get(name, name) in self.shape_keys:
                self.add_weights(renamed.get(name, name), slider['values'])
            else:
                raise CurvesError(f'{where}: neither a shape key of the scene nor a slider of the rig definition')
        head = curves.get('head', {}).get('rotation')
        if head:
            self.add_head(head)

    def add_weights(self, key, values):
        acc = self.weights.setdefault(key, [0.0] * self.frames)
        for f, v in enumerate(values):
            acc[f] += v

    def bone_track(self, arm, bone):
        return self.bones.setdefault((arm.name, bone), [(Vector(), Quaternion()) for _ in range(self.frames)])

    def add_def_slider(self, sdef, values, where):
        states = sdef['states']
        xs = [s['value'] for s in states]
        for key in {k for s in states for k in s.get('morphs', {})}:
            if key not in self.shape_keys:
                raise CurvesError(f'{where}: shape key "{key}" is not in the scene')
            ws = [s.get('morphs', {}).get(key, 0.0) for s in states]
            self.add_weights(key, [ws[a] + (ws[b] - ws[a]) * t for a, b, t in (sample_states(xs, x) for x in values)])
        for bone in {j for s in states for j in s.get('joints', {})}:
            arm = find_armature(self.objects, bone)
            if arm is None:
                raise CurvesError(f'{where}: bone "{bone}" is not a bone of the scene\'s armatures')
            deltas = [joint_state_delta(arm, bone, s['joints'][bone], f'{where}.states[{k}]') if bone in s.get('joints', {})
                      else (Vector(), Quaternion()) for k, s in enumerate(states)]
            track = self.bone_track(arm, bone)
            for f, x in enumerate(values):
                a, b, t = sample_states(xs, x)
                loc = deltas[a][0].lerp(deltas[b][0], t)
                rot = deltas[a][1].slerp(deltas[b][1], t)
                track[f] = (track[f][0] + loc, track[f][1] @ rot)

    def add_head(self, rotations):
        if len(rotations) != self.frames:
            raise CurvesError(f'{self.source}: /head/rotation: {len(rotations)} rotations for {self.frames} frames')
        found = [(obj, b.name) for obj in self.objects if obj.type == 'ARMATURE' for b in obj.data.bones
                 if HEAD_JOINT.search(b.name.strip())]
        if not found:
            self.notes.append('head rotation not written: no bone named Head')
            return
        arm, bone = found[0]
        origin = GLTF_FROM_BLENDER @ bone_rest_world(arm, bone).to_translation()
        track = self.bone_track(arm, bone)
        for f, (x, y, z, w) in enumerate(rotations):
            # About the head joint's origin in the rig's world axes, after the sliders' pose (glb-bake.ts: L' = P^-1 q P L).
            d = Matrix.Translation(origin) @ Quaternion((w, x, y, z)).to_matrix().to_4x4() @ Matrix.Translation(-origin)
            loc, rot = delta_in_bone(arm, bone, d)
            track[f] = (rot @ track[f][0] + loc, rot @ track[f][1])
        self.notes.append(f'head rotation written on the bone "{bone}" (about its origin)')

    def write(self, frame_start=0):
        """Keys every frame (linear) on an action per object; returns the number of keys written."""
        keys = 0
        frames = [frame_start + f for f in range(self.frames)]
        for obj in self.objects:
            if obj.type != 'MESH' or not obj.data.shape_keys:
                continue
            block = obj.data.shape_keys
            paths = [(kb, f'key_blocks["{kb.name}"].value') for kb in block.key_blocks[1:] if kb.name in self.weights]
            if paths:
                action = new_action(block, f'{obj.name}|glissoir')
                for kb, path in paths:
                    vals = self.weights[kb.name]
                    kb.slider_min = min(kb.slider_min, min(vals))
                    kb.slider_max = max(kb.slider_max, max(vals))
                    keys += key_fcurve(action, block, path, 0, frames, vals)
        for arm in {obj for obj in self.objects if obj.type == 'ARMATURE' and any(a == obj.name for a, _ in self.bones)}:
            action = new_action(arm, f'{arm.name}|glissoir')
            for (arm_name, bone), track in self.bones.items():
                if arm_name != arm.name:
                    continue
                pb = arm.pose.bones[bone]
                pb.rotation_mode = 'QUATERNION'
                path = f'pose.bones["{bone}"]'
                quats = [track[0][1]]
                for _, q in track[1:]:  # the shorter way between frames, as glb-bake.ts keeps its quaternions
                    quats.append(-q if q.dot(quats[-1]) < 0 else q)
                for i in range(3):
                    keys += key_fcurve(action, arm, f'{path}.location', i, frames, [loc[i] for loc, _ in track])
                for i in range(4):
                    keys += key_fcurve(action, arm, f'{path}.rotation_quaternion', i, frames, [q[i] for q in quats])
        return keys


def new_action(owner, name):
    owner.animation_data_create()
    action = bpy.data.actions.new(name)
    owner.animation_data.action = action
    return action


def key_fcurve(action, owner, path, index, frames, values):
    fcurve = action.fcurve_ensure_for_datablock(owner, path, index=index)
    fcurve.keyframe_points.clear()
    fcurve.keyframe_points.add(len(frames))
    fcurve.keyframe_points.foreach_set('co', [c for fv in zip(frames, values) for c in fv])
    fcurve.keyframe_points.foreach_set('interpolation', [LINEAR] * len(frames))
    fcurve.update()
    return len(frames)


def set_scene_timing(scene, curves, frame_start=0):
    fps = float(curves['fps'])
    scene.render.fps = max(1, round(fps))
    scene.render.fps_base = scene.render.fps / fps
    scene.frame_start = frame_start
    scene.frame_end = frame_start + int(curves['frameCount']) - 1
