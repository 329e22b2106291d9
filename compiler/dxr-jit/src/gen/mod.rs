//! IR → Cranelift IR for one function.
//!
//! Value representation: `bool` is `i8` (0/1), `int`/`uint` are `i32`, `float` is `f32`; vectors
//! of 2–4 components are one 128-bit value (`f32x4` for float, `i32x4` for int, uint and bool
//! with 0/1 lanes). Unused lanes hold whatever the operation produced and are never observed.
//! Scalar and vector locals are SSA variables; structs and arrays live in stack slots.

mod expr;
mod fastmath;
mod host;
mod math;
mod memory;
mod places;
mod ray;
mod resources;
mod stmt;
mod wide;

use crate::JitError;
use cranelift_codegen::ir::condcodes::{FloatCC, IntCC};
use cranelift_codegen::ir::{
    self as cl, types, AbiParam, Block, BlockArg, InstBuilder, MemFlagsData, StackSlot,
    StackSlotData, StackSlotKind, Value,
};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext, Variable};
use cranelift_jit::JITModule;
use cranelift_module::Module as _;
use dxr_abi::{ctx_offsets, host_fn_offset, resource_desc_offsets as rd, HostFn, ValueType};
use dxr_ir::{self as ir, ExprKind, ScalarKind, Type};
use std::collections::HashMap;
use std::mem::offset_of;

type R<T> = Result<T, JitError>;

/// An IR invariant does not hold. Sema's output is well formed by the rules of
/// `dxr_ir::verify`, which debug builds check before code generation; reaching one of these
/// means a rule is missing there. Reported as E9000, never a panic.
fn invariant<T>(msg: impl Into<String>) -> R<T> {
    Err(JitError(msg.into()))
}

const PTR: cl::Type = types::I64;

fn flags() -> MemFlagsData {
    MemFlagsData::trusted()
}

/// Calls every function a block (recursively) calls.
pub(crate) fn visit_calls(b: &ir::Block, f: &mut dyn FnMut(ir::FuncId)) {
    for (s, _) in b {
        match s {
            ir::Stmt::Call(id, _, _) => f(*id),
            ir::Stmt::If(_, t, e) => {
                visit_calls(t, f);
                visit_calls(e, f);
            }
            ir::Stmt::Loop(b, c) => {
                visit_calls(b, f);
                visit_calls(c, f);
            }
            _ => {}
        }
    }
}

/// `entry(ctx, payload, attributes) -> status`
pub(crate) fn entry_signature(module: &JITModule) -> cl::Signature {
    let mut sig = module.make_signature();
    for _ in 0..3 {
        sig.params.push(AbiParam::new(PTR));
    }
    sig.returns.push(AbiParam::new(types::I32));
    sig
}

/// Vectors of 64-bit kinds do not fit a 128-bit register: their values are, like matrices, the
/// address of a stack copy of their lanes (8 bytes each).
fn is_wide(t: &Type) -> bool {
    matches!(t, Type::Vector(k, _) if k.is_64bit())
}

fn value_type(t: &Type) -> Option<cl::Type> {
    if is_wide(t) {
        return None;
    }
    Some(match t {
        Type::Scalar(ScalarKind::Bool) => types::I8,
        Type::Scalar(ScalarKind::Float) => types::F32,
        Type::Scalar(ScalarKind::Double) => types::F64,
        Type::Scalar(ScalarKind::Int64 | ScalarKind::Uint64) => types::I64,
        Type::Scalar(_) | Type::RayQuery(_) => types::I32,
        Type::Vector(ScalarKind::Float, _) => types::F32X4,
        Type::Vector(..) => types::I32X4,
        _ => return None,
    })
}

/// Whether a parameter is passed as a pointer (aggregates, out and inout).
fn by_pointer(p: &ir::Param) -> bool {
    p.kind != ir::ParamKind::In || value_type(&p.ty).is_none()
}

