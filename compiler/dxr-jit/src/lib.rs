//! Lowers validated IR to Cranelift and JIT-compiles it into native entry points.
//!
//! Every IR function becomes one native function that returns a `u32` status (0, or a
//! [`dxr_abi::Fault`] code propagated from a host call). Generated code reaches the runtime only
//! through the [`dxr_abi::InvocationCtx`] it is given: resource descriptors through
//! `ctx.resources`, host functions through the `ctx.host` table with `call_indirect`. No absolute
//! address is embedded but that of the library's own constant block (a Cranelift data object
//! holding the `static const` tables, computed once by [`ir::Module::const_init`] right after
//! the code is finalized, read-only afterwards), and no Cranelift trap instruction is ever emitted for a shader fault:
//! integer division is guarded, float→int conversions saturate, and out-of-range accesses are
//! masked (reads give 0, writes are dropped).
//!
//! This is the only crate that uses `unsafe` on the compiler side: turning finalized code into
//! [`dxr_abi::EntryFn`] pointers.

mod gen;

use cranelift_codegen::settings::{self, Configurable};
use cranelift_jit::{JITBuilder, JITModule};
use cranelift_module::{default_libcall_names, Linkage, Module as _};
use dxr_abi::{EntryFn, Stage};
use dxr_ir as ir;
use std::time::{Duration, Instant};

/// How hard Cranelift optimizes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum OptLevel {
    /// No optimization (fastest compile).
    None,
    /// Cranelift's `speed` level.
    #[default]
    Speed,
}

/// Code generation options.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Optimization level.
    pub opt_level: OptLevel,
    /// Keep the printed Cranelift IR of every function (`dxr-run ir --clif`).
    pub keep_clif: bool,
    /// Keep the disassembly of every function's machine code (`dxr-run ir --asm`).
    pub keep_asm: bool,
    /// How transcendental functions are computed (spec/precision.md).
    pub math: MathMode,
    /// What runs the entry points.
    pub backend: Backend,
}

/// What executes a library's entry points.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Backend {
    /// Native code from Cranelift.
    #[default]
    Jit,
    /// The IR's reference interpreter (`dxr-interp`): the same ABI and results, much slower;
    /// the JIT's oracle in tests. Its transcendentals follow `dxc` or `precise`; `fast`
    /// runs as `dxc`.
    Interpreter,
}

impl Backend {
    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Backend::Jit => "jit",
            Backend::Interpreter => "interpret",
        }
    }

    /// Parses [`Backend::name`].
    pub fn from_name(s: &str) -> Option<Backend> {
        [Backend::Jit, Backend::Interpreter]
            .into_iter()
            .find(|b| b.name() == s)
    }
}

/// How transcendentals are computed (spec/precision.md).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum MathMode {
    /// As DXC lowers them: through `exp2`/`log2` (`exp(x) = exp2(x·log2 e)`, `pow(x, y) =
    /// exp2(y·log2 x)`), so CPU results follow the GPU's formulas.
    #[default]
    Dxc,
    /// `exp`, `log`, `log10` and `pow` each by its own host libm call (`expf`, `logf`,
    /// `log10f`, `powf`): the most accurate.
    Precise,
    /// As `Dxc`, but `sin`, `cos`, `exp2` and `log2` (so also `exp`, `log`, `log10`, `pow`) of
    /// float2/3/4 values are inline SIMD polynomials on all lanes at once, within D3D's
    /// tolerances; scalars stay host calls.
    Fast,
}

impl MathMode {
    /// The name used by run files and the command line.
    pub fn name(self) -> &'static str {
        match self {
            MathMode::Dxc => "dxc",
            MathMode::Precise => "precise",
            MathMode::Fast => "fast",
        }
    }

    /// Parses [`MathMode::name`].
    pub fn from_name(s: &str) -> Option<MathMode> {
        [MathMode::Dxc, MathMode::Precise, MathMode::Fast]
            .into_iter()
            .find(|m| m.name() == s)
    }
}

