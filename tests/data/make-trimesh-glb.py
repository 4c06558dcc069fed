"""Writes trimesh-capsule.glb with trimesh (PyPI `trimesh`), a glTF writer independent
of rta, for the loader test in tests/meshes.rs.  Usage: python3 make-trimesh-glb.py"""
import trimesh

# A capsule (closed, 2 hemispheres + a tube) with a coloured PBR material.
mesh = trimesh.creation.capsule(height=1.0, radius=0.5, count=[16, 16])
mesh.visual = trimesh.visual.TextureVisuals(
    material=trimesh.visual.material.PBRMaterial(
        baseColorFactor=[200, 60, 40, 255], metallicFactor=0.0, roughnessFactor=0.8
    )
)
scene = trimesh.Scene()
scene.add_geometry(mesh, node_name="capsule", transform=trimesh.transformations.translation_matrix([0.0, 2.0, 0.0]))
scene.export("trimesh-capsule.glb")
print(len(mesh.faces), "faces", len(mesh.vertices), "vertices", mesh.is_watertight, "watertight")
