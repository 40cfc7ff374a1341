# SPDX-License-Identifier: GPL-3.0-or-later
"""ESR_PG_settings: the remesher's parameters as Blender properties (Scene.esr_settings).

The RemeshOptions fields are mirrored one to one, with the same names, and their defaults come
from a native RemeshOptions instance, so C++, the module and the add-on cannot drift apart
(a Blender test checks the names against RemeshOptions.field_names() and the defaults). Angles
are radians on both sides: subtype 'ANGLE' stores radians and only displays degrees.

The UI-only settings (how the target is given, which Blender data feeds the remesher) are in
UI_DEFAULTS, shared by the properties and by api.remesh_object(**settings).
"""
import bpy
from bpy.props import (BoolProperty, EnumProperty, FloatProperty, IntProperty, PointerProperty,
                       StringProperty)

from . import native_loader

native = native_loader.load()
if native is None:  # only imported once the module loaded; say why if not
    raise ImportError(f"esr_native is unavailable: {native_loader.error}")

_D = native.RemeshOptions()  # the one source of defaults

# Settings that are not RemeshOptions fields, with their defaults.
UI_DEFAULTS = {
    "target_mode": 'RATIO',      # 'RATIO' of the input's vertex count, or a vertex 'COUNT'
    "target_ratio": 1.0,         # output vertices / input vertices in 'RATIO' mode
    "use_sharp_edges": True,     # Blender sharp edges become feature edges
    "density_group": "",         # vertex group painting extra density ("" = none)
    "density_strength": 1.0,     # scales the group's weights, 0..1
    "apply_modifiers": True,     # remesh the evaluated mesh (modifiers applied)
}
UI_SETTINGS = tuple(UI_DEFAULTS)
OPTION_NAMES = tuple(native.RemeshOptions.field_names())
ALL_SETTINGS = OPTION_NAMES + UI_SETTINGS

_INT32_MAX = 2**31 - 1  # Blender IntProperty is 32-bit


def default_settings():
    """Every setting (RemeshOptions fields and UI settings) at its default, as a dict."""
    settings = {name: getattr(_D, name) for name in OPTION_NAMES}
    settings.update(UI_DEFAULTS)
    return settings


def settings_from_group(group):
    """The values of an ESR_PG_settings instance as a dict of all settings."""
    return {name: getattr(group, name) for name in ALL_SETTINGS}


def target_vertex_count(settings, input_vertex_count):
    """N_target from the UI: a ratio of the input's count, or the count itself (0 = keep)."""
    if settings["target_mode"] == 'RATIO':
        return max(1, round(settings["target_ratio"] * input_vertex_count))
    if settings["target_mode"] == 'COUNT':
        return int(settings["target_vertex_count"])
    raise ValueError(f"target_mode must be 'RATIO' or 'COUNT', got {settings['target_mode']!r}")


def options_from_settings(settings, input_vertex_count):
    """A validated native RemeshOptions from a settings dict (raises ValueError naming a field)."""
    options = native.RemeshOptions()
    for name in OPTION_NAMES:
        setattr(options, name, settings[name])
    options.target_vertex_count = target_vertex_count(settings, input_vertex_count)
    options.validate()
    return options