/// Why code generation failed. With IR that sema accepted this indicates a compiler bug; it is
/// reported as an internal error, never a panic.
#[derive(Debug, Clone, PartialEq)]
pub struct JitError(pub String);

impl std::fmt::Display for JitError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "internal code generation error: {}", self.0)
    }
}

impl std::error::Error for JitError {}

/// A compiled entry point.
#[derive(Clone, Debug)]
pub struct CompiledEntry {
    /// The export name.
    pub name: String,
    /// The stage.
    pub stage: Stage,
    /// The native function.
    pub func: EntryFn,
}

/// Native code for a module. The code stays valid while this value lives.
pub struct CompiledLibrary {
    module: Option<JITModule>,
    /// With [`Backend::Interpreter`]: the program the entry trampolines run (dropped after
    /// the code that points at it).
    _program: Option<Box<dxr_interp::Program>>,
    /// Entry points in module order.
    pub entries: Vec<CompiledEntry>,
    /// The printed Cranelift IR, when [`Options::keep_clif`] was set.
    pub clif: Vec<(String, String)>,
    /// The disassembled machine code, when [`Options::keep_asm`] was set.
    pub asm: Vec<(String, String)>,
    /// Time spent in Cranelift (define + finalize).
    pub compile_time: Duration,
}

// SAFETY: after `finalize_definitions` the JIT memory is immutable executable code that is only
// read; the module is never touched again until it is dropped.
unsafe impl Send for CompiledLibrary {}
// SAFETY: as above; shared references never mutate the module.
unsafe impl Sync for CompiledLibrary {}

impl Drop for CompiledLibrary {
    fn drop(&mut self) {
        if let Some(m) = self.module.take() {
            // SAFETY: entry pointers are only reachable through `self`, which is going away.
            unsafe { m.free_memory() };
        }
    }
}

impl std::fmt::Debug for CompiledLibrary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CompiledLibrary")
            .field("entries", &self.entries)
            .finish_non_exhaustive()
    }
}

fn jit_err(e: impl std::fmt::Display) -> JitError {
    JitError(e.to_string())
}

type ConstInitFn = unsafe extern "C" fn(*mut dxr_abi::InvocationCtx) -> u32;

