//! `dxr-run`: compile DXR HLSL and run it on the CPU.
//!
//! Exit codes: 0 success; 1 compile errors; 2 usage errors; 3 run-file, scene or IO errors;
//! 4 runtime faults.

use clap::{Parser, Subcommand, ValueEnum};
use dxr_compiler::OptLevel;
use dxr_diag::SourceMap;
use dxr_driver::{RenderOptions, RunError};
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "dxr-run",
    version,
    about = "Compile DXR HLSL shaders and run them on the CPU"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum DiagFormat {
    /// clang-style: location, source line and carets.
    Human,
    /// One line per diagnostic: `file:line:col: severity: message [code]`.
    Gnu,
    /// One line per diagnostic: `file(line,col): severity CODE: message`.
    Msvc,
    /// One JSON document on stdout (`"schema": 1`).
    Json,
    /// SARIF 2.1.0 on stdout, for GitHub code scanning.
    Sarif,
    /// GitHub Actions workflow commands on stdout.
    Github,
    /// JUnit XML on stdout (a test case per file), for CI test reports.
    Junit,
}

impl DiagFormat {
    fn report(self) -> dxr_driver::report::Format {
        use dxr_driver::report::Format as F;
        match self {
            DiagFormat::Human => F::Human,
            DiagFormat::Gnu => F::Gnu,
            DiagFormat::Msvc => F::Msvc,
            DiagFormat::Json => F::Json,
            DiagFormat::Sarif => F::Sarif,
            DiagFormat::Github => F::Github,
            // Not a per-diagnostic format: `check::junit` writes it.
            DiagFormat::Junit => F::Gnu,
        }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Compile a shader, build the scene, dispatch, and write the output texture as PNG.
    Render(Box<RenderArgs>),
    /// Compile and report diagnostics without running. Exit codes: 0 clean (warnings allowed),
    /// 1 errors (or warnings with -WX), 2 usage errors, 3 a file that cannot be read. DXC's
    /// one-dash spellings are accepted: -HV 2021 (= --hlsl-version), -WX (= --werror), -T, -E,
    /// -I, -D.
    Check {
        /// Shader files, run files or sample folders.
        #[arg(required_unless_present = "manifest")]
        files: Vec<PathBuf>,
        /// Check every entry of a check manifest (`dxr-check.toml`: globs with their -T -E -I
        /// -D -HV -WX, defaults inherited from `[defaults]`; spec/diagnostics.md), in parallel,
        /// and print a summary. The command line's options are the defaults' defaults.
        #[arg(long, value_name = "TOML")]
        manifest: Option<PathBuf>,
        /// Check only shard I of N (1 <= I <= N): a stable split of the files by the hash of
        /// their manifest-relative names, so N jobs check disjoint sets that cover the tree.
        #[arg(long, value_name = "I/N")]
        shard: Option<String>,
        /// Worker threads for checking several files (default: one per core).
        #[arg(long, value_parser = clap::value_parser!(u16).range(1..=1024))]
        threads: Option<u16>,
        /// Add an include directory.
        #[arg(short = 'I', value_name = "DIR")]
        include: Vec<PathBuf>,
        /// Define a macro: NAME or NAME=VALUE.
        #[arg(short = 'D', value_name = "NAME[=VALUE]")]
        define: Vec<String>,
        /// Require an entry point of this name (DXC's -E).
        #[arg(short = 'E', value_name = "NAME")]
        entry: Option<String>,
        /// Target profile (DXC's -T): lib_6_3 or later.
        #[arg(short = 'T', value_name = "PROFILE")]
        target: Option<String>,
        /// HLSL language version (DXC's -HV); the rules are HLSL 2021's.
        #[arg(long = "hlsl-version", value_name = "YEAR")]
        hlsl_version: Option<String>,
        /// Treat warnings as errors (DXC's -WX).
        #[arg(long = "werror")]
        werror: bool,
        /// DXC's -enable-16bit-types: `half` is a 16-bit float and `float16_t`, `int16_t`,
        /// `uint16_t` exist (SM 6.2; not run yet: reported as E0211).
        #[arg(long = "enable-16bit-types")]
        enable_16bit_types: bool,
        /// How to print diagnostics.
        #[arg(long, value_enum, default_value = "human")]
        diagnostics_format: DiagFormat,
        /// Report at most N errors (in source order; the rest are counted, not shown), so the
        /// root cause is not buried under what follows from it.
        #[arg(long, value_name = "N")]
        error_limit: Option<usize>,
    },
    /// Print a shader's entry points, interface types and resource bindings.
    Reflect {
        /// The shader file.
        file: PathBuf,
        /// Print JSON (the only format).
        #[arg(long)]
        json: bool,
        /// Add an include directory.
        #[arg(short = 'I', value_name = "DIR")]
        include: Vec<PathBuf>,
        /// Define a macro: NAME or NAME=VALUE.
        #[arg(short = 'D', value_name = "NAME[=VALUE]")]
        define: Vec<String>,
    },
    /// Print the IR of a shader that compiles; with --clif or --asm, what the JIT makes of it.
    Ir {
        /// The shader file.
        file: PathBuf,
        /// Print each function's Cranelift IR instead.
        #[arg(long, conflicts_with = "asm")]
        clif: bool,
        /// Print each function's machine code (Cranelift's disassembly) instead.
        #[arg(long)]
        asm: bool,
    },
    /// Print the intrinsic × stage table (the content of spec/stages.md).
    StageTable,
    /// Join the shard files of `render --shard I/N` into the image (PNG or EXR), refusing shards
    /// of different runs, a missing shard or one given twice.
    Merge {
        /// The shard files (.dxrs), in any order.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// The image to write.
        #[arg(short, long, value_name = "IMAGE")]
        output: PathBuf,
    },
    /// Make a check manifest from a compile database (compile_commands.json, as CMake exports
    /// it): one entry per command that compiles an .hlsl file, with its -T -E -I -D -HV -WX.
    ImportCompileCommands {
        /// The compile database.
        file: PathBuf,
        /// The manifest to write (paths in it are relative to its folder); default: stdout.
        #[arg(short, long, value_name = "TOML")]
        output: Option<PathBuf>,
    },
    /// Join the JSON or SARIF reports of `check --shard` jobs into one (on stdout, or -o).
    MergeReports {
        /// The shards' reports, all JSON or all SARIF.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Where to write the merged report.
        #[arg(short, long, value_name = "FILE")]
        output: Option<PathBuf>,
    },
}

/// DXC spells some long options with one dash (`-HV 2021`, `-WX`); clap cannot, so they are
/// rewritten before parsing.
fn dxc_args() -> Vec<String> {
    std::env::args()
        .map(|a| match a.as_str() {
            "-HV" | "/HV" => "--hlsl-version".to_string(),
            "-WX" | "/WX" => "--werror".to_string(),
            "-enable-16bit-types" | "/enable-16bit-types" => "--enable-16bit-types".to_string(),
            "/T" => "-T".to_string(),
            "/E" => "-E".to_string(),
            "/I" => "-I".to_string(),
            "/D" => "-D".to_string(),
            _ => a,
        })
        .collect()
}

fn main() -> ExitCode {
    let cli = Cli::parse_from(dxc_args());
    let code = match cli.command {
        Command::Render(a) => render(*a),
        Command::Check {
            files,
            manifest,
            shard,
            threads,
            include,
            define,
            entry,
            target,
            hlsl_version,
            werror,
            enable_16bit_types,
            diagnostics_format,
            error_limit,
        } => {
            let opts = dxr_driver::check::CheckOptions {
                include,
                defines: define,
                entry,
                target,
                hlsl_version,
                werror,
                sixteen_bit_types: enable_16bit_types,
            };
            // The command line's target is checked before anything runs.
            match opts.compiler_options() {
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
                Ok((_, Some(w))) => eprintln!("warning: {w}"),
                Ok(_) => {}
            }
            check(CheckRun {
                files,
                manifest,
                shard,
                threads: threads.map(usize::from),
                opts,
                format: diagnostics_format,
                error_limit,
            })
        }
        Command::Reflect {
            file,
            json: _,
            include,
            define,
        } => reflect(&file, include, &define),
        Command::Ir { file, clif, asm } => ir(&file, clif, asm),
        Command::MergeReports { files, output } => merge_reports(&files, output.as_deref()),
        Command::Merge { shards, output } => merge(&shards, &output),
        Command::ImportCompileCommands { file, output } => {
            import_compile_commands(&file, output.as_deref())
        }
        Command::StageTable => {
            print!("{}", dxr_abi::stage_table_markdown());
            0
        }
    };
    ExitCode::from(code as u8)
}

/// Renders; a progress bar appears when the dispatch takes longer than a second, stderr is a
/// terminal and `CI` is not set.
fn render_with_progress(
    run: &dxr_driver::Run,
    mut opts: RenderOptions,
    quiet: bool,
) -> Result<dxr_driver::Rendered, RunError> {
    use std::io::IsTerminal;
    use std::sync::atomic::Ordering;
    let show = !quiet && std::io::stderr().is_terminal() && std::env::var_os("CI").is_none();
    if !show {
        return dxr_driver::render(run, &opts);
    }
    let progress = std::sync::Arc::new(dxr_runtime::Progress::default());
    opts.progress = Some(progress.clone());
    std::thread::scope(|s| {
        let job = s.spawn(|| dxr_driver::render(run, &opts));
        let start = std::time::Instant::now();
        let mut bar: Option<indicatif::ProgressBar> = None;
        while !job.is_finished() {
            std::thread::sleep(std::time::Duration::from_millis(50));
            let total = progress.total.load(Ordering::Relaxed);
            if bar.is_none() && total > 0 && start.elapsed() > std::time::Duration::from_secs(1) {
                let b = indicatif::ProgressBar::new(total);
                b.set_style(
                    indicatif::ProgressStyle::with_template(
                        "{bar:40} {pos}/{len} tiles {elapsed_precise} eta {eta}",
                    )
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
                );
                bar = Some(b);
            }
            if let Some(b) = &bar {
                b.set_position(progress.done.load(Ordering::Relaxed));
            }
        }
        if let Some(b) = bar {
            b.finish_and_clear();
        }
        job.join()
            .unwrap_or_else(|_| Err(RunError::RunFile("the render thread panicked".into())))
    })
}

#[derive(clap::Args)]
struct RenderArgs {
    /// A sample folder, a run file (.toml) or an .hlsl file.
    path: PathBuf,
    /// Output PNG (default: the run file's [output] file, else out.png).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Override the dispatch width.
    #[arg(long)]
    width: Option<u32>,
    /// Override the dispatch height.
    #[arg(long)]
    height: Option<u32>,
    /// Worker threads, 1 to 1024 (default: one per core).
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=1024))]
    threads: Option<u16>,
    /// Print the time of each phase.
    #[arg(long)]
    timings: bool,
    /// Print nothing but errors.
    #[arg(short, long)]
    quiet: bool,
    /// Disable Cranelift optimizations.
    #[arg(long)]
    no_opt: bool,
    /// Override a run-file key: `dispatch.width=64`, `camera.vfov=30`, `cbuffer.x=[1,2,3]`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Compare with a golden PNG: exit 1 and write a difference image when it drifts.
    #[arg(long, value_name = "GOLDEN")]
    compare: Option<PathBuf>,
    /// Allowed difference per channel in 8-bit steps for --compare.
    #[arg(long, default_value = "0")]
    tolerance: u8,
    /// Write a writable buffer after the run: NAME=out.json (numbers) or NAME=out.bin (raw).
    #[arg(long = "dump", value_name = "NAME=FILE")]
    dump: Vec<String>,
    /// Run over this grid (WxHxD, or WxH; thread groups for a compute shader) with an empty
    /// scene unless the run file has one; the image is written only with -o.
    #[arg(long, value_name = "WxHxD", conflicts_with_all = ["width", "height"])]
    dispatch: Option<String>,
    /// Element count of a writable buffer the run file does not fill (default: one element
    /// per dispatch thread).
    #[arg(long = "buffer", value_name = "NAME=COUNT")]
    buffer: Vec<String>,
    /// Keep at most this many `printf` lines (those of the lowest thread indices), printed to
    /// standard output as `[x, y, z] Entry: text`.
    #[arg(long, value_name = "N", default_value = "1000")]
    printf_limit: usize,
    /// Keep only the `printf` lines of the thread at this dispatch index (X,Y or X,Y,Z).
    #[arg(long, value_name = "X,Y[,Z]")]
    printf_at: Option<String>,
    /// Log what the pipeline does for the thread at this dispatch index — each TraceRay, every
    /// candidate and what decided it, the shader that ran and the payload after it — between
    /// its printf lines (other threads' printf lines are skipped unless --printf-at says).
    #[arg(long, value_name = "X,Y[,Z]")]
    trace: Option<String>,
    /// Stop a dispatch thread (and skip the threads not yet started) after this many loop
    /// iterations over all its invocations: a watchdog against endless loops.
    #[arg(long, value_name = "N", default_value = "1073741824")]
    loop_limit: u64,
    /// Lanes per wave for wave intrinsics (`WaveGetLaneCount()`): 4, 8, 16, 32, 64 or 128.
    /// Waves are consecutive threads of a tile, row by row, or of a thread group.
    #[arg(long, value_name = "N", default_value = "32")]
    wave_size: u32,
    /// BVH build quality: fast, medium or high (overrides the run file's `[scene] bvh`).
    #[arg(long, value_name = "QUALITY", value_parser = ["fast", "medium", "high"])]
    bvh: Option<String>,
    /// Ray/triangle test: watertight (exactly one hit per shared edge), fast (not watertight)
    /// or reference (f64); overrides the run file's `[scene] intersection`.
    #[arg(long, value_name = "TEST", value_parser = ["watertight", "fast", "reference"])]
    intersection: Option<String>,
    /// Transcendentals: dxc (exp/log/pow through exp2/log2 as DXC lowers them; the default),
    /// precise (exp/log/pow each its own libm call, more accurate) or fast (sin, cos, exp2,
    /// log2 of float2/3/4 as inline SIMD code within D3D's tolerances); overrides the run
    /// file's `math`.
    #[arg(long, value_name = "MODE", value_parser = ["dxc", "precise", "fast"])]
    math: Option<String>,
    /// What runs the shaders: jit (native code, the default) or interpret (the IR's reference
    /// interpreter: the same results bit for bit, many times slower; a second opinion when a
    /// result looks wrong).
    #[arg(long, value_name = "BACKEND", value_parser = ["jit", "interpret"], default_value = "jit")]
    backend: String,
    /// How TraceRay walks the scene: auto (rays that can only meet opaque triangles skip the
    /// candidate visitor, the default) or visitor (every ray takes the general visitor: the
    /// same results, slower; a second opinion on the fast path).
    #[arg(long, value_name = "PATH", value_parser = ["auto", "visitor"], default_value = "auto")]
    traversal: String,
    /// Make `dx::MaybeReorderThread` do nothing (by default it sorts the ray-generation threads
    /// of each tile that reach it, so the shaders they go on to run run back to back): the
    /// same results; for measuring what reordering gains.
    #[arg(long)]
    no_reorder: bool,
    /// Trace one ray at a time (by default the ray-generation threads of each 4×2-pixel block
    /// trace their rays together, walking the rays that need only the nearest opaque triangle
    /// as one 8-ray packet): the same results; for measuring what packets gain.
    #[arg(long)]
    no_packets: bool,
    /// Memory the run may allocate for its texture and buffers, as bytes or with a K, M or G
    /// suffix (default: half the physical memory); larger requests are an error naming them.
    #[arg(long, value_name = "SIZE", value_parser = parse_size)]
    memory_limit: Option<u64>,
    /// Write, instead of the render, a picture of what the pipeline did per pixel: nodes (BVH
    /// nodes visited), triangles (triangle tests), anyhit (any-hit invocations), depth
    /// (recursion depth reached) or time (shader time); its colour scale is drawn underneath
    /// and its range printed.
    #[arg(long, value_name = "KIND", value_parser = ["nodes", "triangles", "anyhit", "depth", "time"], conflicts_with = "compare")]
    heatmap: Option<String>,
    /// With --trace X,Y: write the render with that pixel's ray tree drawn over it (each
    /// TraceRay projected through the camera: camera rays white, deeper rays yellow to red,
    /// shadow and occlusion rays cyan, hits as magenta dots, the pixel as a green cross).
    #[arg(long, value_name = "PNG", requires = "trace")]
    trace_image: Option<PathBuf>,
    /// Render only shard I of N (1 <= I <= N): every N-th tile of the launch grid, written with
    /// -o to a shard file (.dxrs) that `dxr-run merge` joins with the others into the image.
    #[arg(long, value_name = "I/N", conflicts_with_all = ["compare", "heatmap", "trace_image", "dispatch"])]
    shard: Option<String>,
}

