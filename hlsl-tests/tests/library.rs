//! The compiler and runtime used as libraries, without the CLI: compile, build an acceleration
//! structure from Rust slices, bind resources from Rust values, dispatch, read results back.

use dxr_compiler::{compile, Options};
use dxr_diag::SourceMap;
use dxr_runtime::{
    dispatch, AccelerationStructure, Bindings, DispatchOptions, ElemScalar, ElemType, HitGroupDesc,
    Pipeline, PipelineDesc, Resource, RuntimeError, Texture,
};
use dxr_scene::TriangleMesh;
use std::sync::Arc;

const SHADER: &str = r#"
RWTexture2D<float4> Output;
RaytracingAccelerationStructure Scene;
cbuffer Params { float3 origin; float zoffset; };
struct Payload { float4 color; };

[shader("raygeneration")]
void RG() {
    uint2 p = DispatchRaysIndex().xy;
    RayDesc r = { origin + float3(p.x, p.y, 0), 0.0, float3(0, 0, 1), 100.0 };
    Payload pl = { float4(0, 0, 0, 0) };
    TraceRay(Scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, pl);
    Output[p] = pl.color;
}

[shader("closesthit")]
void Hit(inout Payload pl, BuiltInTriangleIntersectionAttributes a) {
    // ObjectRayOrigin() is read by host call (RayTCurrent and PrimitiveIndex from the context).
    pl.color = float4(a.barycentrics, RayTCurrent() + 0 * ObjectRayOrigin().z, PrimitiveIndex());
}

[shader("anyhit")]
void Filter(inout Payload pl, BuiltInTriangleIntersectionAttributes a) { IgnoreHit(); }

[shader("miss")]
void Miss(inout Payload pl) { pl.color = float4(-1, -1, -1, -1); }
"#;

fn setup() -> (dxr_compiler::Library, Arc<AccelerationStructure>) {
    let mut sources = SourceMap::new();
    let file = sources.add("library.hlsl", SHADER);
    let lib = compile(&mut sources, file, &Options::default()).expect("compiles");
    // One triangle in the plane z = 5, covering (0,0)–(2,2) below the diagonal x = y.
    let mesh = TriangleMesh {
        positions: vec![[0.0, 0.0, 5.0], [2.0, 2.0, 5.0], [2.0, 0.0, 5.0]],
        indices: vec![[0, 1, 2]],
    };
    let accel = Arc::new(AccelerationStructure::from_mesh(&mesh).expect("valid mesh"));
    (lib, accel)
}

fn pipeline(lib: &dxr_compiler::Library, relabel: bool) -> Result<Pipeline, RuntimeError> {
    let mut reflection = lib.reflection.clone();
    if relabel {
        // An any-hit shader presented as a closest-hit one: only possible through the library API.
        let ah = reflection
            .entries
            .iter()
            .find(|e| e.name == "Filter")
            .unwrap()
            .clone();
        let ch = reflection
            .entries
            .iter_mut()
            .find(|e| e.name == "Hit")
            .unwrap();
        ch.func = ah.func;
    }
    Pipeline::new(
        reflection,
        lib.code(),
        &PipelineDesc {
            raygen: "RG".into(),
            miss: vec![Some("Miss".into())],
            hit_groups: vec![Some(HitGroupDesc {
                closest_hit: Some("Hit".into()),
                ..Default::default()
            })],
            callables: vec![],
            max_recursion_depth: 1,
            max_payload_size: None,
            max_attribute_size: None,
            flags: 0,
        },
    )
}

fn bind(p: &Pipeline, accel: &Arc<AccelerationStructure>) -> Bindings {
    let mut b = Bindings::new(p);
    let f4 = ElemType {
        scalar: ElemScalar::Float,
        components: 4,
    };
    b.bind("Output", Resource::Texture2D(Texture::new(3, 2, f4)))
        .unwrap();
    b.bind("Scene", Resource::AccelerationStructure(accel.clone()))
        .unwrap();
    b.set_field_f32("origin", &[0.5, 0.25, 0.0]).unwrap();
    b
}

#[test]
fn compile_bind_dispatch_read_back() {
    let (lib, accel) = setup();
    let p = pipeline(&lib, false).unwrap();
    let mut b = bind(&p, &accel);
    let stats = dispatch(&p, &mut b, [3, 2, 1], &DispatchOptions::default()).expect("runs");
    assert_eq!(stats.rays, 6);
    let out = b.texture("Output").unwrap();
    // Pixel (0,0): ray at (0.5, 0.25) hits at t = 5; p = v0 + b.x (v1 - v0) + b.y (v2 - v0).
    let c = out.texel_f32(0, 0);
    assert!(
        (c[0] - 0.125).abs() < 1e-6 && (c[1] - 0.125).abs() < 1e-6,
        "{c:?}"
    );
    assert_eq!(&c[2..], &[5.0, 0.0]);
    // Pixel (0,1): (0.5, 1.25) is above the diagonal: a miss.
    assert_eq!(out.texel_f32(0, 1), vec![-1.0; 4]);
    // Pixel (2,0): (2.5, 0.25) is outside the triangle.
    assert_eq!(out.texel_f32(2, 0), vec![-1.0; 4]);
}