/// Runs the constant initializer (`init` on a context). It computes from literals and other
/// constants only (sema checks), so of the host functions it may reach only the math ones;
/// the others refuse.
fn run_const_init(init: impl FnOnce(*mut dxr_abi::InvocationCtx) -> u32) -> u32 {
    use dxr_abi::{Fault, HostTable, InvocationCtx, TraceRayArgs};
    const NO: u32 = Fault::StageViolation as u32;
    unsafe extern "C" fn sysval(_: *mut InvocationCtx, _: u32, _: *mut u32) -> u32 {
        NO
    }
    unsafe extern "C" fn trace_ray(
        _: *mut InvocationCtx,
        _: *const TraceRayArgs,
        _: *mut u8,
    ) -> u32 {
        NO
    }
    extern "C" fn math1(op: u32, x: f32) -> f32 {
        dxr_abi::MathOp::eval1(op, x)
    }
    extern "C" fn math2(op: u32, x: f32, y: f32) -> f32 {
        dxr_abi::MathOp::eval2(op, x, y)
    }
    unsafe extern "C" fn sample(
        _: *mut InvocationCtx,
        _: u32,
        _: u32,
        _: f32,
        _: f32,
        _: f32,
        _: *mut f32,
    ) -> u32 {
        NO
    }
    unsafe extern "C" fn report_hit(
        _: *mut InvocationCtx,
        _: f32,
        _: u32,
        _: *const u8,
        _: u32,
        _: *mut u32,
    ) -> u32 {
        NO
    }
    unsafe extern "C" fn no_args(_: *mut InvocationCtx) -> u32 {
        NO
    }
    unsafe extern "C" fn call_shader(
        _: *mut InvocationCtx,
        _: u32,
        _: *mut u8,
        _: u32,
        _: u32,
    ) -> u32 {
        NO
    }
    unsafe extern "C" fn ray_query(
        _: *mut InvocationCtx,
        _: u32,
        _: u32,
        _: *const u32,
        _: *mut u32,
    ) -> u32 {
        NO
    }
    unsafe extern "C" fn sample_layers(
        _: *mut InvocationCtx,
        _: u32,
        _: u32,
        _: u32,
        _: *const f32,
        _: f32,
        _: *mut f32,
    ) -> u32 {
        NO
    }
    unsafe extern "C" fn barrier(_: *mut InvocationCtx, _: u32) -> u32 {
        NO
    }
    unsafe extern "C" fn printf(
        _: *mut InvocationCtx,
        _: *const u8,
        _: u32,
        _: *const u64,
        _: u32,
    ) -> u32 {
        NO
    }
    unsafe extern "C" fn loop_limit(_: *mut InvocationCtx, _: u32, _: u32) -> u32 {
        NO
    }
    unsafe extern "C" fn counter_add(_: *mut InvocationCtx, _: u32, _: u32, _: *mut u32) -> u32 {
        NO
    }
    unsafe extern "C" fn gather(
        _: *mut InvocationCtx,
        _: u32,
        _: u32,
        _: f32,
        _: f32,
        _: u32,
        _: *mut u32,
    ) -> u32 {
        NO
    }
    unsafe extern "C" fn wave(
        _: *mut InvocationCtx,
        _: u32,
        _: u32,
        _: *const u32,
        _: u32,
        _: *const u32,
        _: *mut u32,
    ) -> u32 {
        NO
    }
    unsafe extern "C" fn wave_call(_: *mut InvocationCtx, _: *const u32, _: u32) -> u32 {
        NO
    }
    unsafe extern "C" fn sample_cmp(
        _: *mut InvocationCtx,
        _: u32,
        _: u32,
        _: f32,
        _: f32,
        _: f32,
        _: *mut f32,
    ) -> u32 {
        NO
    }
    unsafe extern "C" fn gather_cmp(
        _: *mut InvocationCtx,
        _: u32,
        _: u32,
        _: f32,
        _: f32,
        _: u32,
        _: f32,
        _: *mut u32,
    ) -> u32 {
        NO
    }
    #[allow(clippy::too_many_arguments)]
    unsafe extern "C" fn hit_object(
        _: *mut InvocationCtx,
        _: u32,
        _: *mut u8,
        _: *const u32,
        _: *mut u8,
        _: u32,
        _: u32,
        _: *mut u32,
    ) -> u32 {
        NO
    }
    static HOST: HostTable = HostTable {
        sysval,
        trace_ray,
        math1,
        math2,
        sample,
        report_hit,
        ignore_hit: no_args,
        accept_hit_and_end_search: no_args,
        call_shader,
        ray_query,
        hit_object,
        sample_layers,
        barrier,
        printf,
        loop_limit,
        gather,
        sample_cmp,
        gather_cmp,
        counter_add,
        wave,
        wave_call,
    };

    let mut budget = u64::MAX;
    let mut ctx = InvocationCtx {
        host: &HOST,
        resources: std::ptr::null(),
        runtime: std::ptr::null_mut(),
        stage: 0,
        depth: 0,
        statics: std::ptr::null_mut(),
        groupshared: std::ptr::null_mut(),
        // Constant initializers loop over constant bounds only, however long.
        loop_budget: &mut budget,
        dispatch_index: [0; 4],
        dispatch_dims: [0; 4],
        ray: [0; 8],
        hit: [0; 8],
    };
    init(&mut ctx)
}

