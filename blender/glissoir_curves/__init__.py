# Glissoir curves: a Blender add-on that applies a glissoir.curves file (docs/formats-curves.md) to the rig in the
# open scene, by slider names (shape keys; bone sliders through a NAME.rig.json sidecar's states, docs/rigs.md).
# Install: Edit > Preferences > Add-ons > Install from Disk, the folder zipped; or run headless with the `bpy`
# module (blender/export_fbx.py does). The logic is in apply.py.
import json

import bpy
from bpy.props import StringProperty

from .apply import CurvesApplier, CurvesError, set_scene_timing

bl_info = {
    'name': 'Glissoir curves',
    'author': 'Glissoir',
    'version': (1, 0, 0),
    'blender': (4, 4, 0),
    'location': 'File > Import > Glissoir curves (.json)',
    'description': 'Keys a glissoir.curves file onto the scene\'s shape keys and bones by slider name',
    'category': 'Animation',
}


def read_json(path, what):
    try:
        with open(path, encoding='utf-8') as f:
            return json.load(f)
    except (OSError, ValueError) as error:
        raise CurvesError(f'{path}: cannot read the {what}: {error}') from error


def apply_curves_file(scene, curves_path, rig_def_path=''):
    """Keys the curves onto every object of the scene; returns (keys written, notes)."""
    curves = read_json(curves_path, 'curves')
    if curves.get('format') != 'glissoir.curves':
        raise CurvesError(f'{curves_path}: /format: must be "glissoir.curves"')
    rig_def = read_json(rig_def_path, 'rig definition') if rig_def_path else None
    applier = CurvesApplier(scene.objects, curves, rig_def, source=curves_path)
    set_scene_timing(scene, curves)
    return applier.write(scene.frame_start), applier.notes


class GLISSOIR_OT_apply_curves(bpy.types.Operator):
    """Key a glissoir.curves file onto the scene's shape keys and bones by slider name"""
    bl_idname = 'glissoir.apply_curves'
    bl_label = 'Glissoir curves (.json)'
    bl_options = {'REGISTER', 'UNDO'}

    filepath: StringProperty(subtype='FILE_PATH')
    filter_glob: StringProperty(default='*.json', options={'HIDDEN'})
    rig_def: StringProperty(name='Rig definition', description='NAME.rig.json for bone sliders (optional)', subtype='FILE_PATH')

    def execute(self, context):
        try:
            keys, notes = apply_curves_file(context.scene, self.filepath, self.rig_def)
        except CurvesError as error:
            self.report({'ERROR'}, str(error))
            return {'CANCELLED'}
        self.report({'INFO'}, '; '.join([f'{keys} keys from {self.filepath}', *notes]))
        return {'FINISHED'}

    def invoke(self, context, event):
        context.window_manager.fileselect_add(self)
        return {'RUNNING_MODAL'}


def menu_import(self, context):
    self.layout.operator(GLISSOIR_OT_apply_curves.bl_idname)


def register():
    bpy.utils.register_class(GLISSOIR_OT_apply_curves)
    bpy.types.TOPBAR_MT_file_import.append(menu_import)


def unregister():
    bpy.types.TOPBAR_MT_file_import.remove(menu_import)
    bpy.utils.unregister_class(GLISSOIR_OT_apply_curves)