/// `1234`, `64K`, `512M`, `8G` (powers of 1024).
fn parse_size(s: &str) -> Result<u64, String> {
    let t = s.trim();
    let (num, mul) = match t.char_indices().last() {
        Some((i, c)) if c.eq_ignore_ascii_case(&'k') => (&t[..i], 1u64 << 10),
        Some((i, c)) if c.eq_ignore_ascii_case(&'m') => (&t[..i], 1 << 20),
        Some((i, c)) if c.eq_ignore_ascii_case(&'g') => (&t[..i], 1 << 30),
        _ => (t, 1),
    };
    num.trim()
        .parse::<u64>()
        .ok()
        .and_then(|n| n.checked_mul(mul))
        .ok_or_else(|| format!("`{s}` is not a size (bytes, or a number with K, M or G)"))
}

/// Parses `X,Y` or `X,Y,Z` (a dispatch index).
fn parse_index(s: &str, flag: &str) -> Result<[u32; 3], RunError> {
    let bad = || RunError::RunFile(format!("{flag} {s}: expected X,Y or X,Y,Z"));
    let parts: Vec<&str> = s.split(',').collect();
    if !(2..=3).contains(&parts.len()) {
        return Err(bad());
    }
    let mut g = [0u32; 3];
    for (i, p) in parts.iter().enumerate() {
        g[i] = p.trim().parse().map_err(|_| bad())?;
    }
    Ok(g)
}