#[test]
fn binding_errors_are_values() {
    let (lib, accel) = setup();
    let p = pipeline(&lib, false).unwrap();
    let mut b = Bindings::new(&p);
    let f1 = ElemType {
        scalar: ElemScalar::Float,
        components: 1,
    };
    let e = b
        .bind("Output", Resource::Texture2D(Texture::new(1, 1, f1)))
        .unwrap_err();
    assert!(e.to_string().contains("RWTexture2D<float4>"), "{e}");
    assert!(b
        .bind("Nope", Resource::AccelerationStructure(accel))
        .is_err());
    assert!(b.set_field_f32("origin", &[1.0]).is_err());
    let e = Pipeline::new(
        lib.reflection.clone(),
        lib.code(),
        &PipelineDesc {
            raygen: "Miss".into(),
            miss: vec![],
            hit_groups: vec![],
            callables: vec![],
            max_recursion_depth: 1,
            max_payload_size: None,
            max_attribute_size: None,
            flags: 0,
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("is a miss shader"), "{e}");
}

#[test]
fn runtime_enforces_the_stage_table() {
    let (lib, accel) = setup();
    let p = pipeline(&lib, true).unwrap();
    let mut b = bind(&p, &accel);
    let e = dispatch(&p, &mut b, [3, 2, 1], &DispatchOptions::default()).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("`IgnoreHit` was called from closesthit shader `Hit`"),
        "{msg}"
    );
    assert!(msg.contains("DispatchRaysIndex (0, 0, 0)"), "{msg}");
}

#[test]
fn null_records_run_no_shader() {
    // Null shader records (fact sheet §4): a null hit group commits the hit and runs nothing, a
    // null miss record runs nothing, so the payload keeps its initial value in both cases.
    let (lib, accel) = setup();
    let mut desc = PipelineDesc {
        raygen: "RG".into(),
        miss: vec![None],
        hit_groups: vec![None],
        callables: vec![None],
        max_recursion_depth: 1,
        max_payload_size: None,
        max_attribute_size: None,
        flags: 0,
    };
    let p = Pipeline::new(lib.reflection.clone(), lib.code(), &desc).unwrap();
    let mut b = bind(&p, &accel);
    let stats = dispatch(&p, &mut b, [3, 2, 1], &DispatchOptions::default()).expect("runs");
    assert_eq!(stats.rays, 6);
    let out = b.texture("Output").unwrap();
    for (x, y) in [(0, 0), (0, 1), (2, 0)] {
        assert_eq!(out.texel_f32(x, y), vec![0.0; 4], "pixel ({x}, {y})");
    }
    // The same tables with real records: the hit and the misses show (a control for the above).
    desc.miss = vec![Some("Miss".into())];
    desc.hit_groups = vec![Some(HitGroupDesc {
        closest_hit: Some("Hit".into()),
        ..Default::default()
    })];
    let p = Pipeline::new(lib.reflection.clone(), lib.code(), &desc).unwrap();
    let mut b = bind(&p, &accel);
    dispatch(&p, &mut b, [3, 2, 1], &DispatchOptions::default()).expect("runs");
    let out = b.texture("Output").unwrap();
    assert_eq!(out.texel_f32(0, 0)[2], 5.0);
    assert_eq!(out.texel_f32(0, 1), vec![-1.0; 4]);
}

#[test]
fn several_sources_make_one_library() {
    // Two sources compiled together: the second uses the first one's payload type, and an
    // error in the second names its own file.
    let mut sources = SourceMap::new();
    let a = sources.add("rg.hlsl", SHADER);
    let b = sources.add(
        "extra.hlsl",
        "[shader(\"closesthit\")]\nvoid Hit2(inout Payload p, BuiltInTriangleIntersectionAttributes a) { p.color = 2; }\n",
    );
    let lib = dxr_compiler::compile_files_with(
        &mut sources,
        &[a, b],
        &Options::default(),
        &mut dxr_compiler::NoIncludes,
    )
    .expect("compiles");
    assert!(lib.reflection.entry("Hit2").is_some());
    assert!(lib.reflection.entry("RG").is_some());
    let c = sources.add("bad.hlsl", "void f() { undefinedThing = 1; }\n");
    let diags = dxr_compiler::compile_files_with(
        &mut sources,
        &[a, c],
        &Options::default(),
        &mut dxr_compiler::NoIncludes,
    )
    .unwrap_err();
    assert!(
        diags.iter().any(|d| d.span.file == c && d.code == "E0200"),
        "{diags:?}"
    );
}