/// `f(ctx, [ret_ptr], params…) -> status`
pub(crate) fn callee_signature(
    module: &JITModule,
    _m: &ir::Module,
    f: &ir::Function,
) -> cl::Signature {
    let mut sig = module.make_signature();
    sig.params.push(AbiParam::new(PTR));
    if f.ret != Type::Void {
        sig.params.push(AbiParam::new(PTR));
    }
    for p in &f.params {
        let t = if by_pointer(p) {
            PTR
        } else {
            value_type(&p.ty).unwrap_or(PTR)
        };
        sig.params.push(AbiParam::new(t));
    }
    sig.returns.push(AbiParam::new(types::I32));
    sig
}

#[derive(Clone, Copy)]
enum Storage {
    Var(Variable),
    Mem(StackSlot),
    Ptr(Value),
}

/// The layout of a matrix or vector in memory.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Layout {
    /// Row by row, lanes contiguous (private memory, constant buffers' own rules aside).
    Plain,
    /// A matrix in buffer memory stored column by column (DXC's default there).
    Columns,
    /// A row of such a matrix: its lanes `stride` bytes apart.
    Strided(i32),
}

/// Where a place resolved to.
enum Loc {
    /// An SSA variable of `var_ty`, optionally through a component selection.
    Var(Variable, Type, Option<Vec<u8>>),
    /// One component of an SSA vector variable, chosen by a run-time index.
    VarLane(Variable, Type, Value),
    /// Memory at `addr + offset`; `valid` (i8) is false when an array index was out of range.
    Mem {
        addr: Value,
        offset: i32,
        valid: Option<Value>,
        comps: Option<Vec<u8>>,
        /// How a matrix or vector there is laid out (see [`Layout`]).
        layout: Layout,
    },
}

struct Gen<'a, 'b> {
    m: &'a ir::Module,
    f: &'a ir::Function,
    b: FunctionBuilder<'b>,
    ctx: Value,
    ret_ptr: Option<Value>,
    locals: Vec<Storage>,
    params: Vec<Storage>,
    fault: Block,
    loops: Vec<(Block, Block)>,
    funcs: HashMap<u32, cl::FuncRef>,
    host_sigs: HashMap<HostFn, cl::SigRef>,
    callee_sigs: HashMap<u32, cl::SigRef>,
    /// Resource aliases (`textures[i]`) by slot: the variable holding their descriptor.
    aliases: HashMap<u32, Variable>,
    /// And the variable holding their element's slot (for host calls).
    alias_slots: HashMap<u32, Variable>,
    /// The library's constant block (a data object), when it has one.
    constants: Option<cl::GlobalValue>,
    /// The module's strings (data objects).
    strings: Vec<cl::GlobalValue>,
    /// The span of the statement being generated.
    span: ir::Span,
    /// By function: whether it reaches a wave intrinsic (its calls report the call path).
    wave_funcs: &'a [bool],
    /// The enclosing loops that reach wave intrinsics: their site and iteration counter.
    wave_loops: Vec<(ir::Span, Variable)>,
    /// Loop iterations this call may still run (see `loop_tick`).
    budget: Variable,
    /// Where an exhausted budget goes: a block outside every loop that reports the loop site
    /// (its params) and leaves with the fault; created by the first loop.
    limit_exit: Option<Block>,
    /// How transcendentals are computed.
    math: crate::MathMode,
    /// The stage an entry function runs in (the runtime refuses an entry in another role);
    /// `None` for a callee, which any stage may call.
    stage: Option<dxr_abi::Stage>,
}

/// The module-level symbols generated code refers to.
pub(crate) struct Symbols<'a> {
    /// Each IR function's declaration, when something calls it.
    pub callees: &'a [Option<cranelift_module::FuncId>],
    /// The constant block, when the library has constants.
    pub constants: Option<cranelift_module::DataId>,
    /// Each of [`ir::Module::strings`] as a data object.
    pub strings: &'a [cranelift_module::DataId],
    /// By function: whether it reaches a wave intrinsic that needs its lanes.
    pub wave_funcs: &'a [bool],
    /// How transcendentals are computed.
    pub math: crate::MathMode,
}

