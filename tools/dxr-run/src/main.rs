//! `dxr-run`: compile DXR HLSL and run it on the CPU.
//!
//! Exit codes: 0 success; 1 compile errors; 2 usage errors; 3 run-file, scene or IO errors;
//! 4 runtime faults.

use clap::{Parser, Subcommand, ValueEnum};
use dxr_compiler::OptLevel;
use dxr_diag::SourceMap;
use dxr_run::{RenderOptions, RunError};
use std::io::Write;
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

#[derive(Clone, Copy, ValueEnum)]
enum DiagFormat {
    /// clang-style: location, source line and carets.
    Human,
    /// One line per diagnostic: `file:line:col: severity: message [code]`.
    Gnu,
}

#[derive(Subcommand)]
enum Command {
    /// Compile a shader, build the scene, dispatch, and write the output texture as PNG.
    Render {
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
        /// Worker threads (default: one per core).
        #[arg(long)]
        threads: Option<usize>,
        /// Print the time of each phase.
        #[arg(long)]
        timings: bool,
        /// Print nothing but errors.
        #[arg(short, long)]
        quiet: bool,
        /// Disable Cranelift optimizations.
        #[arg(long)]
        no_opt: bool,
    },
    /// Compile and report diagnostics without running. Exit 0 when clean, 1 on errors.
    Check {
        /// Shader files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Add an include directory.
        #[arg(short = 'I', value_name = "DIR")]
        include: Vec<PathBuf>,
        /// Define a macro: NAME or NAME=VALUE.
        #[arg(short = 'D', value_name = "NAME[=VALUE]")]
        define: Vec<String>,
        /// How to print diagnostics.
        #[arg(long, value_enum, default_value = "human")]
        diagnostics_format: DiagFormat,
    },
    /// Print the IR of a shader that compiles.
    Ir {
        /// The shader file.
        file: PathBuf,
    },
    /// Print the intrinsic × stage table (the content of spec/stages.md).
    StageTable,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let code = match cli.command {
        Command::Render {
            path,
            output,
            width,
            height,
            threads,
            timings,
            quiet,
            no_opt,
        } => render(path, output, width, height, threads, timings, quiet, no_opt),
        Command::Check {
            files,
            include,
            define,
            diagnostics_format,
        } => check(&files, include, &define, diagnostics_format),
        Command::Ir { file } => ir(&file),
        Command::StageTable => {
            print!("{}", dxr_abi::stage_table_markdown());
            0
        }
    };
    ExitCode::from(code as u8)
}

#[allow(clippy::too_many_arguments)]
fn render(
    path: PathBuf,
    output: Option<PathBuf>,
    width: Option<u32>,
    height: Option<u32>,
    threads: Option<usize>,
    timings: bool,
    quiet: bool,
    no_opt: bool,
) -> i32 {
    let result = (|| -> Result<(), RunError> {
        let run = dxr_run::load(&path)?;
        let opts = RenderOptions {
            width,
            height,
            threads,
            opt_level: if no_opt {
                OptLevel::None
            } else {
                OptLevel::Speed
            },
        };
        let r = dxr_run::render(&run, &opts)?;
        if !quiet && !r.warnings.is_empty() {
            eprint!("{}", r.warnings);
        }
        let out = output
            .or(r.output_file.clone())
            .unwrap_or_else(|| PathBuf::from("out.png"));
        dxr_run::write_png(&r.image, &out)?;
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
            eprintln!(
                "wrote {} ({}×{}, {} rays, {:.2} Mrays/s, {} threads)",
                out.display(),
                r.image.width,
                r.image.height,
                r.stats.rays,
                r.stats.rays as f64 / secs.max(1e-9) / 1e6,
                r.stats.threads
            );
        }
        if timings {
            let t = r.timings;
            let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
            eprintln!(
                "timings: parse {:.2} ms, check {:.2} ms, jit {:.2} ms, bvh {:.2} ms, dispatch {:.2} ms",
                ms(t.parse),
                ms(t.check),
                ms(t.jit),
                ms(t.bvh),
                ms(t.dispatch)
            );
        }
        Ok(())
    })();
    match result {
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

fn check(files: &[PathBuf], include: Vec<PathBuf>, define: &[String], format: DiagFormat) -> i32 {
    let opts = dxr_compiler::Options {
        defines: define.iter().map(|d| dxr_run::parse_define(d)).collect(),
        ..Default::default()
    };
    let mut includes = dxr_run::FsIncludes { dirs: include };
    let mut any_error = false;
    let mut io_error = false;
    let stderr = std::io::stderr();
    let mut err = stderr.lock();
    for path in files {
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) => {
                let _ = writeln!(err, "error: {}: {e}", path.display());
                io_error = true;
                continue;
            }
        };
        let mut sources = SourceMap::new();
        let file = sources.add(path.display().to_string(), text);
        let checked = dxr_compiler::check_with(&mut sources, file, &opts, &mut includes);
        any_error |= checked.has_errors();
        match format {
            DiagFormat::Human => {
                let _ = write!(
                    err,
                    "{}",
                    dxr_run::render_diagnostics(&sources, &checked.diagnostics)
                );
            }
            DiagFormat::Gnu => {
                for d in &checked.diagnostics {
                    let _ = writeln!(err, "{}", sources.render_short(d));
                }
            }
        }
    }
    if io_error {
        3
    } else if any_error {
        1
    } else {
        0
    }
}

fn ir(path: &PathBuf) -> i32 {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {}: {e}", path.display());
            return 3;
        }
    };
    let mut sources = SourceMap::new();
    let file = sources.add(path.display().to_string(), text);
    match dxr_compiler::ir_text(&mut sources, file) {
        Ok(t) => {
            print!("{t}");
            0
        }
        Err(d) => {
            eprint!("{}", dxr_run::render_diagnostics(&sources, &d));
            1
        }
    }
}
