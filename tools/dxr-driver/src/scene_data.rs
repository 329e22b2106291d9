//! Scene data for shaders: vertex attributes, indices, materials and per-geometry records, laid
//! out as buffers that `[buffers.NAME] scene = "…"` binds (`spec/run-files.md`, "Scene buffers").
//!
//! Every geometry of the scene, in bottom-level-structure order and then geometry order, appends
//! its vertices and triangles to shared arrays; `geometries` says where each one starts, and
//! `instance_geometry` where each instance's first geometry record is, so that a hit shader finds
//! its data as `Geometries[InstanceGeometry[InstanceIndex()] + GeometryIndex()]`.

use dxr_scene::TriangleMesh;

/// A material as shaders read it (`scene = "materials"`, 48 bytes):
/// `struct Material { float4 baseColor; float4 emissive; float metallic; float roughness;
/// float alphaCutoff; uint doubleSided; }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Linear RGBA base colour (OBJ `Kd` and `d`; glTF `baseColorFactor`).
    pub base_color: [f32; 4],
    /// Linear RGB emission, w = 0 (OBJ `Ke`; glTF `emissiveFactor`).
    pub emissive: [f32; 3],
    /// glTF `metallicFactor` (OBJ: 0).
    pub metallic: f32,
    /// glTF `roughnessFactor` (OBJ: sqrt(2 / (Ns + 2)), 1 without `Ns`).
    pub roughness: f32,
    /// glTF `alphaCutoff` in MASK mode, else −1.
    pub alpha_cutoff: f32,
    /// glTF `doubleSided`.
    pub double_sided: bool,
}

impl Default for Material {
    fn default() -> Material {
        Material {
            base_color: [1.0; 4],
            emissive: [0.0; 3],
            metallic: 0.0,
            roughness: 1.0,
            alpha_cutoff: -1.0,
            double_sided: false,
        }
    }
}

/// Per-vertex and per-triangle attributes of one mesh, aligned with its positions and indices.
#[derive(Clone, Debug, Default)]
pub struct MeshAttributes {
    /// Vertex normals (`None`: the file has none, so area-weighted ones are computed).
    pub normals: Option<Vec<[f32; 3]>>,
    /// Texture coordinates of set 0 (`None`: zero).
    pub uvs: Option<Vec<[f32; 2]>>,
    /// A material index per triangle, into `materials` (empty: material 0).
    pub triangle_materials: Vec<u32>,
    /// The mesh file's materials (empty: one default material).
    pub materials: Vec<Material>,
}

/// Everything a scene offers shaders as buffers.
#[derive(Clone, Debug, Default)]
pub struct SceneData {
    /// float3 per vertex.
    pub positions: Vec<[f32; 3]>,
    /// float3 per vertex.
    pub normals: Vec<[f32; 3]>,
    /// float2 per vertex.
    pub uvs: Vec<[f32; 2]>,
    /// uint3 per triangle: indices into the vertex arrays (already offset).
    pub indices: Vec<[u32; 3]>,
    /// uint per triangle: index into `materials`.
    pub triangle_materials: Vec<u32>,
    /// uint4 per geometry: (first triangle, first vertex, material of its first triangle,
    /// triangle count); procedural geometries have count 0.
    pub geometries: Vec<[u32; 4]>,
    /// uint per instance: its first record in `geometries` (0xFFFFFFFF for inactive instances).
    pub instance_geometry: Vec<u32>,
    /// The materials.
    pub materials: Vec<Material>,
}

/// Area-weighted vertex normals (the cross product of two edges weighs each face by its area).
/// Triangles with an index past the vertices are skipped (the BVH build reports them).
pub fn vertex_normals(mesh: &TriangleMesh) -> Vec<[f32; 3]> {
    let mut n = vec![glam::Vec3::ZERO; mesh.positions.len()];
    for t in &mesh.indices {
        if t.iter().any(|&i| i as usize >= mesh.positions.len()) {
            continue;
        }
        let p = |i: u32| glam::Vec3::from_array(mesh.positions[i as usize]);
        let (a, b, c) = (p(t[0]), p(t[1]), p(t[2]));
        let f = (b - a).cross(c - a);
        for i in t {
            n[*i as usize] += f;
        }
    }
    n.into_iter()
        .map(|v| v.normalize_or_zero().to_array())
        .collect()
}