pub(crate) fn generate(
    module: &mut JITModule,
    m: &ir::Module,
    fid: ir::FuncId,
    entry_point: Option<&ir::EntryPoint>,
    symbols: &Symbols,
    func: &mut cl::Function,
    fctx: &mut FunctionBuilderContext,
) -> R<()> {
    let f = m.function(fid);
    let callee_ids = symbols.callees;
    let constants = symbols
        .constants
        .map(|d| module.declare_data_in_func(d, func));
    let strings = symbols
        .strings
        .iter()
        .map(|d| module.declare_data_in_func(*d, func))
        .collect();
    let mut funcs = HashMap::new();
    let mut called = Vec::new();
    visit_calls(&f.body, &mut |id| called.push(id));
    let entry = entry_point.is_some();
    if entry {
        called.extend(m.static_init);
    }
    for id in called {
        if let Some(Some(cid)) = callee_ids.get(id.0 as usize) {
            let r = module.declare_func_in_func(*cid, func);
            funcs.insert(id.0, r);
        }
    }
    let mut host_sigs = HashMap::new();
    let abi = |t: dxr_abi::AbiType| match t {
        dxr_abi::AbiType::Ptr => PTR,
        dxr_abi::AbiType::U32 => types::I32,
        dxr_abi::AbiType::F32 => types::F32,
    };
    for &h in HostFn::ALL {
        let mut sig = module.make_signature();
        if h.is_runtime_call() {
            sig.params.push(AbiParam::new(PTR));
        }
        for p in h.params() {
            sig.params.push(AbiParam::new(abi(*p)));
        }
        sig.returns.push(AbiParam::new(abi(h.returns())));
        host_sigs.insert(h, func.import_signature(sig));
    }
    let mut callee_sigs = HashMap::new();
    for (i, id) in callee_ids.iter().enumerate() {
        if id.is_some() {
            let sig = callee_signature(module, m, &m.functions[i]);
            callee_sigs.insert(i as u32, func.import_signature(sig));
        }
    }

    let target = module.target_config();
    let mut b = FunctionBuilder::new(func, fctx);
    let start = b.create_block();
    b.append_block_params_for_function_params(start);
    b.switch_to_block(start);
    let args = b.block_params(start).to_vec();
    let fault = b.create_block();
    b.append_block_param(fault, types::I32);

    let ctx = args[0];
    let mut next = 1;
    let ret_ptr = if !entry && f.ret != Type::Void {
        next += 1;
        Some(args[1])
    } else {
        None
    };
    let mut g = Gen {
        m,
        f,
        b,
        ctx,
        ret_ptr,
        locals: Vec::new(),
        params: Vec::new(),
        fault,
        loops: Vec::new(),
        funcs,
        host_sigs,
        callee_sigs,
        aliases: HashMap::new(),
        alias_slots: HashMap::new(),
        constants,
        strings,
        span: f.span,
        wave_funcs: symbols.wave_funcs,
        wave_loops: Vec::new(),
        budget: Variable::from_u32(0),
        limit_exit: None,
        math: symbols.math,
        stage: entry_point.map(|e| e.stage),
    };
    // The thread's loop budget, counted down in a register (see `sync_budget`).
    g.budget = g.b.declare_var(types::I64);
    let bp = g.b.ins().load(PTR, flags(), ctx, ctx_offsets::LOOP_BUDGET);
    let limit = g.b.ins().load(types::I64, flags(), bp, 0);
    g.b.def_var(g.budget, limit);
    let compute = entry_point.filter(|e| e.stage == dxr_abi::Stage::Compute);
    for (i, p) in f.params.iter().enumerate() {
        if let Some(e) = compute {
            // Every compute input points into the `ComputeIds` passed as the payload.
            let Some(input) = e.compute_inputs.get(i) else {
                return invariant(format!("compute parameter {i} of {} has no input", f.name));
            };
            let ptr = g.b.ins().iadd_imm_s(args[1], input.offset() as i64);
            g.params.push(Storage::Ptr(ptr));
            continue;
        }
        let v = args.get(next + i).copied();
        let Some(v) = v else {
            return invariant(format!("missing parameter {i} of {}", f.name));
        };
        if entry || by_pointer(p) {
            g.params.push(Storage::Ptr(v));
        } else {
            let ty = value_type(&p.ty).ok_or_else(|| JitError("parameter type".into()))?;
            let var = g.b.declare_var(ty);
            g.b.def_var(var, v);
            g.params.push(Storage::Var(var));
        }
    }
    for l in &f.locals {
        let s = match value_type(&l.ty) {
            Some(t) => {
                let var = g.b.declare_var(t);
                let z = g.zero(&l.ty)?;
                g.b.def_var(var, z);
                Storage::Var(var)
            }
            None => {
                let size = m.size_of(&l.ty).max(4);
                Storage::Mem(g.b.create_sized_stack_slot(StackSlotData::new(
                    StackSlotKind::ExplicitSlot,
                    size,
                    4,
                )))
            }
        };
        g.locals.push(s);
    }
    if entry && m.statics_size > 0 {
        // This invocation's `static` globals: zeroed, then initialised.
        let s = g.slot(m.statics_size);
        let addr = g.b.ins().stack_addr(PTR, s, 0);
        g.zero_bytes(addr, 0, m.statics_size);
        g.b.ins().store(flags(), addr, ctx, ctx_offsets::STATICS);
        if let Some(init) = m.static_init {
            let Some(fref) = g.funcs.get(&init.0).copied() else {
                return invariant("static initializer not declared");
            };
            g.store_budget();
            let call = g.b.ins().call(fref, &[ctx]);
            g.load_budget();
            let status = g.b.inst_results(call)[0];
            g.check_status(status);
        }
    }
    g.init_aliases(&f.body);
    g.block(&f.body)?;
    if !g.terminated() {
        g.store_budget();
        let z = g.b.ins().iconst(types::I32, 0);
        g.b.ins().return_(&[z]);
    }
    if let Some(exit) = g.limit_exit {
        g.b.switch_to_block(exit);
        let site = g.b.block_params(exit).to_vec();
        let table = g.b.ins().load(PTR, flags(), ctx, ctx_offsets::HOST);
        let fptr =
            g.b.ins()
                .load(PTR, flags(), table, host_fn_offset(HostFn::LoopLimit));
        let sig = g.host_sigs[&HostFn::LoopLimit];
        let call = g.b.ins().call_indirect(sig, fptr, &[ctx, site[0], site[1]]);
        let status = g.b.inst_results(call)[0];
        g.b.ins().jump(fault, &[BlockArg::Value(status)]);
    }
    g.b.switch_to_block(fault);
    let status = g.b.block_params(fault)[0];
    g.b.ins().return_(&[status]);
    g.b.seal_all_blocks();
    g.b.finalize(target);
    Ok(())
}