class ESR_PG_settings(bpy.types.PropertyGroup):
    """Parameters of Explicit Remesh, stored per scene."""

    # -- RemeshOptions, one to one ---------------------------------------------------------
    target_vertex_count: IntProperty(
        name="Vertices", default=_D.target_vertex_count, min=0, max=_INT32_MAX,
        soft_max=1_000_000,
        description="Number of output vertices (N_target, paper 3.4); 0 keeps the input's count")
    feature_angle_rad: FloatProperty(
        name="Feature Angle", subtype='ANGLE', default=_D.feature_angle_rad,
        min=1e-4, max=3.141592653589793,
        description="An edge is a crease (kept sharp) when its two face normals differ by more")
    keep_boundaries: BoolProperty(
        name="Keep Boundary Corners", default=_D.keep_boundaries,
        description="Open boundaries are always kept; with this on their sharp turns stay "
                    "fixed corners, off the boundary is smoothed as one curve")
    smoothness_angle_rad: FloatProperty(
        name="Smoothness Angle", subtype='ANGLE', default=_D.smoothness_angle_rad,
        min=1e-4, max=3.1414,
        description="theta_smth (Eq. 1): largest angle between a new face's normal and the "
                    "surface normals at its corners")
    distance_angle_rad: FloatProperty(
        name="Distance Angle", subtype='ANGLE', default=_D.distance_angle_rad,
        min=1e-4, max=3.1414,
        description="theta_dist (Eq. 2): largest angle between the surface normals at a new "
                    "face's corners")
    curvature_alpha: FloatProperty(
        name="Curvature Alpha", default=_D.curvature_alpha, min=0.0, max=1.0,
        description="alpha in Psi = 1/(alpha|K| + (1-alpha)H^2): weight of Gaussian against "
                    "mean curvature (paper 3.3.3)")
    density_contrast: FloatProperty(
        name="Density Contrast", default=_D.density_contrast, min=0.0, max=4.0, soft_max=1.5,
        description="gamma, the contrast Psi^gamma: 0 samples uniformly, 0.5-1.5 adapts the "
                    "density to curvature")
    painted_density_ratio: FloatProperty(
        name="Painted Density", default=_D.painted_density_ratio, min=1.0, max=100.0,
        soft_max=16.0,
        description="Vertex density where the density group's weight is 1, relative to "
                    "weight 0")
    density_smoothing_iterations: IntProperty(
        name="Density Smoothing", default=_D.density_smoothing_iterations, min=0, max=1000,
        soft_max=50, description="k_smooth, Laplacian smoothing passes over the density")
    area_steps: IntProperty(
        name="Area Steps", default=_D.area_steps, min=1, max=1000, soft_max=20,
        description="n_step, alternations of area equalization and Delaunay flips "
                    "(paper 5-10)")
    area_iterations_per_step: IntProperty(
        name="Area Iterations", default=_D.area_iterations_per_step, min=1, max=1000,
        soft_max=10, description="n_area, area-relocation passes per step (paper 1-3)")
    regularize: BoolProperty(
        name="Regularize", default=_D.regularize,
        description="Make almost every vertex valence 6 (connectivity regularization, "
                    "paper 5)")
    angle_iterations: IntProperty(
        name="Angle Iterations", default=_D.angle_iterations, min=0, max=1000, soft_max=20,
        description="m_step, final angle-based smoothing passes (paper 5-10)")
    regularization_rounds: IntProperty(
        name="Regularization Rounds", default=_D.regularization_rounds, min=1, max=20,
        soft_max=6,
        description="Rounds of connectivity regularization, each followed by angle smoothing "
                    "(the paper does one)")
    patch_lifetime_factor: FloatProperty(
        name="Patch Lifetime", default=_D.patch_lifetime_factor, min=1e-3, max=10.0,
        soft_max=1.0,
        description="tau (paper 4.4): a parameterized patch unused for tau x (result face "
                    "count) look-ups is freed")
    random_seed: IntProperty(
        name="Seed", default=_D.random_seed, min=0, max=_INT32_MAX,
        description="Seed of every random choice: equal seeds give equal results")

    # -- UI-only settings --------------------------------------------------------------------
    target_mode: EnumProperty(
        name="Target", default=UI_DEFAULTS["target_mode"],
        items=(('RATIO', "Ratio", "Output vertex count as a ratio of the input's"),
               ('COUNT', "Vertex Count", "Output vertex count given directly")),
        description="How the number of output vertices is given")
    target_ratio: FloatProperty(
        name="Ratio", default=UI_DEFAULTS["target_ratio"], min=1e-3, max=100.0,
        soft_min=0.05, soft_max=4.0,
        description="Output vertices over input vertices (after modifiers, if applied)")
    use_sharp_edges: BoolProperty(
        name="Sharp Edges as Features", default=UI_DEFAULTS["use_sharp_edges"],
        description="Keep the edges marked sharp as feature curves, in addition to the creases "
                    "found by the feature angle")
    density_group: StringProperty(
        name="Density Group", default=UI_DEFAULTS["density_group"],
        description="Vertex group whose weights ask for more vertices (weight 1 = Painted "
                    "Density times denser); empty for none")
    density_strength: FloatProperty(
        name="Strength", default=UI_DEFAULTS["density_strength"], min=0.0, max=1.0,
        subtype='FACTOR', description="Scales the density group's weights")
    apply_modifiers: BoolProperty(
        name="Apply Modifiers", default=UI_DEFAULTS["apply_modifiers"],
        description="Remesh the mesh with its modifiers applied (as displayed), not the "
                    "original data")

    def to_settings(self):
        return settings_from_group(self)

    def to_options(self, input_vertex_count):
        """RemeshOptions for a mesh of `input_vertex_count` vertices (ValueError if invalid)."""
        return options_from_settings(self.to_settings(), input_vertex_count)


_classes = (ESR_PG_settings,)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.Scene.esr_settings = PointerProperty(type=ESR_PG_settings)


def unregister():
    del bpy.types.Scene.esr_settings
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
