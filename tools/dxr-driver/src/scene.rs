//! The run's scene as acceleration structures, and its pipeline description.

use super::*;

/// The pipeline a run describes, with defaults from the library: the only ray-generation entry,
/// every miss entry in source order, one hit group per closest-hit entry in source order.
pub fn pipeline_desc(run: &Run, lib: &Library) -> Result<PipelineDesc, RunError> {
    let of = |s: Stage| -> Vec<String> {
        lib.reflection
            .entries
            .iter()
            .filter(|e| e.stage == s)
            .map(|e| e.name.clone())
            .collect()
    };
    let p = run.spec.pipeline.clone().unwrap_or_default();
    let raygen = match p.raygen {
        Some(r) => r,
        None => {
            let mut rg = of(Stage::RayGeneration);
            if rg.is_empty() {
                rg = of(Stage::Compute);
            }
            match rg.as_slice() {
                [one] => one.clone(),
                [] => {
                    return Err(RunError::RunFile(format!(
                        "{}: no raygeneration or compute shader to run",
                        run.shader_path.display()
                    )))
                }
                _ => {
                    return Err(RunError::RunFile(format!(
                        "{}: several shaders could run ({}); name one in [pipeline] raygen",
                        run.shader_path.display(),
                        rg.join(", ")
                    )))
                }
            }
        }
    };
    if lib
        .reflection
        .entry(&raygen)
        .is_some_and(|e| e.stage == Stage::Compute)
    {
        // A compute dispatch has no shader tables.
        return Ok(PipelineDesc {
            raygen,
            miss: Vec::new(),
            hit_groups: Vec::new(),
            callables: Vec::new(),
            max_recursion_depth: 0,
            max_payload_size: None,
            max_attribute_size: None,
            flags: 0,
        });
    }
    let records = |list: Option<Vec<runfile::RecordSpec>>, stage: Stage, key: &str| {
        let list = list.unwrap_or_else(|| {
            of(stage)
                .into_iter()
                .map(runfile::RecordSpec::Name)
                .collect()
        });
        list.into_iter()
            .enumerate()
            .map(|(i, r)| {
                Ok(Some(match r {
                    runfile::RecordSpec::Name(n) => dxr_runtime::ShaderRecord::from(n),
                    runfile::RecordSpec::Record(t) => {
                        let mut local = Vec::new();
                        for (name, v) in t.local.iter().flatten() {
                            let words = runfile::value_words(v).map_err(|e| {
                                RunError::RunFile(format!(
                                    "[pipeline] {key}[{i}].local.{name}: {e}"
                                ))
                            })?;
                            local.push((name.clone(), words));
                        }
                        dxr_runtime::ShaderRecord {
                            shader: t.shader,
                            local,
                        }
                    }
                }))
            })
            .collect::<Result<Vec<_>, RunError>>()
    };
    let miss = records(p.miss, Stage::Miss, "miss")?;
    let hit_groups = match p.hit_groups {
        Some(h) => h
            .into_iter()
            .enumerate()
            .map(|(i, h)| {
                let mut local = Vec::new();
                for (name, v) in h.local.iter().flatten() {
                    let words = runfile::value_words(v).map_err(|e| {
                        RunError::RunFile(format!("[pipeline] hit_groups[{i}].local.{name}: {e}"))
                    })?;
                    local.push((name.clone(), words));
                }
                Ok(Some(HitGroupDesc {
                    closest_hit: h.closest_hit,
                    any_hit: h.any_hit,
                    intersection: h.intersection,
                    local,
                }))
            })
            .collect::<Result<Vec<_>, RunError>>()?,
        // Hit-group subobjects of the library, in declaration order.
        None if lib
            .reflection
            .subobjects
            .iter()
            .any(|s| s.kind.ends_with("HitGroup")) =>
        {
            let name = |s: &dxr_abi::Subobject, i: usize| match s.args.get(i) {
                Some(dxr_abi::SubobjectArg::Str(n)) if !n.is_empty() => Some(n.clone()),
                _ => None,
            };
            lib.reflection
                .subobjects
                .iter()
                .filter(|s| s.kind.ends_with("HitGroup"))
                .map(|s| {
                    Some(HitGroupDesc {
                        any_hit: name(s, 0),
                        closest_hit: name(s, 1),
                        intersection: name(s, 2),
                        ..Default::default()
                    })
                })
                .collect()
        }
        None => {
            let (ch, ah, is) = (
                of(Stage::ClosestHit),
                of(Stage::AnyHit),
                of(Stage::Intersection),
            );
            if ch.len() <= 1 && ah.len() <= 1 && is.len() <= 1 {
                // One of each at most: one hit group with all of them.
                let g = HitGroupDesc {
                    closest_hit: ch.into_iter().next(),
                    any_hit: ah.into_iter().next(),
                    intersection: is.into_iter().next(),
                    ..Default::default()
                };
                vec![Some(g)]
            } else {
                ch.into_iter()
                    .map(|n| {
                        Some(HitGroupDesc {
                            closest_hit: Some(n),
                            ..Default::default()
                        })
                    })
                    .collect()
            }
        }
    };
    let callables = records(p.callables, Stage::Callable, "callables")?;
    // The library's own subobjects give the configs the run file leaves out.
    let subobject = |kind: &str| lib.reflection.subobjects.iter().find(|s| s.kind == kind);
    let int = |s: &dxr_abi::Subobject, i: usize| match s.args.get(i) {
        Some(dxr_abi::SubobjectArg::Int(v)) => u32::try_from(*v).ok(),
        _ => None,
    };
    let shader_config = subobject("RaytracingShaderConfig");
    let pipeline_config =
        subobject("RaytracingPipelineConfig").or_else(|| subobject("RaytracingPipelineConfig1"));
    Ok(PipelineDesc {
        raygen,
        miss,
        hit_groups,
        callables,
        max_recursion_depth: p
            .max_recursion_depth
            .or_else(|| pipeline_config.and_then(|s| int(s, 0)))
            .unwrap_or(1),
        max_payload_size: p
            .max_payload_size
            .or_else(|| shader_config.and_then(|s| int(s, 0))),
        max_attribute_size: p
            .max_attribute_size
            .or_else(|| shader_config.and_then(|s| int(s, 1))),
        flags: match p.flags.as_deref() {
            Some(f) => pipeline_flags(f)?,
            // `RaytracingPipelineConfig1 { depth, flags }` in the library.
            None => subobject("RaytracingPipelineConfig1")
                .and_then(|s| int(s, 1))
                .unwrap_or(0),
        },
    })
}