impl Gen<'_, '_> {
    fn terminated(&self) -> bool {
        let Some(block) = self.b.current_block() else {
            return true;
        };
        match self.b.func.layout.last_inst(block) {
            Some(inst) => self.b.func.dfg.insts[inst].opcode().is_terminator(),
            None => false,
        }
    }

    /// Starts a fresh (unreachable) block after a terminator so that later statements have a
    /// place to go.
    fn after_terminator(&mut self) {
        let b = self.b.create_block();
        self.b.switch_to_block(b);
    }

    fn iconst(&mut self, v: i64) -> Value {
        self.b.ins().iconst(types::I32, v)
    }

    fn zero(&mut self, t: &Type) -> R<Value> {
        if is_wide(t) {
            let size = self.m.size_of(t);
            let s = self.slot(size);
            let dst = self.b.ins().stack_addr(PTR, s, 0);
            self.zero_bytes(dst, 0, size);
            return Ok(dst);
        }
        Ok(match value_type(t) {
            Some(types::I8) => self.b.ins().iconst(types::I8, 0),
            Some(types::I32) => self.iconst(0),
            Some(types::F32) => self.b.ins().f32const(0.0),
            Some(types::I64) => self.b.ins().iconst(types::I64, 0),
            Some(types::F64) => self.b.ins().f64const(0.0),
            Some(types::F32X4) => {
                let z = self.b.ins().f32const(0.0);
                self.b.ins().splat(types::F32X4, z)
            }
            Some(types::I32X4) => {
                let z = self.iconst(0);
                self.b.ins().splat(types::I32X4, z)
            }
            _ => return invariant("zero of a non-value type"),
        })
    }

    fn block(&mut self, b: &ir::Block) -> R<()> {
        for (s, span) in b {
            if self.terminated() {
                self.after_terminator();
            }
            self.span = *span;
            self.stmt(s)?;
        }
        Ok(())
    }
}
