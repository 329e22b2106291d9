//! Rendering a run: compile, build, bind, dispatch, read back, with the timings of each phase.

use super::*;

/// Options from the command line that override the run file.
#[derive(Clone, Debug, Default)]
pub struct RenderOptions {
    /// Override the dispatch width.
    pub width: Option<u32>,
    /// Override the dispatch height.
    pub height: Option<u32>,
    /// Worker threads.
    pub threads: Option<usize>,
    /// Cranelift optimization level.
    pub opt_level: OptLevel,
    /// Counts finished dispatch tiles (for a progress bar).
    pub progress: Option<Arc<dxr_runtime::Progress>>,
    /// `--dispatch W×H×D`: run over this grid (thread groups for a compute shader) with an
    /// empty scene unless the run file describes one, and no output image required.
    pub dispatch: Option<[u32; 3]>,
    /// `--buffer NAME=COUNT`: element counts of writable buffers the run file does not fill.
    pub buffer_counts: Vec<(String, u32)>,
    /// `printf` lines to keep (the lowest threads' first ones); `None`: the runtime's default.
    pub print_limit: Option<usize>,
    /// Keep only the `printf` lines of the thread at this dispatch index.
    pub print_filter: Option<[u32; 3]>,
    /// Log the pipeline's events for the thread at this dispatch index (`--trace`).
    pub trace: Option<[u32; 3]>,
    /// Loop iterations a dispatch thread may run (`--loop-limit`); `None`: the runtime's
    /// default.
    pub loop_limit: Option<u64>,
    /// Lanes per wave (`--wave-size`); `None`: the runtime's default (32).
    pub wave_size: Option<u32>,
    /// `--bvh`: overrides the run file's `[scene] bvh`.
    pub bvh_quality: Option<dxr_scene::BvhQuality>,
    /// `--intersection`: overrides the run file's `[scene] intersection`.
    pub intersection: Option<dxr_scene::TriangleTest>,
    /// `--math`: overrides the run file's `math`.
    pub math: Option<MathMode>,
    /// `--backend`: native code (the default) or the IR interpreter.
    pub backend: Backend,
    /// Bytes the run may allocate for textures and buffers (`--memory-limit`); `None`: half
    /// the physical memory ([`crate::budget::default_memory_limit`]).
    pub memory_limit: Option<u64>,
    /// `--traversal visitor`: see [`dxr_runtime::DispatchOptions::visitor_traversal`].
    pub visitor_traversal: bool,
    /// `--no-reorder`: `dx::MaybeReorderThread` does nothing (see
    /// [`dxr_runtime::DispatchOptions::reorder`]); the results are the same.
    pub no_reorder: bool,
    /// `--no-packets`: ray-generation threads trace one ray at a time (see
    /// [`dxr_runtime::DispatchOptions::packets`]); the results are the same.
    pub no_packets: bool,
    /// `--heatmap KIND`: count what each thread's rays did and return that as
    /// [`Rendered::heatmap`].
    pub heatmap: Option<crate::HeatmapKind>,
    /// `--shard I/N` as `(I - 1, N)`: run every N-th tile (see
    /// [`dxr_runtime::DispatchOptions::shard`]); the image holds only those tiles.
    pub shard: Option<(u32, u32)>,
}

/// The `printf` log as the CLI prints it: `[x, y, z] Entry: text`, a line per printed line,
/// then how many lines the limit dropped.
pub fn print_lines(log: &dxr_runtime::PrintLog) -> Vec<String> {
    let mut out = Vec::new();
    for p in &log.lines {
        let [x, y, z] = p.index;
        let text = p.text.strip_suffix('\n').unwrap_or(&p.text);
        for line in text.split('\n') {
            out.push(format!("[{x}, {y}, {z}] {}: {line}", p.shader));
        }
    }
    if log.dropped > 0 {
        out.push(format!(
            "… {} more printf lines not kept (--printf-limit)",
            log.dropped
        ));
    }
    out
}