/// Compiles every function of `m` and returns its entry points.
pub fn compile(m: &ir::Module, opts: &Options) -> Result<CompiledLibrary, JitError> {
    let start = Instant::now();
    if opts.backend == Backend::Interpreter {
        return interpreted(m, opts, start);
    }
    let mut flags = settings::builder();
    let opt = match opts.opt_level {
        OptLevel::None => "none",
        OptLevel::Speed => "speed",
    };
    flags.set("opt_level", opt).map_err(jit_err)?;
    flags.set("is_pic", "false").map_err(jit_err)?;
    flags
        .set("use_colocated_libcalls", "false")
        .map_err(jit_err)?;
    flags.set("enable_verifier", "true").map_err(jit_err)?;
    let isa = cranelift_native::builder()
        .map_err(jit_err)?
        .finish(settings::Flags::new(flags))
        .map_err(jit_err)?;
    let builder = JITBuilder::with_isa(isa, default_libcall_names());
    let mut module = JITModule::new(builder);

    // Declare everything first so that calls can refer to any function.
    let called: Vec<bool> = {
        let mut c = vec![false; m.functions.len()];
        for f in &m.functions {
            gen::visit_calls(&f.body, &mut |id| c[id.0 as usize] = true);
        }
        for init in m.static_init.iter().chain(&m.const_init) {
            c[init.0 as usize] = true;
        }
        c
    };
    let constants = if m.constants_size > 0 {
        let id = module
            .declare_data("$constants", Linkage::Local, true, false)
            .map_err(jit_err)?;
        let mut d = cranelift_module::DataDescription::new();
        // The tables sema computed, then zeros; `const_init` computes the rest.
        let mut image = m.constant_image.clone();
        image.resize(m.constants_size as usize, 0);
        d.define(image.into_boxed_slice());
        d.set_align(16);
        module.define_data(id, &d).map_err(jit_err)?;
        Some(id)
    } else {
        None
    };
    let mut strings = Vec::new();
    for (i, text) in m.strings.iter().enumerate() {
        let id = module
            .declare_data(&format!("$string{i}"), Linkage::Local, false, false)
            .map_err(jit_err)?;
        let mut d = cranelift_module::DataDescription::new();
        // An empty format still needs a byte to point at; its length is passed separately.
        let mut bytes = text.as_bytes().to_vec();
        if bytes.is_empty() {
            bytes.push(0);
        }
        d.define(bytes.into_boxed_slice());
        module.define_data(id, &d).map_err(jit_err)?;
        strings.push(id);
    }
    let wave_funcs = m.functions_reaching(|s| match s {
        ir::Stmt::Wave { op, .. } => op.needs_lanes(),
        _ => false,
    });
    let mut callee_ids = Vec::new();
    for (i, f) in m.functions.iter().enumerate() {
        if called[i] {
            let sig = gen::callee_signature(&module, m, f);
            let id = module
                .declare_function(&format!("fn{i}_{}", f.name), Linkage::Local, &sig)
                .map_err(jit_err)?;
            callee_ids.push(Some(id));
        } else {
            callee_ids.push(None);
        }
    }
    let mut entry_ids = Vec::new();
    for (i, e) in m.entries.iter().enumerate() {
        let sig = gen::entry_signature(&module);
        let id = module
            .declare_function(&format!("entry{i}_{}", e.name), Linkage::Local, &sig)
            .map_err(jit_err)?;
        entry_ids.push(id);
    }

    let mut clif = Vec::new();
    let mut asm = Vec::new();
    let mut ctx = module.make_context();
    let mut fctx = cranelift_frontend::FunctionBuilderContext::new();
    let mut define = |module: &mut JITModule,
                      ctx: &mut cranelift_codegen::Context,
                      fid: ir::FuncId,
                      id: cranelift_module::FuncId,
                      entry: Option<&ir::EntryPoint>,
                      label: String|
     -> Result<(), JitError> {
        module.clear_context(ctx);
        ctx.func.signature = if entry.is_some() {
            gen::entry_signature(module)
        } else {
            gen::callee_signature(module, m, m.function(fid))
        };
        let symbols = gen::Symbols {
            callees: &callee_ids,
            constants,
            strings: &strings,
            wave_funcs: &wave_funcs,
            math: opts.math,
        };
        gen::generate(module, m, fid, entry, &symbols, &mut ctx.func, &mut fctx)?;
        if opts.keep_clif {
            clif.push((label.clone(), ctx.func.display().to_string()));
        }
        ctx.set_disasm(opts.keep_asm);
        module
            .define_function(id, ctx)
            .map_err(|e| JitError(format!("{e:?}")))?;
        if let Some(text) = ctx.compiled_code().and_then(|c| c.vcode.clone()) {
            asm.push((label, text));
        }
        Ok(())
    };
    for (i, id) in callee_ids.iter().enumerate() {
        if let Some(id) = id {
            let f = ir::FuncId(i as u32);
            define(
                &mut module,
                &mut ctx,
                f,
                *id,
                None,
                m.function(f).name.clone(),
            )?;
        }
    }
    for (e, id) in m.entries.iter().zip(&entry_ids) {
        define(
            &mut module,
            &mut ctx,
            e.func,
            *id,
            Some(e),
            format!("entry {}", e.name),
        )?;
    }
    module.finalize_definitions().map_err(jit_err)?;
    if let Some(Some(id)) = m.const_init.map(|f| callee_ids[f.0 as usize]) {
        let ptr = module.get_finalized_function(id);
        // SAFETY: `const_init` was generated with `callee_signature` for a function without
        // parameters or result: the context pointer in, a u32 status out, the C convention.
        let init = unsafe { std::mem::transmute::<*const u8, ConstInitFn>(ptr) };
        // SAFETY: the function reads and writes only the constant block and its own stack.
        let status = run_const_init(|ctx| unsafe { init(ctx) });
        if status != 0 {
            return Err(JitError(format!(
                "computing the `static const` tables failed with status {status}"
            )));
        }
    }
    let entries = m
        .entries
        .iter()
        .zip(&entry_ids)
        .map(|(e, id)| {
            let ptr = module.get_finalized_function(*id);
            CompiledEntry {
                name: e.name.clone(),
                stage: e.stage,
                // SAFETY: the function was generated with `entry_signature`, which is the
                // `EntryFn` ABI (three pointers in, u32 out, the platform's C convention).
                func: unsafe { std::mem::transmute::<*const u8, EntryFn>(ptr) },
            }
        })
        .collect();
    Ok(CompiledLibrary {
        module: Some(module),
        _program: None,
        entries,
        clif,
        asm,
        compile_time: start.elapsed(),
    })
}

