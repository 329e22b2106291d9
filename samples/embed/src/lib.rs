//! Embedding the compiler and the runtime in a Rust program: compile HLSL from a string, build
//! an acceleration structure from Rust slices, bind resources from Rust values, dispatch, and
//! read the results back. Errors are values throughout.
//!
//! ```
//! let image = embed_example::render_triangle(4, 4).expect("renders");
//! // The triangle covers the lower-left half of the view; the rest is the miss colour.
//! assert_eq!(image[12], [1.0, 0.0, 0.0, 1.0]);         // row 3, column 0: inside
//! assert_eq!(image[3], [0.0, 0.0, 0.25, 1.0]);         // row 0, column 3: outside
//! // Row 0, column 0 lies exactly on the hypotenuse, an edge no other triangle shares: the
//! // tie rule (spec/precision.md) leaves it outside.
//! assert_eq!(image[0], [0.0, 0.0, 0.25, 1.0]);
//! ```

use dxr_compiler::{compile, Options};
use dxr_diag::SourceMap;
use dxr_runtime::{
    dispatch, AccelerationStructure, Bindings, DispatchOptions, ElemScalar, ElemType, HitGroupDesc,
    Pipeline, PipelineDesc, Resource, Texture,
};
use dxr_scene::TriangleMesh;
use std::sync::Arc;

/// The shaders: an orthographic camera looking down +z.
pub const SHADER: &str = r#"
RWTexture2D<float4> Output;
RaytracingAccelerationStructure Scene;
cbuffer View { float2 size; };
struct Payload { float3 color; };

[shader("raygeneration")]
void Camera() {
    float2 p = (DispatchRaysIndex().xy + 0.5) / size;
    RayDesc ray = { float3(p.x, 1 - p.y, -1), 0.0, float3(0, 0, 1), 10.0 };
    Payload pl = { float3(0, 0, 0) };
    TraceRay(Scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, ray, pl);
    Output[DispatchRaysIndex().xy] = float4(pl.color, 1);
}

[shader("closesthit")]
void Red(inout Payload pl, BuiltInTriangleIntersectionAttributes a) { pl.color = float3(1, 0, 0); }

[shader("miss")]
void Background(inout Payload pl) { pl.color = float3(0, 0, 0.25); }
"#;

/// Renders a triangle covering the lower-left half of the unit square; returns the texels row
/// by row.
pub fn render_triangle(width: u32, height: u32) -> Result<Vec<[f32; 4]>, String> {
    // 1. Compile: diagnostics come back as values, rendered here with their source.
    let mut sources = SourceMap::new();
    let file = sources.add("embedded.hlsl", SHADER);
    let lib = compile(&mut sources, file, &Options::default())
        .map_err(|diags| diags.iter().map(|d| sources.render(d)).collect::<String>())?;

    // 2. The pipeline: which entries form the shader tables.
    let desc = PipelineDesc {
        raygen: "Camera".into(),
        miss: vec![Some("Background".into())],
        hit_groups: vec![Some(HitGroupDesc {
            closest_hit: Some("Red".into()),
            ..Default::default()
        })],
        callables: vec![],
        max_recursion_depth: 1,
        max_payload_size: None,
        max_attribute_size: None,
        flags: 0,
    };
    let pipeline =
        Pipeline::new(lib.reflection.clone(), lib.code(), &desc).map_err(|e| e.to_string())?;

    // 3. Geometry from Rust slices.
    let mesh = TriangleMesh {
        positions: vec![[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]],
        indices: vec![[0, 1, 2]],
    };
    let scene = Arc::new(AccelerationStructure::from_mesh(&mesh).map_err(|e| e.to_string())?);

    // 4. Resources by the names the shader declares.
    let mut bindings = Bindings::new(&pipeline);
    let texel = ElemType {
        scalar: ElemScalar::Float,
        components: 4,
    };
    bindings
        .bind(
            "Output",
            Resource::Texture2D(Texture::new(width, height, texel)),
        )
        .map_err(|e| e.to_string())?;
    bindings
        .bind("Scene", Resource::AccelerationStructure(scene))
        .map_err(|e| e.to_string())?;
    bindings
        .set_field_f32("size", &[width as f32, height as f32])
        .map_err(|e| e.to_string())?;

    // 5. Dispatch and read back.
    dispatch(
        &pipeline,
        &mut bindings,
        [width, height, 1],
        &DispatchOptions::default(),
    )
    .map_err(|e| e.to_string())?;
    let out = bindings.texture("Output").ok_or("no output")?;
    let mut texels = Vec::new();
    for y in 0..height {
        for x in 0..width {
            let c = out.texel_f32(x, y);
            texels.push([c[0], c[1], c[2], c[3]]);
        }
    }
    Ok(texels)
}
