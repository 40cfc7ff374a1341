"""The Quality preset in the add-on: an enum of the core's presets (native/esr/core/quality.h)
on the scene, the operator and the panel, whose choice reaches the core's options (an option
changed from its default overrides it); Draft's result differs from Balanced's."""
import bpy
import numpy as np
import pytest

from test_addon_inprocess import active_cube, fake_remesh, requires_remesh  # noqa: F401
from test_samples import addon  # noqa: F401  (the staged add-on, reused when registered)


def _preset(native, name):
    return next(p for p in native.quality_presets() if p["name"] == name)["options"]


def _swept(options, preset):
    return {field: getattr(options, field) for field in preset}


def test_quality_is_an_enum_of_the_cores_presets(addon, native):
    from explicit_remesh import panels, properties
    presets = native.quality_presets()
    for rna in (properties.ESR_PG_settings.bl_rna.properties,
                bpy.ops.object.explicit_remesh.get_rna_type().properties):
        prop = rna["quality"]
        assert [(i.identifier, i.name, i.description) for i in prop.enum_items] == \
            [(p["name"].upper(), p["label"], p["description"]) for p in presets]
        assert prop.default == 'BALANCED'
    assert ("quality",) in panels.basic_groups()


def test_the_operators_quality_reaches_the_core(addon, native, fake_remesh):
    active_cube()
    draft, best = _preset(native, "draft"), _preset(native, "best")
    assert bpy.ops.object.explicit_remesh() == {'FINISHED'}
    assert _swept(fake_remesh[-1]["options"], draft) == _preset(native, "balanced")
    assert bpy.ops.object.explicit_remesh(quality='DRAFT') == {'FINISHED'}
    assert _swept(fake_remesh[-1]["options"], draft) == draft
    assert bpy.ops.object.explicit_remesh(quality='DRAFT', angle_iterations=9) == {'FINISHED'}
    assert _swept(fake_remesh[-1]["options"], draft) == dict(draft, angle_iterations=9)
    bpy.context.scene.esr_settings.quality = 'BEST'  # the sidebar's, taken when not passed
    assert bpy.ops.object.explicit_remesh() == {'FINISHED'}
    assert _swept(fake_remesh[-1]["options"], best) == best


@requires_remesh
def test_draft_gives_another_result_than_balanced(addon):
    from explicit_remesh import api
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=3)
    obj = bpy.context.active_object
    results = {}
    for quality in ('BALANCED', 'DRAFT'):
        new = api.remesh_object(obj, target_vertices=400, quality=quality, hide_original=False)
        results[quality] = np.array([tuple(v.co) for v in new.data.vertices])
    assert results['DRAFT'].shape != results['BALANCED'].shape or \
        not np.array_equal(results['DRAFT'], results['BALANCED'])