/// Time per phase of a render.
#[derive(Clone, Copy, Debug, Default)]
pub struct PhaseTimings {
    /// Running the preprocessor.
    pub preprocess: Duration,
    /// Reading mesh files.
    pub load: Duration,
    /// Lexing and parsing.
    pub parse: Duration,
    /// Semantic checks and lowering.
    pub check: Duration,
    /// Cranelift.
    pub jit: Duration,
    /// BVH construction.
    pub bvh: Duration,
    /// Where the triangle structures' build time went.
    pub bvh_phases: dxr_scene::BuildPhases,
    /// DispatchRays.
    pub dispatch: Duration,
}

/// The result of a render.
pub struct Rendered {
    /// The output texture (`None` when the shader declares none, which only a `--dispatch`
    /// or compute run allows).
    pub image: Option<Texture>,
    /// Dispatch statistics.
    pub stats: DispatchStats,
    /// Phase timings.
    pub timings: PhaseTimings,
    /// Where the run file says to write the image, if it says.
    pub output_file: Option<PathBuf>,
    /// Rendered compiler warnings (may be empty).
    pub warnings: String,
    /// The contents of every writable buffer after the dispatch.
    pub buffers: Vec<BufferDump>,
    /// The hidden counter of every writable buffer after the dispatch.
    pub counters: Vec<(String, u32)>,
    /// With [`RenderOptions::heatmap`], its values over the launch grid's first slice (for a
    /// compute launch, over its threads).
    pub heatmap: Option<crate::Heatmap>,
    /// The camera the run's camera fields were filled from (for drawing a ray tree over the
    /// image, [`crate::draw_ray_tree`]).
    pub camera: crate::CameraView,
    /// The launch size (thread groups for a compute launch).
    pub launch: [u32; 3],
    /// The texels one tile index covers (see [`crate::shard::ShardHeader::cell`]).
    pub cell: [u32; 2],
}