fn pipeline_flags(flags: &[String]) -> Result<u32, RunError> {
    let mut out = 0;
    for f in flags {
        out |= match f.as_str() {
            "skip_triangles" => dxr_runtime::pipeline_flags::SKIP_TRIANGLES,
            "skip_procedural_primitives" => dxr_runtime::pipeline_flags::SKIP_PROCEDURAL_PRIMITIVES,
            "allow_opacity_micromaps" => dxr_runtime::pipeline_flags::ALLOW_OPACITY_MICROMAPS,
            other => {
                return Err(RunError::RunFile(format!(
                    "[pipeline] flags: unknown flag \"{other}\" (skip_triangles, skip_procedural_primitives, allow_opacity_micromaps)"
                )))
            }
        };
    }
    Ok(out)
}

/// The mesh a run's scene describes.
pub fn scene_mesh(run: &Run) -> Result<TriangleMesh, RunError> {
    scene_mesh_full(run).map(|(m, _)| m)
}

/// The mesh a run's scene describes, with its attributes and materials.
pub fn scene_mesh_full(run: &Run) -> Result<(TriangleMesh, MeshAttributes), RunError> {
    let s = run.spec.scene.clone().unwrap_or_default();
    if let Some(f) = &s.file {
        return mesh::load_full(&run.base_dir.join(f))
            .map_err(|e| RunError::RunFile(format!("[scene] file: {e}")));
    }
    scene_inline_mesh(&s).map(|m| (m, MeshAttributes::default()))
}

pub(super) fn scene_inline_mesh(s: &runfile::SceneSpec) -> Result<TriangleMesh, RunError> {
    let s = s.clone();
    match (s.geometry.as_deref(), s.positions, s.indices) {
        (Some("default") | None, None, None) => Ok(default_scene()),
        (None, Some(positions), Some(indices)) => Ok(TriangleMesh { positions, indices }),
        (Some(g), None, None) => Err(RunError::RunFile(format!(
            "[scene] geometry = \"{g}\": only \"default\" or inline `positions` and `indices` are supported"
        ))),
        _ => Err(RunError::RunFile(
            "[scene] needs either geometry = \"default\" or both `positions` and `indices`".into(),
        )),
    }
}