/// Parses `W`, `WxH` or `WxHxD`.
fn parse_grid(s: &str) -> Result<[u32; 3], RunError> {
    let bad = || RunError::RunFile(format!("--dispatch {s}: expected WxHxD, such as 64x1x1"));
    let parts: Vec<&str> = s.split(['x', 'X', '×']).collect();
    if parts.is_empty() || parts.len() > 3 {
        return Err(bad());
    }
    let mut g = [1u32; 3];
    for (i, p) in parts.iter().enumerate() {
        g[i] = p.trim().parse().map_err(|_| bad())?;
    }
    Ok(g)
}

fn render(a: RenderArgs) -> i32 {
    let RenderArgs {
        path,
        output,
        width,
        height,
        threads,
        timings,
        quiet,
        no_opt,
        set,
        compare,
        tolerance,
        dump,
        dispatch,
        buffer,
        printf_limit,
        printf_at,
        trace,
        loop_limit,
        wave_size,
        bvh,
        intersection,
        math,
        backend,
        traversal,
        no_reorder,
        no_packets,
        memory_limit,
        heatmap,
        trace_image,
        shard,
    } = a;
    let mut mismatch = false;
    let result = (|| -> Result<(), RunError> {
        let mut run = dxr_driver::load(&path)?;
        run.apply_sets(&set)?;
        let opts = RenderOptions {
            width,
            height,
            threads: threads.map(usize::from),
            opt_level: if no_opt {
                OptLevel::None
            } else {
                OptLevel::Speed
            },
            progress: None,
            dispatch: dispatch.as_deref().map(parse_grid).transpose()?,
            buffer_counts: buffer
                .iter()
                .map(|b| {
                    let (n, c) = b.split_once('=').ok_or_else(|| {
                        RunError::Usage(format!("--buffer {b}: expected NAME=COUNT"))
                    })?;
                    let count = c.trim().parse::<u32>().map_err(|_| {
                        RunError::Usage(format!(
                            "--buffer {b}: the count must be a whole number from 0 to {}",
                            u32::MAX
                        ))
                    })?;
                    Ok((n.to_string(), count))
                })
                .collect::<Result<_, _>>()?,
            print_limit: Some(printf_limit),
            print_filter: match (&printf_at, &trace) {
                (Some(at), _) => Some(parse_index(at, "--printf-at")?),
                (None, Some(t)) => Some(parse_index(t, "--trace")?),
                (None, None) => None,
            },
            trace: trace
                .as_deref()
                .map(|t| parse_index(t, "--trace"))
                .transpose()?,
            loop_limit: Some(loop_limit),
            wave_size: Some(wave_size),
            bvh_quality: bvh.as_deref().and_then(dxr_driver::BvhQuality::from_name),
            intersection: intersection
                .as_deref()
                .and_then(dxr_driver::TriangleTest::from_name),
            math: math.as_deref().and_then(dxr_driver::MathMode::from_name),
            backend: dxr_driver::Backend::from_name(&backend).unwrap_or_default(),
            memory_limit,
            visitor_traversal: traversal == "visitor",
            no_reorder,
            no_packets,
            heatmap: heatmap
                .as_deref()
                .and_then(dxr_driver::HeatmapKind::from_name),
            shard: shard
                .as_deref()
                .map(dxr_driver::check::parse_shard)
                .transpose()
                .map_err(RunError::Usage)?,
        };
        let launch_only = opts.dispatch.is_some();
        let opts_trace = opts.trace;
        let opts_shard = opts.shard;
        // Output names are checked before the run: a wrong one costs nothing and touches no
        // file, and a golden image is never an output.
        let planned = output.clone().or_else(|| {
            run.spec
                .output
                .as_ref()
                .and_then(|o| o.file.as_ref())
                .map(|f| run.base_dir.join(f))
        });
        if opts.shard.is_some() {
            match &output {
                Some(p) if p.extension().is_some_and(|e| e == "dxrs") => {}
                _ => return Err(RunError::Usage(
                    "--shard writes a shard file: give -o NAME.dxrs (`dxr-run merge` joins them)"
                        .into(),
                )),
            }
        } else if let Some(p) = &planned {
            let kind = dxr_driver::image_kind(p)?;
            if opts.heatmap.is_some() && kind != dxr_driver::ImageKind::Png {
                return Err(RunError::Usage(format!(
                    "--heatmap writes a PNG; {} is not one",
                    p.display()
                )));
            }
        }
        if let Some(golden) = &compare {
            let same = |p: &std::path::Path| {
                p == golden
                    || matches!(
                        (std::fs::canonicalize(p), std::fs::canonicalize(golden)),
                        (Ok(a), Ok(b)) if a == b
                    )
            };
            let dumps = dump
                .iter()
                .filter_map(|d| d.split_once('=').map(|(_, f)| f));
            if let Some(p) = planned
                .iter()
                .map(|p| p.as_path())
                .chain(dumps.map(std::path::Path::new))
                .find(|p| same(p))
            {
                return Err(RunError::Usage(format!(
                    "{} is both the golden image of --compare and an output of this run; write the render elsewhere (-o)",
                    p.display()
                )));
            }
        }
        let r = match render_with_progress(&run, opts, quiet) {
            Ok(r) => r,
            Err(e) => {
                // What the shaders printed before a fault is often what explains it.
                if let RunError::Runtime(dxr_runtime::RuntimeError::Shader { prints, .. }) = &e {
                    for l in dxr_driver::print_lines(prints) {
                        println!("{l}");
                    }
                }
                return Err(e);
            }
        };
        for l in dxr_driver::print_lines(&r.stats.prints) {
            println!("{l}");
        }
        if !quiet && !r.warnings.is_empty() {
            eprint!("{}", r.warnings);
        }
        // With --dispatch (or without an output texture) the image is written only when asked.
        // Every file is staged and renamed into place only once all of them are written.
        let mut files = dxr_driver::Outputs::default();
        let heat_path = output
            .clone()
            .or(r.output_file.clone())
            .unwrap_or_else(|| PathBuf::from("out.png"));
        let shard_path = output.clone();
        let out = output.or(r.output_file.clone());
        let out = match (&r.image, out) {
            (Some(img), Some(out)) => Some((out, img)),
            (Some(img), None) if !launch_only => Some((PathBuf::from("out.png"), img)),
            _ => None,
        };
        if let Some(golden) = &compare {
            let Some((out, image)) = &out else {
                return Err(RunError::RunFile(
                    "--compare needs an output image (an RWTexture2D and -o)".into(),
                ));
            };
            // Compared before anything is written.
            let c = dxr_driver::compare(image, golden, tolerance)?;
            if c.differing > 0 {
                let diff_path = out.with_extension("diff.png");
                files.rgba8(&c.diff, &diff_path)?;
                eprintln!(
                    "error: {} pixels differ from {} by more than {tolerance} (largest difference {} at ({}, {})); wrote {}",
                    c.differing,
                    golden.display(),
                    c.max_diff,
                    c.at.0,
                    c.at.1,
                    diff_path.display()
                );
                mismatch = true;
            } else if !quiet {
                eprintln!(
                    "matches {} (largest difference {})",
                    golden.display(),
                    c.max_diff
                );
            }
        }
        match (&r.heatmap, &out) {
            _ if opts_shard.is_some() => {
                let (i, n) = opts_shard.expect("checked");
                let (Some(image), Some(path)) = (&r.image, &shard_path) else {
                    return Err(RunError::RunFile(
                        "--shard needs an output texture (an RWTexture2D)".into(),
                    ));
                };
                let h = dxr_driver::shard::header(
                    dxr_driver::shard::run_hash(&run, r.launch),
                    image,
                    r.cell,
                    i,
                    n,
                )?;
                files.bytes(&dxr_driver::shard::shard_bytes(&h, image), path)?;
                if !quiet {
                    eprintln!(
                        "shard {} of {n}: {} tiles of {}×{}",
                        i + 1,
                        dxr_driver::shard::shard_cells(&h).len(),
                        h.width,
                        h.height
                    );
                }
            }
            (Some(h), _) => {
                files.rgba8(&h.image(), &heat_path)?;
                if !quiet {
                    eprintln!(
                        "heatmap {}: min {}, max {} {} per pixel (the colour bar under the image runs from min to max); wrote {}",
                        h.kind.name(),
                        h.min,
                        h.max,
                        h.kind.unit(),
                        heat_path.display()
                    );
                }
            }
            (None, Some((path, img))) => files.image(img, path)?,
            _ => {}
        }
        if let (Some(path), Some(at)) = (&trace_image, opts_trace) {
            let Some(image) = &r.image else {
                return Err(RunError::RunFile(
                    "--trace-image needs an output image (an RWTexture2D)".into(),
                ));
            };
            let mut img = dxr_driver::to_rgba8(image);
            dxr_driver::draw_ray_tree(&mut img, &r.camera, &r.stats.ray_tree, (at[0], at[1]));
            files.rgba8(&img, path)?;
            if !quiet {
                eprintln!(
                    "ray tree of pixel ({}, {}): {} TraceRay calls; wrote {}",
                    at[0],
                    at[1],
                    r.stats.ray_tree.len(),
                    path.display()
                );
            }
        }
        for d in &dump {
            let (name, file) = d
                .split_once('=')
                .ok_or_else(|| RunError::RunFile(format!("--dump {d}: expected NAME=FILE")))?;
            let b = r.buffers.iter().find(|b| b.name == name).ok_or_else(|| {
                RunError::RunFile(format!("--dump {name}: no writable buffer of that name"))
            })?;
            files.buffer(b, std::path::Path::new(file))?;
        }
        files.commit()?;
        if r.stats.invalid_rays > 0 {
            eprintln!(
                "warning: {} rays had NaN components or an invalid extent and were treated as misses",
                r.stats.invalid_rays
            );
        }
        if r.stats.invalid_flag_rays > 0 {
            eprintln!(
                "warning: {} TraceRay calls used an invalid ray-flag combination",
                r.stats.invalid_flag_rays
            );
        }
        if !quiet {
            let secs = r.timings.dispatch.as_secs_f64();
            let what = match &out {
                _ if r.heatmap.is_some() => "rendered (".to_string(),
                _ if opts_shard.is_some() => format!(
                    "wrote {} (",
                    shard_path
                        .as_ref()
                        .map(|p| p.display().to_string())
                        .unwrap_or_default()
                ),
                Some((out, img)) => {
                    format!("wrote {} ({}×{}, ", out.display(), img.width, img.height)
                }
                None => "ran (".to_string(),
            };
            eprintln!(
                "{what}{} rays, {:.2} Mrays/s, {} threads)",
                r.stats.rays,
                r.stats.rays as f64 / secs.max(1e-9) / 1e6,
                r.stats.threads
            );
        }
        if timings {
            let t = r.timings;
            let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
            eprintln!(
                "timings: preprocess {:.2} ms, parse {:.2} ms, check {:.2} ms, jit {:.2} ms, mesh load {:.2} ms, bvh {:.2} ms, dispatch {:.2} ms",
                ms(t.preprocess),
                ms(t.parse),
                ms(t.check),
                ms(t.jit),
                ms(t.load),
                ms(t.bvh),
                ms(t.dispatch)
            );
            let p = t.bvh_phases;
            if p != Default::default() {
                eprintln!(
                    "bvh build: prepare {:.2} ms, ploc {:.2} ms, reinsertion {:.2} ms, wide nodes {:.2} ms, leaf triangles {:.2} ms",
                    ms(p.prepare),
                    ms(p.ploc),
                    ms(p.reinsertion),
                    ms(p.wide),
                    ms(p.leaves)
                );
            }
            eprintln!(
                "traversal: {} of {} rays on the opaque-triangle path (no candidate visitor)",
                r.stats.opaque_rays, r.stats.rays
            );
            if r.stats.omm_resolved > 0 {
                eprintln!(
                    "opacity micromaps: {} triangle candidates decided without an any-hit shader, {} any-hit invocations saved",
                    r.stats.omm_resolved, r.stats.any_hit_saved
                );
            }
            if r.stats.reorders > 0 {
                eprintln!(
                    "reordering: {} MaybeReorderThread calls sorted their thread",
                    r.stats.reorders
                );
            }
            if r.stats.packet_rays > 0 {
                eprintln!(
                    "packets: {} of {} rays walked in 8-ray packets",
                    r.stats.packet_rays, r.stats.rays
                );
            }
        }
        Ok(())
    })();
    match result {
        Ok(()) if mismatch => 1,
        Ok(()) => 0,
        Err(e) => {
            eprint!("{e}");
            if !matches!(e, RunError::Compile(_)) {
                eprintln!();
            }
            e.exit_code()
        }
    }
}