impl SceneData {
    /// Appends a triangle geometry with its own materials (appended too); returns its record
    /// index.
    pub fn add_triangles(&mut self, mesh: &TriangleMesh, attrs: &MeshAttributes) -> u32 {
        let material_base = self.materials.len() as u32;
        if attrs.materials.is_empty() {
            self.materials.push(Material::default());
        } else {
            self.materials.extend_from_slice(&attrs.materials);
        }
        let mats: Vec<u32> = (0..mesh.indices.len())
            .map(|i| material_base + attrs.triangle_materials.get(i).copied().unwrap_or(0))
            .collect();
        self.add_geometry(mesh, attrs, &mats)
    }

    /// Appends a triangle geometry whose triangles use `material`, an index into `materials`
    /// as the caller fills it; returns its record index.
    pub fn add_triangles_with(
        &mut self,
        mesh: &TriangleMesh,
        attrs: &MeshAttributes,
        material: u32,
    ) -> u32 {
        self.add_geometry(mesh, attrs, &vec![material; mesh.indices.len()])
    }

    fn add_geometry(&mut self, mesh: &TriangleMesh, attrs: &MeshAttributes, mats: &[u32]) -> u32 {
        let first_vertex = self.positions.len() as u32;
        let first_triangle = self.indices.len() as u32;
        self.positions.extend_from_slice(&mesh.positions);
        let nv = mesh.positions.len();
        match &attrs.normals {
            Some(n) if n.len() == nv => self.normals.extend_from_slice(n),
            _ => self.normals.extend(vertex_normals(mesh)),
        }
        match &attrs.uvs {
            Some(u) if u.len() == nv => self.uvs.extend_from_slice(u),
            _ => self.uvs.extend(std::iter::repeat_n([0.0; 2], nv)),
        }
        for t in &mesh.indices {
            self.indices.push(t.map(|v| v + first_vertex));
        }
        self.triangle_materials.extend_from_slice(mats);
        let material = mats.first().copied().unwrap_or(0);
        self.geometries.push([
            first_triangle,
            first_vertex,
            material,
            mesh.indices.len() as u32,
        ]);
        self.geometries.len() as u32 - 1
    }

    /// Appends a procedural geometry (no triangles); returns its record index.
    pub fn add_procedural(&mut self) -> u32 {
        self.geometries
            .push([self.indices.len() as u32, self.positions.len() as u32, 0, 0]);
        self.geometries.len() as u32 - 1
    }

    /// The words of the buffer `what` and the words per element.
    pub fn words(&self, what: &str) -> Result<(Vec<u32>, u32), String> {
        fn f<const N: usize>(v: &[[f32; N]]) -> Vec<u32> {
            v.iter().flatten().map(|x| x.to_bits()).collect()
        }
        Ok(match what {
            "positions" => (f(&self.positions), 3),
            "normals" => (f(&self.normals), 3),
            "uvs" => (f(&self.uvs), 2),
            "indices" => (self.indices.iter().flatten().copied().collect(), 3),
            "triangle_materials" => (self.triangle_materials.clone(), 1),
            "geometries" => (self.geometries.iter().flatten().copied().collect(), 4),
            "instance_geometry" => (self.instance_geometry.clone(), 1),
            "materials" => {
                let mut out = Vec::with_capacity(self.materials.len() * 12);
                for m in &self.materials {
                    out.extend(m.base_color.map(f32::to_bits));
                    out.extend(m.emissive.map(f32::to_bits));
                    out.push(0);
                    out.extend([m.metallic, m.roughness, m.alpha_cutoff].map(f32::to_bits));
                    out.push(m.double_sided as u32);
                }
                (out, 12)
            }
            other => {
                return Err(format!(
                    "scene = \"{other}\": expected one of {}",
                    SCENE_BUFFERS.join(", ")
                ))
            }
        })
    }
}

/// The names `scene = "…"` takes.
pub const SCENE_BUFFERS: &[&str] = &[
    "positions",
    "normals",
    "uvs",
    "indices",
    "triangle_materials",
    "geometries",
    "instance_geometry",
    "materials",
];
