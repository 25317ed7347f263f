"""UsdPreviewSurface ← UsdUVTexture ← UsdPrimvarReader_float2 material (usd-dcc.md §4)."""
from __future__ import annotations

from pxr import Gf, Sdf, Usd, UsdShade


def write_material(stage: Usd.Stage, path: str, *, texture: str, roughness: float = 0.8,
                   color_space: str = "sRGB") -> UsdShade.Material:
    """A textured material at ``path`` (e.g. /Animal/Looks/BodyMat).

    ``texture`` is the asset path as authored, relative to the layer (``./textures/x.png``) so that references
    and usdz packages carry it along. The texture is sRGB, sampled through the ``st`` primvar; the primvar
    name is a *string* material input (``token`` fails ShaderSdrCompliance, usd-dcc.md §4). ``color_space`` is
    UsdUVTexture's sourceColorSpace: "sRGB" for 8/16-bit albedo images, "auto" for float (EXR) textures.
    """
    material = UsdShade.Material.Define(stage, path)
    st_name = material.CreateInput("frame:stPrimvarName", Sdf.ValueTypeNames.String)
    st_name.Set("st")

    surface = UsdShade.Shader.Define(stage, f"{path}/PreviewSurface")
    surface.CreateIdAttr("UsdPreviewSurface")
    surface.CreateInput("roughness", Sdf.ValueTypeNames.Float).Set(float(roughness))
    surface.CreateInput("metallic", Sdf.ValueTypeNames.Float).Set(0.0)
    material.CreateSurfaceOutput().ConnectToSource(surface.ConnectableAPI(), "surface")

    reader = UsdShade.Shader.Define(stage, f"{path}/stReader")
    reader.CreateIdAttr("UsdPrimvarReader_float2")
    reader.CreateInput("varname", Sdf.ValueTypeNames.String).ConnectToSource(st_name)
    reader.CreateOutput("result", Sdf.ValueTypeNames.Float2)

    tex = UsdShade.Shader.Define(stage, f"{path}/albedoTex")
    tex.CreateIdAttr("UsdUVTexture")
    tex.CreateInput("file", Sdf.ValueTypeNames.Asset).Set(Sdf.AssetPath(texture))
    tex.CreateInput("sourceColorSpace", Sdf.ValueTypeNames.Token).Set(color_space)
    tex.CreateInput("wrapS", Sdf.ValueTypeNames.Token).Set("clamp")
    tex.CreateInput("wrapT", Sdf.ValueTypeNames.Token).Set("clamp")
    tex.CreateInput("fallback", Sdf.ValueTypeNames.Float4).Set(Gf.Vec4f(0.5, 0.5, 0.5, 1.0))
    tex.CreateInput("st", Sdf.ValueTypeNames.Float2).ConnectToSource(reader.ConnectableAPI(), "result")
    tex.CreateOutput("rgb", Sdf.ValueTypeNames.Float3)
    surface.CreateInput("diffuseColor", Sdf.ValueTypeNames.Color3f).ConnectToSource(tex.ConnectableAPI(), "rgb")
    return material


def bind_material(prim: Usd.Prim, material: UsdShade.Material) -> None:
    """Bind ``material`` to ``prim``, applying MaterialBindingAPI (the MaterialBindingApiApplied validator checks it)."""
    UsdShade.MaterialBindingAPI.Apply(prim).Bind(material)
