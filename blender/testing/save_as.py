# Test helper: the same rig as a studio might hand it over in Blender's own format and as OBJ:
#   python save_as.py RIG.fbx OUT.blend OUT.obj
# Opens RIG.fbx, saves the scene as OUT.blend (shape keys, armature and skin as Blender holds them) and exports its
# meshes as OUT.obj (geometry only: OBJ has no shape keys or bones), for `glissoir convert` to read back.
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from blender_io import open_rig, report  # noqa: E402


def main(rig, blend, obj):
    open_rig(rig)
    meshes = [o for o in bpy.context.scene.objects if o.type == 'MESH']
    keys = sum(len(o.data.shape_keys.key_blocks) - 1 for o in meshes if o.data.shape_keys)
    bpy.ops.wm.obj_export(filepath=obj, export_materials=False)
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    report({'meshes': len(meshes), 'shapeKeys': keys, 'vertices': sum(len(o.data.vertices) for o in meshes)})


if __name__ == '__main__':
    main(*sys.argv[1:])