fn native_module() -> Result<JITModule, JitError> {
    let mut flags = settings::builder();
    flags.set("opt_level", "speed").map_err(jit_err)?;
    flags.set("is_pic", "false").map_err(jit_err)?;
    flags
        .set("use_colocated_libcalls", "false")
        .map_err(jit_err)?;
    let isa = cranelift_native::builder()
        .map_err(jit_err)?
        .finish(settings::Flags::new(flags))
        .map_err(jit_err)?;
    Ok(JITModule::new(JITBuilder::with_isa(
        isa,
        default_libcall_names(),
    )))
}

/// [`Backend::Interpreter`]: the constant block computed by the interpreter, and for each
/// entry a native trampoline with the `EntryFn` ABI that calls [`dxr_interp::entry_thunk`]
/// with the program and the entry's index. Both addresses are in the library's own data
/// object, written once after finalization (no address is embedded in code).
fn interpreted(
    m: &ir::Module,
    opts: &Options,
    start: Instant,
) -> Result<CompiledLibrary, JitError> {
    use cranelift_codegen::ir::{types, AbiParam, InstBuilder, MemFlagsData};
    let mut program = Box::new(dxr_interp::Program::new(
        m.clone(),
        opts.math == MathMode::Precise,
    ));
    // SAFETY: the context's host table answers the math functions and refuses the rest.
    let status = run_const_init(|ctx| unsafe { program.run_const_init(ctx) });
    if status != 0 {
        return Err(JitError(format!(
            "computing the `static const` tables failed with status {status}"
        )));
    }
    let mut module = native_module()?;
    let data = module
        .declare_data("$interp", Linkage::Local, true, false)
        .map_err(jit_err)?;
    let mut d = cranelift_module::DataDescription::new();
    d.define_zeroinit(16);
    d.set_align(16);
    module.define_data(data, &d).map_err(jit_err)?;
    let mut thunk_sig = module.make_signature();
    for t in [types::I64, types::I32, types::I64, types::I64, types::I64] {
        thunk_sig.params.push(AbiParam::new(t));
    }
    thunk_sig.returns.push(AbiParam::new(types::I32));
    let mut ids = Vec::new();
    let mut ctx = module.make_context();
    let mut fctx = cranelift_frontend::FunctionBuilderContext::new();
    for (i, e) in m.entries.iter().enumerate() {
        let sig = gen::entry_signature(&module);
        let id = module
            .declare_function(&format!("entry{i}_{}", e.name), Linkage::Local, &sig)
            .map_err(jit_err)?;
        module.clear_context(&mut ctx);
        ctx.func.signature = sig;
        let gv = module.declare_data_in_func(data, &mut ctx.func);
        let sref = ctx.func.import_signature(thunk_sig.clone());
        let mut b = cranelift_frontend::FunctionBuilder::new(&mut ctx.func, &mut fctx);
        let block = b.create_block();
        b.append_block_params_for_function_params(block);
        b.switch_to_block(block);
        let args = b.block_params(block).to_vec();
        let base = b.ins().symbol_value(types::I64, gv);
        let fl = MemFlagsData::trusted();
        let thunk = b.ins().load(types::I64, fl, base, 0);
        let prog = b.ins().load(types::I64, fl, base, 8);
        let index = b.ins().iconst(types::I32, i as i64);
        let call = b
            .ins()
            .call_indirect(sref, thunk, &[prog, index, args[0], args[1], args[2]]);
        let r = b.inst_results(call)[0];
        b.ins().return_(&[r]);
        b.seal_all_blocks();
        b.finalize(module.target_config());
        module
            .define_function(id, &mut ctx)
            .map_err(|e| JitError(format!("{e:?}")))?;
        ids.push(id);
    }
    module.finalize_definitions().map_err(jit_err)?;
    let (ptr, _) = module.get_finalized_data(data);
    let thunk: unsafe extern "C" fn(
        *const dxr_interp::Program,
        u32,
        *mut dxr_abi::InvocationCtx,
        *mut u8,
        *const u8,
    ) -> u32 = dxr_interp::entry_thunk;
    // SAFETY: the data object is 16 writable bytes that only the trampolines read, and the
    // boxed program outlives them (it is dropped after the module's memory).
    unsafe {
        let words = ptr as *mut u64;
        words.write(thunk as usize as u64);
        words
            .add(1)
            .write(&*program as *const dxr_interp::Program as u64);
    }
    let entries = m
        .entries
        .iter()
        .zip(&ids)
        .map(|(e, id)| CompiledEntry {
            name: e.name.clone(),
            stage: e.stage,
            // SAFETY: the trampoline was generated with `entry_signature`, the `EntryFn` ABI.
            func: unsafe {
                std::mem::transmute::<*const u8, EntryFn>(module.get_finalized_function(*id))
            },
        })
        .collect();
    Ok(CompiledLibrary {
        module: Some(module),
        _program: Some(program),
        entries,
        clif: Vec::new(),
        asm: Vec::new(),
        compile_time: start.elapsed(),
    })
}