/// Compiles, builds the scene, binds everything and dispatches.
pub fn render(run: &Run, opts: &RenderOptions) -> Result<Rendered, RunError> {
    let (lib, sources) = compile_run_for(run, opts.opt_level, opts.math, opts.backend)?;
    let mut warnings = render_diagnostics(&sources, &lib.warnings);
    let desc = pipeline_desc(run, &lib)?;
    let pipeline =
        Pipeline::new(lib.reflection.clone(), lib.code(), &desc).map_err(RunError::Runtime)?;
    let d = run.spec.dispatch.clone().unwrap_or_default();
    let launch = lib.reflection.entry(&desc.raygen);
    let compute = launch.is_some_and(|e| e.stage == Stage::Compute);
    let numthreads = launch.map_or([1, 1, 1], |e| e.numthreads);
    // A compute dispatch counts thread groups; one group unless told otherwise.
    let fallback = if compute { 1 } else { 512 };
    let [width, height, depth] = match opts.dispatch {
        Some(g) => g,
        None => [
            opts.width.or(d.width).unwrap_or(fallback),
            opts.height.or(d.height).unwrap_or(fallback),
            d.depth.unwrap_or(1),
        ],
    };
    if opts.shard.is_some() && depth != 1 {
        return Err(RunError::Usage(
            "--shard splits the tiles of one image: the launch depth must be 1".into(),
        ));
    }
    if width == 0 || height == 0 || depth == 0 {
        return Err(RunError::RunFile(
            "the dispatch size must be at least 1×1×1".into(),
        ));
    }
    // The thread grid: what textures and default buffer sizes follow.
    let grid = [
        width as u64 * numthreads[0] as u64,
        height as u64 * numthreads[1] as u64,
        depth as u64 * numthreads[2] as u64,
    ];
    let threads_total = grid.iter().product::<u64>();
    // A thread index past the grid selects nothing: say so rather than print nothing.
    for (flag, at) in [("--printf-at", opts.print_filter), ("--trace", opts.trace)] {
        if let Some(i) = at {
            if (0..3).any(|k| i[k] as u64 >= grid[k]) {
                warnings.push_str(&format!(
                    "warning: {flag} {},{},{} is outside the {}×{}×{} dispatch grid: nothing is selected\n",
                    i[0], i[1], i[2], grid[0], grid[1], grid[2]
                ));
            }
        }
    }
    // DXR's limit, checked before anything is sized by the grid (the runtime checks it too).
    if !compute && threads_total > 1 << 30 {
        return Err(RunError::RunFile(format!(
            "the dispatch grid {width}×{height}×{depth} has {threads_total} threads; DXR allows at most 2^30"
        )));
    }

    let mut bindings = Bindings::new(&pipeline);
    let layout = bindings.layout().to_vec();
    let first_of = |pred: &dyn Fn(&BindingKind) -> bool| {
        layout
            .iter()
            .find(|b| pred(&b.kind))
            .map(|b| b.name.clone())
    };

    // Scene → the acceleration structure binding.
    let t_load = Instant::now();
    let gltf = run
        .spec
        .scene
        .as_ref()
        .and_then(|s| s.file.as_deref())
        .filter(|f| {
            let f = f.to_lowercase();
            f.ends_with(".gltf") || f.ends_with(".glb")
        });
    let single = gltf.is_none()
        && run
            .spec
            .scene
            .as_ref()
            .is_none_or(|s| s.instance.is_empty());
    // `--dispatch` without a [scene]: an empty acceleration structure, every ray misses.
    let empty = opts.dispatch.is_some() && run.spec.scene.is_none();
    let mut build = scene_build_options(run)?;
    if let Some(q) = opts.bvh_quality {
        build.quality = q;
    }
    if let Some(t) = opts.intersection {
        build.test = t;
    }
    let mut load_time = std::time::Duration::ZERO;
    let mut t_bvh = Instant::now();
    // The BVH builder runs on rayon: on the render's thread count, as the dispatch does.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads.unwrap_or(0))
        .build()
        .map_err(|e| RunError::RunFile(format!("cannot start worker threads: {e}")))?;
    let (accel, scene_data) = pool.install(|| -> Result<_, RunError> {
        Ok(if empty {
            (
                AccelerationStructure::from_instances(Vec::new()),
                SceneData::default(),
            )
        } else if single {
            let (mesh, attrs) = scene_mesh_full(run)?;
            load_time = t_load.elapsed();
            t_bvh = Instant::now();
            let a = AccelerationStructure::from_mesh_with(&mesh, &build)
                .map_err(|e| RunError::RunFile(format!("scene: {e}")))?;
            // Scene buffers only when a shader binding asks for them (they copy every vertex).
            let mut data = SceneData::default();
            if wants_scene_data(run) {
                data.add_triangles(&mesh, &attrs);
                data.instance_geometry.push(0);
            }
            (a, data)
        } else if let Some(f) = gltf {
            let (instances, data) = mesh::load_gltf(&run.base_dir.join(f), &build)
                .map_err(|e| RunError::RunFile(format!("[scene] file: {e}")))?;
            load_time = t_load.elapsed();
            t_bvh = Instant::now();
            (AccelerationStructure::from_instances(instances), data)
        } else {
            scene_accel_with(run, &build)?
        })
    })?;
    let bounds = accel.tlas().bounds();
    warnings.push_str(&scene_warnings(accel.tlas(), empty));
    let bvh_time = t_bvh.elapsed();
    let bvh_phases = accel.tlas().build_phases();
    let scene = run.spec.scene.clone().unwrap_or_default();
    let accel_name = scene
        .accel
        .or_else(|| first_of(&|k| matches!(k, BindingKind::AccelerationStructure)));
    if let Some(name) = &accel_name {
        bindings
            .bind(name, Resource::AccelerationStructure(Arc::new(accel)))
            .map_err(|e| RunError::RunFile(format!("[scene] accel: {e}")))?;
    }

    let mut budget = crate::budget::Budget::new(
        opts.memory_limit
            .unwrap_or_else(crate::budget::default_memory_limit),
    );
    // Output texture, as large as the thread grid.
    let out = run.spec.output.clone().unwrap_or_default();
    let tex_name = out
        .texture
        .clone()
        .or_else(|| first_of(&|k| matches!(k, BindingKind::RwTexture2D { .. })));
    if tex_name.is_none() && opts.dispatch.is_none() && !compute {
        return Err(RunError::RunFile(
            "the shader declares no RWTexture2D to render into (use --dispatch to run it for its buffers)"
                .into(),
        ));
    }
    if let Some(tex_name) = &tex_name {
        let texel = match layout.iter().find(|b| &b.name == tex_name).map(|b| &b.kind) {
            Some(BindingKind::RwTexture2D { texel }) => *texel,
            _ => {
                return Err(RunError::RunFile(format!(
                    "[output] texture = \"{tex_name}\": the shader declares no RWTexture2D of that name"
                )))
            }
        };
        let (tw, th) = (grid[0].min(1 << 16) as u32, grid[1].min(1 << 16) as u32);
        budget.take(
            &format!("the output texture `{tex_name}` ({tw}×{th})"),
            tw as u64 * th as u64,
            4 * texel.components.max(1) as u64,
        )?;
        bindings
            .bind(tex_name, Resource::Texture2D(Texture::new(tw, th, texel)))
            .map_err(RunError::Runtime)?;
    }

    // Camera → named cbuffer fields.
    let mut cam = run.spec.camera.clone().unwrap_or_else(default_camera);
    if cam.auto {
        if let Some((lo, hi)) = bounds {
            frame(
                &mut cam,
                Vec3::from_array(lo),
                Vec3::from_array(hi),
                width as f32 / height as f32,
            );
        }
    }
    let fields = cam.fields.clone().unwrap_or_default();
    let has_field = |n: &str| {
        layout.iter().any(|b| match &b.kind {
            BindingKind::ConstantBuffer { fields, .. } => fields.iter().any(|f| f.name == n),
            _ => false,
        })
    };
    let aspect = width as f32 / height as f32;
    let (near, far) = (cam.near.unwrap_or(0.01), cam.far.unwrap_or(1000.0));
    if !(cam.vfov > 0.0 && cam.vfov < 180.0 && near > 0.0 && far > near) {
        return Err(RunError::RunFile(format!(
            "[camera]: vfov must lie in (0, 180) degrees and 0 < near < far (vfov {}, near {near}, far {far})",
            cam.vfov
        )));
    }
    let (u, v, w) = camera_basis(&cam, aspect);
    let camera = crate::CameraView {
        position: Vec3::from_array(cam.position),
        u,
        v,
        w,
    };
    let field_words = |n: &str| {
        layout.iter().find_map(|b| match &b.kind {
            BindingKind::ConstantBuffer { fields, .. } => {
                fields.iter().find(|f| f.name == n).map(|f| f.words())
            }
            _ => None,
        })
    };
    let p = cam.position;
    // A float4 position gets w = 1.
    let position = if fields
        .position
        .as_deref()
        .or(Some("wsCamPos"))
        .and_then(field_words)
        == Some(4)
    {
        vec![p[0], p[1], p[2], 1.0]
    } else {
        p.to_vec()
    };
    let ivp = inverse_view_projection(&cam, aspect).to_vec();
    // A field named in [camera] fields must exist; the default names are filled when declared.
    for (named, default, value) in [
        (&fields.position, "wsCamPos", position),
        (&fields.u, "wsCamU", u.to_array().to_vec()),
        (&fields.v, "wsCamV", v.to_array().to_vec()),
        (&fields.w, "wsCamW", w.to_array().to_vec()),
        (&fields.inverse_view_projection, "projectionToWorld", ivp),
    ] {
        let field = named.as_deref().unwrap_or(default);
        if named.is_some() || has_field(field) {
            bindings
                .set_field_f32(field, &value)
                .map_err(|e| RunError::RunFile(format!("[camera] fields: {e}")))?;
        }
    }
    // Other cbuffer values.
    for (name, value) in &run.spec.cbuffer {
        let scalar = layout.iter().find_map(|b| match &b.kind {
            BindingKind::ConstantBuffer { fields, .. } => {
                fields.iter().find(|f| &f.name == name).map(|f| f.ty.scalar)
            }
            _ => None,
        });
        // Each value is converted to the field's scalar type (`scale = 3` into a float field is
        // 3.0); 64-bit fields take two words a value.
        let words = match scalar {
            Some(k) if k.words() == 2 => runfile::value_numbers(value).and_then(|nums| {
                dxr_abi::encode_elements(&[k, dxr_runtime::ElemScalar::High], &nums)
            }),
            Some(k) => {
                runfile::value_numbers(value).and_then(|nums| dxr_abi::encode_elements(&[k], &nums))
            }
            None => runfile::value_words(value),
        }
        .map_err(|e| RunError::RunFile(format!("[cbuffer] {name}: {e}")))?;
        bindings
            .set_field(name, &words)
            .map_err(|e| RunError::RunFile(format!("[cbuffer] {name}: {e}")))?;
    }

    for (name, _) in &opts.buffer_counts {
        let writable = layout.iter().any(|b| {
            &b.name == name
                && matches!(
                    b.kind,
                    BindingKind::Buffer { writable: true, .. }
                        | BindingKind::ByteAddressBuffer { writable: true }
                )
        });
        if !writable {
            return Err(RunError::RunFile(format!(
                "--buffer {name}: the shader declares no writable buffer of that name"
            )));
        }
    }
    let rw_count = |name: &str| {
        opts.buffer_counts
            .iter()
            .find(|(n, _)| n == name)
            .map_or(threads_total, |(_, c)| *c as u64)
    };
    bind_resources(
        run,
        &mut bindings,
        &layout,
        &scene_data,
        &rw_count,
        &mut budget,
    )?;

    let stats = dxr_runtime::dispatch(
        &pipeline,
        &mut bindings,
        [width, height, depth],
        &DispatchOptions {
            threads: opts.threads,
            progress: opts.progress.clone(),
            print_limit: opts
                .print_limit
                .unwrap_or(DispatchOptions::default().print_limit),
            print_filter: opts.print_filter,
            trace: opts.trace,
            loop_limit: opts
                .loop_limit
                .unwrap_or(DispatchOptions::default().loop_limit),
            wave_size: opts
                .wave_size
                .unwrap_or(DispatchOptions::default().wave_size),
            visitor_traversal: opts.visitor_traversal,
            reorder: !opts.no_reorder,
            packets: !opts.no_packets,
            heatmap: opts.heatmap.is_some(),
            shard: opts.shard,
            ..Default::default()
        },
    )
    .map_err(|mut e| {
        // A fault the runtime can place in the source: name the file and line.
        if let dxr_runtime::RuntimeError::Shader {
            message,
            source: Some(at),
            ..
        } = &mut e
        {
            if (at.file as usize) < sources.len() {
                let (name, lc) = sources.presumed(dxr_diag::FileId(at.file), at.offset);
                *message = format!("{message}\n  --> {name}:{}:{}", lc.line, lc.column);
            }
        }
        RunError::Runtime(e)
    })?;
    let mut counters = Vec::new();
    let mut buffers = Vec::new();
    for b in &layout {
        match &b.kind {
            BindingKind::Buffer {
                shape,
                writable: true,
                ..
            } => {
                if let Some(w) = bindings.buffer(&b.name) {
                    buffers.push(BufferDump {
                        name: b.name.clone(),
                        words: w.to_vec(),
                        shape: shape.clone(),
                    });
                }
                if let Some(c) = bindings.counter(&b.name) {
                    counters.push((b.name.clone(), c));
                }
            }
            BindingKind::ByteAddressBuffer { writable: true } => {
                if let Some(w) = bindings.buffer(&b.name) {
                    buffers.push(BufferDump {
                        name: b.name.clone(),
                        words: w.to_vec(),
                        shape: dxr_abi::ElemShape::Scalar(dxr_runtime::ElemScalar::Uint),
                    });
                }
            }
            _ => {}
        }
    }
    let image = tex_name.as_ref().and_then(|n| bindings.take_texture(n));
    let heatmap = opts
        .heatmap
        .map(|kind| crate::Heatmap::new(kind, &stats.heat, grid[0] as u32, grid[1] as u32));
    Ok(Rendered {
        heatmap,
        camera,
        launch: [width, height, depth],
        cell: if compute {
            [numthreads[0], numthreads[1]]
        } else {
            let t = DispatchOptions::default().tile;
            [t, t]
        },
        image,
        timings: PhaseTimings {
            preprocess: lib.timings.preprocess,
            load: load_time,
            parse: lib.timings.parse,
            check: lib.timings.check,
            jit: lib.timings.jit,
            bvh: bvh_time,
            bvh_phases,
            dispatch: stats.time,
        },
        stats,
        output_file: out.file.map(|f| run.base_dir.join(f)),
        warnings,
        buffers,
        counters,
    })
}