/// A geometry's opacity micromap array from its run-file table.
fn omm_of(o: &crate::runfile::OmmSpec, triangles: usize) -> Result<dxr_scene::GeometryOmm, String> {
    let mut maps = Vec::new();
    for (i, m) in o.maps.iter().enumerate() {
        let format = match m.format {
            2 => dxr_scene::OmmFormat::TwoState,
            4 => dxr_scene::OmmFormat::FourState,
            f => return Err(format!("map {i}: format {f}: give 2 or 4 (states)")),
        };
        maps.push(
            dxr_scene::OpacityMicromap::from_states(format, m.level, &m.states)
                .map_err(|e| format!("map {i}: {e}"))?,
        );
    }
    let g = dxr_scene::GeometryOmm {
        array: Arc::new(maps),
        indices: o.indices.clone(),
        base: o.base,
    };
    g.validate(triangles)?;
    Ok(g)
}

pub(super) fn instance_flags(flags: &[String]) -> Result<u32, RunError> {
    let mut out = 0;
    for f in flags {
        out |= match f.as_str() {
            "cull_disable" => 0x1,
            "front_ccw" => 0x2,
            "force_opaque" => 0x4,
            "force_non_opaque" => 0x8,
            "force_omm_2_state" => 0x10,
            "disable_omms" => 0x20,
            other => {
                return Err(RunError::RunFile(format!(
                    "[[scene.instance]] flags: unknown flag \"{other}\" (cull_disable, front_ccw, force_opaque, force_non_opaque, force_omm_2_state, disable_omms)"
                )))
            }
        };
    }
    Ok(out)
}

/// The acceleration structure a run describes: `[[scene.blas]]` and `[[scene.instance]]`, or the
/// single mesh of [`scene_mesh`] as one identity instance.
pub fn scene_accel(run: &Run) -> Result<AccelerationStructure, RunError> {
    scene_accel_full(run).map(|(a, _)| a)
}

/// [`scene_accel`] with the scene data shaders can read (`scene = "…"` buffers).
pub fn scene_accel_full(run: &Run) -> Result<(AccelerationStructure, SceneData), RunError> {
    scene_accel_with(run, &scene_build_options(run)?)
}

/// The run file's `[scene] bvh` and `intersection` settings.
pub fn scene_build_options(run: &Run) -> Result<BuildOptions, RunError> {
    let s = run.spec.scene.clone().unwrap_or_default();
    let mut o = BuildOptions::default();
    if let Some(q) = &s.bvh {
        o.quality = BvhQuality::from_name(q).ok_or_else(|| {
            RunError::RunFile(format!(
                "[scene] bvh = \"{q}\": expected \"fast\", \"medium\" or \"high\""
            ))
        })?;
    }
    if let Some(t) = &s.intersection {
        o.test = TriangleTest::from_name(t).ok_or_else(|| {
            RunError::RunFile(format!(
                "[scene] intersection = \"{t}\": expected \"watertight\", \"fast\" or \"reference\""
            ))
        })?;
    }
    Ok(o)
}

