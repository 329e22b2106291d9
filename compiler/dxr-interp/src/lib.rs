//! The IR's reference interpreter: the oracle the JIT is tested against.
//!
//! It executes a [`dxr_ir::Module`] statement by statement with the semantics `spec/ir.md`
//! gives, through the same ABI as generated code: one [`dxr_abi::InvocationCtx`] per
//! invocation, resources through `ctx.resources`, the runtime through the `ctx.host` table,
//! payload and attributes by pointer, the same memory layouts (`Module::size_of`, constant
//! buffer packing, column-major matrices in buffers). So the runtime cannot tell an
//! interpreted entry from a compiled one, and a run gives bit-identical results either way —
//! what `hlsl-tests` checks for every run case.
//!
//! It shares no code with the JIT's lowering: every operation is written again from the IR's
//! definition, lane by lane ([`value`]). Its transcendentals are the host's `math1`/`math2`,
//! as in the JIT's `dxc` and `precise` modes (the `fast` mode's inline polynomials are not
//! modelled). It is slow (a tree walk with values of up to 16 lanes) and meant for tests and
//! for `--backend interpret`.
//!
//! `unsafe`: shader memory is raw pointers from the runtime (payloads, descriptors, statics),
//! exactly as generated code sees it; every access is bounds-checked the way the IR defines.

mod exec;
mod value;

use dxr_abi::InvocationCtx;
use dxr_ir as ir;

/// Status of an interpreted call that found the IR malformed (a compiler bug: sema's output
/// is verified, so this is never expected); the runtime reports it as a fault code.
pub const INVARIANT_FAULT: u32 = 100;

/// A module prepared for interpretation, with its constant block.
pub struct Program {
    module: ir::Module,
    /// The `static const` tables (filled by [`Program::run_const_init`]).
    constants: Vec<u64>,
    /// By function: whether it reaches a wave intrinsic that needs its lanes.
    wave_funcs: Vec<bool>,
    /// `math = "precise"`: `exp`, `log`, `log10` and `pow` by their own host functions.
    precise: bool,
}

// SAFETY: after `run_const_init` the program is only read; the raw pointers it hands out (to
// its constant block and strings) are read-only for interpreted code.
unsafe impl Send for Program {}
// SAFETY: as above.
unsafe impl Sync for Program {}

impl Program {
    /// Prepares `module`; `precise` selects the host's `expf`/`logf`/`log10f`/`powf` for
    /// `exp`, `log`, `log10` and `pow` (the `precise` math mode).
    pub fn new(module: ir::Module, precise: bool) -> Program {
        let wave_funcs = module.functions_reaching(|s| match s {
            ir::Stmt::Wave { op, .. } => op.needs_lanes(),
            _ => false,
        });
        let mut constants = vec![0u64; (module.constants_size as usize).div_ceil(8)];
        // The tables sema computed; `const_init` computes the rest.
        for (i, chunk) in module.constant_image.chunks(8).enumerate() {
            let mut w = [0u8; 8];
            w[..chunk.len()].copy_from_slice(chunk);
            if let Some(c) = constants.get_mut(i) {
                *c = u64::from_le_bytes(w);
            }
        }
        Program {
            module,
            constants,
            wave_funcs,
            precise,
        }
    }

    /// The module.
    pub fn module(&self) -> &ir::Module {
        &self.module
    }

    /// Computes the constant block by interpreting [`ir::Module::const_init`] (if any) with
    /// `ctx`, whose host table needs only the math functions. Returns its status.
    ///
    /// # Safety
    /// `ctx` must be a valid context whose `loop_budget` points at a counter.
    pub unsafe fn run_const_init(&mut self, ctx: *mut InvocationCtx) -> u32 {
        let Some(init) = self.module.const_init else {
            return 0;
        };
        let constants = self.constants.as_mut_ptr() as *mut u8;
        let mut it = exec::Interp::new(self, ctx, constants);
        match unsafe { it.call_function(init, &[], std::ptr::null_mut()) } {
            Ok(()) => 0,
            Err(status) => status,
        }
    }

    /// Runs entry point `index` as the runtime runs a compiled one.
    ///
    /// # Safety
    /// The arguments must be what the runtime passes an [`dxr_abi::EntryFn`]: a valid
    /// context, the payload (or compute ids) and attributes of the entry's types.
    pub unsafe fn run_entry(
        &self,
        index: usize,
        ctx: *mut InvocationCtx,
        payload: *mut u8,
        attributes: *const u8,
    ) -> u32 {
        let Some(entry) = self.module.entries.get(index) else {
            return INVARIANT_FAULT;
        };
        let constants = self.constants.as_ptr() as *mut u8;
        let mut it = exec::Interp::new(self, ctx, constants);
        match unsafe { it.run_entry(entry, payload, attributes as *mut u8) } {
            Ok(()) => 0,
            Err(status) => status,
        }
    }
}

/// The C entry point trampolines call: `run_entry` of entry `index` of `program`.
///
/// # Safety
/// `program` must point at a live [`Program`]; the rest as for [`Program::run_entry`].
pub unsafe extern "C" fn entry_thunk(
    program: *const Program,
    index: u32,
    ctx: *mut InvocationCtx,
    payload: *mut u8,
    attributes: *const u8,
) -> u32 {
    // SAFETY: the caller passes a live program and the runtime's entry arguments.
    unsafe { (*program).run_entry(index as usize, ctx, payload, attributes) }
}

/// The lanes of a constant expression (literals, conversions, operators, vectors built of
/// them), each lane's bits as the interpreter holds them (`float` and 32-bit integers in the
/// low 32 bits, `bool` 0 or 1), or `None` when it reads anything or calls a function. The
/// same semantics as running it: sema folds `static const` tables with this, so the JIT and
/// the interpreter find them already computed.
pub fn eval_const(f: &ir::Function, e: ir::ExprId) -> Option<Vec<u64>> {
    use ir::ExprKind as K;
    let x = f.expr(e);
    let k = x.ty.scalar_kind()?;
    Some(match &x.kind {
        K::Literal(l) => vec![match l {
            ir::Literal::Bool(b) => *b as u64,
            ir::Literal::Int(i) => *i as u32 as u64,
            ir::Literal::Uint(u) => *u as u64,
            ir::Literal::Float(v) => value::fb(*v),
            ir::Literal::Int64(i) => *i as u64,
            ir::Literal::Uint64(u) => *u,
            ir::Literal::Double(d) => value::db(*d),
        }],
        K::Convert(a) => {
            let from = f.expr(*a).ty.scalar_kind()?;
            eval_const(f, *a)?
                .into_iter()
                .map(|l| value::convert(l, from, k))
                .collect()
        }
        K::Unary(op, a) => eval_const(f, *a)?
            .into_iter()
            .map(|l| value::unary(*op, k, l))
            .collect(),
        K::Binary(op, a, b) => {
            let ok = f.expr(*a).ty.scalar_kind()?;
            let (x, y) = (eval_const(f, *a)?, eval_const(f, *b)?);
            x.iter()
                .zip(&y)
                .map(|(p, q)| value::binary(*op, ok, *p, *q))
                .collect()
        }
        K::Compose(parts) => {
            let mut out = Vec::new();
            for p in parts {
                out.extend(eval_const(f, *p)?);
            }
            out
        }
        K::Splat(a) => {
            let v = eval_const(f, *a)?;
            vec![*v.first()?; value::lanes_of(&x.ty) as usize]
        }
        _ => return None,
    })
}