struct CheckRun {
    files: Vec<PathBuf>,
    manifest: Option<PathBuf>,
    shard: Option<String>,
    threads: Option<usize>,
    opts: dxr_driver::check::CheckOptions,
    format: DiagFormat,
    error_limit: Option<usize>,
}

fn check(a: CheckRun) -> i32 {
    use dxr_driver::check::count;
    let start = std::time::Instant::now();
    // (name for sharding, path, options)
    let mut files: Vec<(String, PathBuf, dxr_driver::check::CheckOptions)> = match &a.manifest {
        Some(m) => match dxr_driver::check::load_manifest_over(m, &a.opts) {
            Ok(e) => e.files,
            Err(e) => {
                eprint!("{e}");
                return e.exit_code();
            }
        },
        None => a
            .files
            .iter()
            .map(|p| (p.display().to_string(), p.clone(), a.opts.clone()))
            .collect(),
    };
    if let Some(s) = &a.shard {
        let (i, n) = match dxr_driver::check::parse_shard(s) {
            Ok(x) => x,
            Err(e) => {
                eprintln!("error: {e}");
                return 2;
            }
        };
        files.retain(|(name, _, _)| dxr_driver::check::shard_of(name, n) == i);
    }
    let threads = a.threads.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    // Worker stacks as large as a render's: the parser and checker recurse on deep nesting.
    let pool = match rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .stack_size(64 << 20)
        .build()
    {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: cannot start worker threads: {e}");
            return 3;
        }
    };
    let list: Vec<(PathBuf, dxr_driver::check::CheckOptions)> = files
        .iter()
        .map(|(_, p, o)| (p.clone(), o.clone()))
        .collect();
    // One line of progress on a terminal, for more than a few files.
    let bar = (list.len() > 4
        && std::io::stderr().is_terminal()
        && std::env::var_os("CI").is_none())
    .then(|| {
        let b = indicatif::ProgressBar::new(list.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("checking {pos}/{len} files {wide_bar} {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let results = pool.install(|| {
        dxr_driver::check::check_all(&list, &|| {
            if let Some(b) = &bar {
                b.inc(1);
            }
        })
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let stderr = std::io::stderr();
    let mut err = stderr.lock();
    let mut io_error = false;
    let mut compile_error = false;
    let mut all = Vec::new();
    for r in &results {
        if let Some(e) = &r.io_error {
            let _ = writeln!(err, "error: {e}");
            io_error = true;
        }
        if let Some(t) = &r.compile_error {
            let _ = write!(err, "{t}");
            compile_error = true;
        }
    }
    let failed = results.iter().filter(|r| r.failed()).count();
    let errors: usize = results.iter().map(|r| r.errors()).sum();
    let warnings: usize = results.iter().map(|r| r.warnings()).sum();
    let werror_failed = results.iter().any(|r| r.werror && r.warnings() > 0);
    if a.format == DiagFormat::Junit {
        print!("{}", dxr_driver::check::junit(&results));
    }
    for r in results {
        if r.io_error.is_none() && r.compile_error.is_none() {
            all.push((r.sources, r.diagnostics));
        }
    }
    let any_error = all.iter().any(|(_, d)| d.iter().any(|d| d.is_error()));
    // --error-limit: the first N errors over all files; what follows the last one is dropped.
    let mut hidden = 0usize;
    if let Some(limit) = a.error_limit {
        let mut shown = 0usize;
        for (_, diags) in &mut all {
            let mut kept = Vec::new();
            for d in diags.drain(..) {
                if shown >= limit {
                    hidden += d.is_error() as usize;
                    continue;
                }
                shown += d.is_error() as usize;
                kept.push(d);
            }
            *diags = kept;
        }
    }
    if a.format != DiagFormat::Junit {
        let f = a.format.report();
        match f {
            dxr_driver::report::Format::Json => println!("{:#}", dxr_driver::report::json(&all)),
            dxr_driver::report::Format::Sarif => {
                println!("{:#}", dxr_driver::report::sarif(&all))
            }
            dxr_driver::report::Format::Github => {
                for (s, d) in &all {
                    print!("{}", dxr_driver::report::render_lines(f, s, d));
                }
            }
            _ => {
                for (s, d) in &all {
                    let _ = write!(err, "{}", dxr_driver::report::render_lines(f, s, d));
                }
            }
        }
    }
    if hidden > 0 {
        let _ = writeln!(
            err,
            "error: {hidden} more error{} not shown (--error-limit {}); {} in all",
            if hidden == 1 { "" } else { "s" },
            a.error_limit.unwrap_or(0),
            hidden + a.error_limit.unwrap_or(0)
        );
    }
    if a.manifest.is_some() {
        let _ = writeln!(
            err,
            "checked {}{} in {:.2} s ({}): {}, {}, {} failed",
            count(files.len(), "file"),
            a.shard
                .as_deref()
                .map(|s| format!(" (shard {s})"))
                .unwrap_or_default(),
            start.elapsed().as_secs_f64(),
            count(threads, "thread"),
            count(errors, "error"),
            count(warnings, "warning"),
            count(failed, "file"),
        );
    }
    if io_error {
        3
    } else if any_error || compile_error || werror_failed {
        1
    } else {
        0
    }
}

fn merge(shards: &[PathBuf], output: &std::path::Path) -> i32 {
    let result = (|| -> Result<(), RunError> {
        dxr_driver::image_kind(output)?;
        let paths: Vec<&std::path::Path> = shards.iter().map(|p| p.as_path()).collect();
        let tex = dxr_driver::shard::merge_shards(&paths)?;
        let mut files = dxr_driver::Outputs::default();
        files.image(&tex, output)?;
        files.commit()?;
        eprintln!(
            "merged {} shards into {} ({}×{})",
            shards.len(),
            output.display(),
            tex.width,
            tex.height
        );
        Ok(())
    })();
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprint!("{e}");
            e.exit_code()
        }
    }
}

fn import_compile_commands(file: &std::path::Path, output: Option<&std::path::Path>) -> i32 {
    let result = (|| -> Result<(), RunError> {
        let json =
            std::fs::read_to_string(file).map_err(|e| RunError::Io(file.to_path_buf(), e))?;
        let cwd = std::env::current_dir().map_err(|e| RunError::Io(".".into(), e))?;
        let dir = match output.and_then(|o| o.parent()) {
            Some(p) if !p.as_os_str().is_empty() => cwd.join(p),
            _ => cwd,
        };
        let text = dxr_driver::check::manifest_from_compile_commands(&json, &dir)?;
        match output {
            Some(o) => std::fs::write(o, text).map_err(|e| RunError::Io(o.to_path_buf(), e))?,
            None => print!("{text}"),
        }
        Ok(())
    })();
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprint!("{e}");
            e.exit_code()
        }
    }
}