/// A panic inside a host function must not unwind into JIT code (that aborts the process): it
/// becomes the thread's error, naming the host function, the stage and the shader.
#[test]
fn a_panicking_host_function_is_a_runtime_error() {
    let (lib, accel) = setup();
    let p = pipeline(&lib, false).unwrap();
    for (host, stage, shader, failing) in [
        // Every thread traces a ray.
        (dxr_abi::HostFn::TraceRay, "raygeneration", "RG", 6..=6),
        // Only the closest-hit shader asks for a system value by host call (ObjectRayOrigin),
        // so the threads that miss succeed.
        (dxr_abi::HostFn::SysVal, "closesthit", "Hit", 1..=5),
    ] {
        let mut b = bind(&p, &accel);
        let opts = DispatchOptions {
            panic_in: Some(host),
            threads: Some(2),
            ..DispatchOptions::default()
        };
        match dispatch(&p, &mut b, [3, 2, 1], &opts) {
            Err(RuntimeError::Shader {
                message,
                pixel,
                failed_threads,
                ..
            }) => {
                assert_eq!(pixel, [0, 0, 0], "{message}");
                assert!(failing.contains(&failed_threads), "{failed_threads} failed");
                let want = format!(
                    "internal error: the runtime's `{}` host function panicked (a panic injected for testing (DispatchOptions::panic_in)) in {stage} shader `{shader}`",
                    host.name()
                );
                assert!(message.starts_with(&want), "{message}");
            }
            other => panic!("expected a shader error, got {other:?}"),
        }
    }
}

/// Opacity micromaps through the library API: the setup's triangle, non-opaque, with a hit
/// group whose any-hit shader ignores every hit. With a 2-state map the any-hit shader never
/// runs: an opaque micromap commits the hit (the closest-hit colour shows), a transparent one
/// lets the ray through (the miss colour). Without the pipeline flag a micromap is an error.
#[test]
fn opacity_micromaps_from_the_library_api() {
    use dxr_scene::{
        Blas, BlasGeometry, Geometry, GeometryOmm, Instance, OmmFormat, OpacityMicromap,
        TriangleBlas,
    };
    let (lib, _) = setup();
    let mesh = TriangleMesh {
        positions: vec![[0.0, 0.0, 5.0], [2.0, 2.0, 5.0], [2.0, 0.0, 5.0]],
        indices: vec![[0, 1, 2]],
    };
    let accel = |state: u8| {
        let map = OpacityMicromap::from_states(OmmFormat::TwoState, 2, &[state; 16]).unwrap();
        let blas = Blas {
            geometries: vec![BlasGeometry {
                geometry: Geometry::Triangles(TriangleBlas::build(&mesh).unwrap()),
                opaque: false,
                no_duplicate_anyhit: false,
                omm: Some(GeometryOmm {
                    array: Arc::new(vec![map]),
                    indices: None,
                    base: 0,
                }),
            }],
        };
        Arc::new(AccelerationStructure::from_instances(vec![Instance {
            transform: dxr_scene::IDENTITY,
            id: 0,
            mask: 0xFF,
            contribution: 0,
            flags: 0,
            blas: Some(Arc::new(blas)),
        }]))
    };
    let desc = |flags| PipelineDesc {
        raygen: "RG".into(),
        miss: vec![Some("Miss".into())],
        hit_groups: vec![Some(HitGroupDesc {
            closest_hit: Some("Hit".into()),
            any_hit: Some("Filter".into()),
            ..Default::default()
        })],
        callables: vec![],
        max_recursion_depth: 1,
        max_payload_size: None,
        max_attribute_size: None,
        flags,
    };
    let allow = dxr_runtime::pipeline_flags::ALLOW_OPACITY_MICROMAPS;
    let p = Pipeline::new(lib.reflection.clone(), lib.code(), &desc(allow)).unwrap();
    for (state, hit) in [(1u8, true), (0, false)] {
        let a = accel(state);
        let mut b = bind(&p, &a);
        let stats = dispatch(&p, &mut b, [3, 2, 1], &DispatchOptions::default()).expect("runs");
        let out = b.texture("Output").unwrap();
        // Pixel (0, 0) at (0.5, 0.25) is on the triangle.
        assert_eq!(out.texel_f32(0, 0)[2] == 5.0, hit, "state {state}");
        assert_eq!(out.texel_f32(0, 0) == vec![-1.0; 4], !hit, "state {state}");
        assert!(stats.omm_resolved >= 1, "{stats:?}");
        assert_eq!(stats.any_hit_saved, stats.omm_resolved, "{stats:?}");
    }
    let p = Pipeline::new(lib.reflection.clone(), lib.code(), &desc(0)).unwrap();
    let a = accel(1);
    let mut b = bind(&p, &a);
    let e = dispatch(&p, &mut b, [3, 2, 1], &DispatchOptions::default()).unwrap_err();
    assert!(e.to_string().contains("ALLOW_OPACITY_MICROMAPS"), "{e}");
}