/// Binds `[buffers]`, `[textures]` and `[samplers]` from the run file; other buffers the shader
/// declares get one zero element and other samplers the default, so every resource exists.
/// Moves the camera back along its view direction until a bounding box fills the view.
pub fn frame(cam: &mut CameraSpec, lo: Vec3, hi: Vec3, aspect: f32) {
    let center = (lo + hi) * 0.5;
    let radius = ((hi - lo) * 0.5).length().max(1e-6);
    let mut dir = Vec3::from_array(cam.position) - Vec3::from_array(cam.look_at);
    if dir.length_squared() == 0.0 {
        dir = Vec3::new(0.0, 0.0, -1.0);
    }
    let half = (cam.vfov.to_radians() * 0.5)
        .tan()
        .min((cam.vfov.to_radians() * 0.5).tan() * aspect)
        .atan();
    let dist = radius / half.sin().max(1e-6);
    cam.look_at = center.to_array();
    cam.position = (center + dir.normalize() * dist).to_array();
}

/// What in a scene no ray can hit, counted once per bottom-level structure: triangles with
/// NaN or infinite coordinates (inactive), degenerate triangles, geometries without a
/// primitive, and a scene with nothing to hit at all (which renders silently as the miss
/// shader otherwise).
fn scene_warnings(tlas: &dxr_scene::Tlas, empty_by_design: bool) -> String {
    let mut seen = std::collections::HashSet::new();
    let (mut nonfinite, mut degenerate, mut empty_geometries, mut hittable) = (0u64, 0u64, 0, 0u64);
    for inst in &tlas.instances {
        let Some(blas) = &inst.desc.blas else {
            continue;
        };
        let first = seen.insert(Arc::as_ptr(blas));
        for g in &blas.geometries {
            match &g.geometry {
                dxr_scene::Geometry::Triangles(t) => {
                    let (n, d) = t.unhittable();
                    let active = t.len() as u64 - n as u64 - d as u64;
                    hittable += active;
                    if first {
                        nonfinite += n as u64;
                        degenerate += d as u64;
                        empty_geometries += (t.is_empty()) as u32;
                    }
                }
                dxr_scene::Geometry::Aabbs(_) => hittable += 1,
            }
        }
    }
    let mut out = String::new();
    if nonfinite > 0 {
        out += &format!(
            "warning: scene: {nonfinite} triangle{} with a NaN or infinite coordinate (inactive: never hit)\n",
            if nonfinite == 1 { "" } else { "s" }
        );
    }
    if degenerate > 0 {
        out += &format!(
            "warning: scene: {degenerate} degenerate triangle{} (collinear vertices: never hit)\n",
            if degenerate == 1 { "" } else { "s" }
        );
    }
    if empty_geometries > 0 {
        out += &format!(
            "warning: scene: {empty_geometries} geometr{} without triangles\n",
            if empty_geometries == 1 { "y" } else { "ies" }
        );
    }
    if hittable == 0 && !empty_by_design {
        out += "warning: scene: nothing a ray can hit (every ray runs the miss shader)\n";
    }
    out
}