/// [`scene_accel_full`] with explicit build options (the command line's overrides applied).
pub fn scene_accel_with(
    run: &Run,
    options: &BuildOptions,
) -> Result<(AccelerationStructure, SceneData), RunError> {
    let s = run.spec.scene.clone().unwrap_or_default();
    let mut data = SceneData::default();
    if s.instance.is_empty() {
        let (mesh, attrs) = scene_mesh_full(run)?;
        let a = AccelerationStructure::from_mesh_with(&mesh, options)
            .map_err(|e| RunError::RunFile(format!("scene: {e}")))?;
        data.add_triangles(&mesh, &attrs);
        data.instance_geometry.push(0);
        return Ok((a, data));
    }
    let mut blases = std::collections::HashMap::new();
    for b in &s.blas {
        let mut geometries = Vec::new();
        let first_record = data.geometries.len() as u32;
        for (gi, g) in b.geometry.iter().enumerate() {
            let where_ = format!("[[scene.blas]] \"{}\" geometry {gi}", b.name);
            let mut tri = |m: TriangleMesh, attrs: MeshAttributes| {
                // The build checks every index before the scene data reads any vertex.
                let g = dxr_scene::TriangleBlas::build_with(&m, options)
                    .map(dxr_scene::Geometry::Triangles)
                    .map_err(|e| RunError::RunFile(format!("{where_}: {e}")))?;
                data.add_triangles(&m, &attrs);
                Ok::<_, RunError>(g)
            };
            let geometry = match (&g.positions, &g.indices, &g.aabbs, g.default) {
                _ if g.file.is_some() => {
                    let f = g.file.as_deref().unwrap_or_default();
                    let (m, attrs) = mesh::load_full(&run.base_dir.join(f))
                        .map_err(|e| RunError::RunFile(format!("{where_}: {e}")))?;
                    tri(m, attrs)?
                }
                (Some(p), Some(i), None, false) => tri(
                    TriangleMesh {
                        positions: p.clone(),
                        indices: i.clone(),
                    },
                    MeshAttributes::default(),
                )?,
                // Non-indexed: consecutive position triples are triangles.
                (Some(p), None, None, false) => {
                    if p.len() % 3 != 0 {
                        return Err(RunError::RunFile(format!(
                            "{where_}: non-indexed `positions` need a multiple of 3 vertices, got {}",
                            p.len()
                        )));
                    }
                    let n = p.len() as u32 / 3;
                    tri(
                        TriangleMesh {
                            positions: p.clone(),
                            indices: (0..n).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect(),
                        },
                        MeshAttributes::default(),
                    )?
                }
                (None, None, None, true) => tri(default_scene(), MeshAttributes::default())?,
                (None, None, Some(a), false) => {
                    data.add_procedural();
                    dxr_scene::Geometry::Aabbs(
                        dxr_scene::AabbBlas::build_with(a, options)
                            .map_err(|e| RunError::RunFile(format!("{where_}: {e}")))?,
                    )
                }
                _ => {
                    return Err(RunError::RunFile(format!(
                        "{where_}: give `positions` (with `indices`, or non-indexed), or `aabbs`, or `default = true`"
                    )))
                }
            };
            let omm = match (&g.omm, &geometry) {
                (None, _) => None,
                (Some(o), dxr_scene::Geometry::Triangles(t)) => Some(
                    omm_of(o, t.len())
                        .map_err(|e| RunError::RunFile(format!("{where_}: omm: {e}")))?,
                ),
                (Some(_), dxr_scene::Geometry::Aabbs(_)) => {
                    return Err(RunError::RunFile(format!(
                        "{where_}: opacity micromaps belong to triangles, not procedural boxes"
                    )))
                }
            };
            geometries.push(dxr_scene::BlasGeometry {
                geometry,
                opaque: g.opaque,
                no_duplicate_anyhit: g.no_duplicate_anyhit,
                omm,
            });
        }
        blases.insert(
            b.name.clone(),
            (Arc::new(dxr_scene::Blas { geometries }), first_record),
        );
    }
    let mut instances = Vec::new();
    for (i, inst) in s.instance.iter().enumerate() {
        let (blas, record) = match inst.blas.as_deref() {
            None => (None, u32::MAX),
            Some(name) => {
                let (b, r) = blases.get(name).cloned().ok_or_else(|| {
                    RunError::RunFile(format!(
                        "[[scene.instance]] {i}: no [[scene.blas]] named \"{name}\""
                    ))
                })?;
                (Some(b), r)
            }
        };
        data.instance_geometry.push(record);
        let mut transform = inst.transform.unwrap_or(dxr_scene::IDENTITY);
        if let Some(t) = inst.translate {
            for r in 0..3 {
                transform[r][3] += t[r];
            }
        }
        instances.push(dxr_scene::Instance {
            transform,
            id: inst.id.unwrap_or(i as u32) & 0xFF_FFFF,
            mask: inst.mask.unwrap_or(0xFF) & 0xFF,
            contribution: inst.contribution.unwrap_or(0) & 0xFF_FFFF,
            flags: instance_flags(&inst.flags)?,
            blas,
        });
    }
    Ok((AccelerationStructure::from_instances(instances), data))
}

pub(super) fn wants_scene_data(run: &Run) -> bool {
    run.spec.buffers.values().any(|b| b.scene.is_some())
}