fn merge_reports(files: &[PathBuf], output: Option<&std::path::Path>) -> i32 {
    let mut docs = Vec::new();
    for f in files {
        let doc = std::fs::read_to_string(f)
            .map_err(|e| e.to_string())
            .and_then(|t| serde_json::from_str(&t).map_err(|e| e.to_string()));
        match doc {
            Ok(d) => docs.push(d),
            Err(e) => {
                eprintln!("error: {}: {e}", f.display());
                return 3;
            }
        }
    }
    let merged = match dxr_driver::report::merge_reports(&docs) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            return 3;
        }
    };
    let text = format!("{merged:#}\n");
    match output {
        Some(p) => {
            if let Err(e) = std::fs::write(p, text) {
                eprintln!("error: {}: {e}", p.display());
                return 3;
            }
        }
        None => print!("{text}"),
    }
    0
}

fn reflect(path: &std::path::Path, include: Vec<PathBuf>, define: &[String]) -> i32 {
    // A run file or sample folder: its shader, with the run file's defines and include dirs.
    if path.is_dir() || path.extension().is_some_and(|e| e == "toml") {
        let run = match dxr_driver::load(path) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("{e}");
                return e.exit_code();
            }
        };
        return match dxr_driver::compile_run(&run, OptLevel::None) {
            Ok((lib, _)) => {
                let name = run.shader_path.display().to_string();
                println!(
                    "{:#}",
                    dxr_driver::report::reflection_json(&name, &lib.reflection)
                );
                0
            }
            Err(e) => {
                eprint!("{e}");
                e.exit_code()
            }
        };
    }
    let text = match dxr_driver::read_source(path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {}: {e}", path.display());
            return 3;
        }
    };
    let mut sources = SourceMap::new();
    let name = path.display().to_string();
    let file = sources.add(name.clone(), text);
    let opts = dxr_compiler::Options {
        defines: define.iter().map(|d| dxr_driver::parse_define(d)).collect(),
        ..Default::default()
    };
    let mut includes = dxr_driver::FsIncludes { dirs: include };
    match dxr_compiler::compile_with(&mut sources, file, &opts, &mut includes) {
        Ok(lib) => {
            println!(
                "{:#}",
                dxr_driver::report::reflection_json(&name, &lib.reflection)
            );
            0
        }
        Err(d) => {
            eprint!("{}", dxr_driver::render_diagnostics(&sources, &d));
            1
        }
    }
}

fn ir(path: &std::path::Path, clif: bool, asm: bool) -> i32 {
    let text = match dxr_driver::read_source(path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {}: {e}", path.display());
            return 3;
        }
    };
    let mut sources = SourceMap::new();
    let file = sources.add(path.display().to_string(), text);
    if clif || asm {
        let opts = dxr_compiler::Options {
            keep_clif: clif,
            keep_asm: asm,
            ..Default::default()
        };
        return match dxr_compiler::compile_files_with(
            &mut sources,
            &[file],
            &opts,
            &mut dxr_compiler::NoIncludes,
        ) {
            Ok(lib) => {
                for (name, text) in if clif { &lib.clif } else { &lib.asm } {
                    println!("; {name}\n{text}");
                }
                0
            }
            Err(d) => {
                eprint!("{}", dxr_driver::render_diagnostics(&sources, &d));
                1
            }
        };
    }
    match dxr_compiler::ir_text(&mut sources, file) {
        Ok(t) => {
            print!("{t}");
            0
        }
        Err(d) => {
            eprint!("{}", dxr_driver::render_diagnostics(&sources, &d));
            1
        }
    }
}
