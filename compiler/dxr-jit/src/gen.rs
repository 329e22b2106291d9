//! IR → Cranelift IR for one function.
//!
//! Value representation: `bool` is `i8` (0/1), `int`/`uint` are `i32`, `float` is `f32`; vectors
//! of 2–4 components are one 128-bit value (`f32x4` for float, `i32x4` for int, uint and bool
//! with 0/1 lanes). Unused lanes hold whatever the operation produced and are never observed.
//! Scalar and vector locals are SSA variables; structs and arrays live in stack slots.

use crate::JitError;
use cranelift_codegen::ir::condcodes::{FloatCC, IntCC};
use cranelift_codegen::ir::{
    self as cl, types, AbiParam, Block, BlockArg, InstBuilder, MemFlagsData, StackSlot,
    StackSlotData, StackSlotKind, Value,
};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext, Variable};
use cranelift_jit::JITModule;
use cranelift_module::Module as _;
use dxr_abi::{
    ctx_offsets, host_fn_offset, resource_desc_offsets as rd, HostFn, Intrinsic, ValueType,
};
use dxr_ir::{self as ir, ExprKind, ScalarKind, Type};
use std::collections::HashMap;
use std::mem::offset_of;

type R<T> = Result<T, JitError>;

fn err<T>(msg: impl Into<String>) -> R<T> {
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
    /// Loop iterations this call may still run (see `loop_tick`).
    budget: Variable,
    /// Where an exhausted budget goes: a block outside every loop that reports the loop site
    /// (its params) and leaves with the fault; created by the first loop.
    limit_exit: Option<Block>,
}

/// The module-level symbols generated code refers to.
pub(crate) struct Symbols<'a> {
    /// Each IR function's declaration, when something calls it.
    pub callees: &'a [Option<cranelift_module::FuncId>],
    /// The constant block, when the library has constants.
    pub constants: Option<cranelift_module::DataId>,
    /// Each of [`ir::Module::strings`] as a data object.
    pub strings: &'a [cranelift_module::DataId],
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
        budget: Variable::from_u32(0),
        limit_exit: None,
    };
    // Each call counts its loop iterations down from the context's limit, in a register.
    g.budget = g.b.declare_var(types::I64);
    let limit =
        g.b.ins()
            .load(types::I64, flags(), ctx, ctx_offsets::LOOP_LIMIT);
    g.b.def_var(g.budget, limit);
    let compute = entry_point.filter(|e| e.stage == dxr_abi::Stage::Compute);
    for (i, p) in f.params.iter().enumerate() {
        if let Some(e) = compute {
            // Every compute input points into the `ComputeIds` passed as the payload.
            let Some(input) = e.compute_inputs.get(i) else {
                return err(format!("compute parameter {i} of {} has no input", f.name));
            };
            let ptr = g.b.ins().iadd_imm_s(args[1], input.offset() as i64);
            g.params.push(Storage::Ptr(ptr));
            continue;
        }
        let v = args.get(next + i).copied();
        let Some(v) = v else {
            return err(format!("missing parameter {i} of {}", f.name));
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
                return err("static initializer not declared");
            };
            let call = g.b.ins().call(fref, &[ctx]);
            let status = g.b.inst_results(call)[0];
            g.check_status(status);
        }
    }
    g.init_aliases(&f.body);
    g.block(&f.body)?;
    if !g.terminated() {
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
            _ => return err("zero of a non-value type"),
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

    // ---- host calls -------------------------------------------------------------------------

    /// Counts one loop iteration against this call's budget; at zero the runtime stops the
    /// thread, naming the loop at `site`. A register decrement and a branch: a memory counter
    /// made tight loops three times slower.
    fn loop_tick(&mut self, site: ir::Span) -> R<()> {
        let n = self.b.use_var(self.budget);
        let n = self.b.ins().iadd_imm_s(n, -1);
        self.b.def_var(self.budget, n);
        // The host call sits outside the loop, so no loop value lives across a call (that
        // made the register allocator spill float accumulators in every iteration).
        let exit = match self.limit_exit {
            Some(b) => b,
            None => {
                let b = self.b.create_block();
                self.b.append_block_param(b, types::I32);
                self.b.append_block_param(b, types::I32);
                self.b.set_cold_block(b);
                self.limit_exit = Some(b);
                b
            }
        };
        let file = self.iconst(site.file.0 as i64);
        let offset = self.iconst(site.start as i64);
        let go_on = self.b.create_block();
        self.b.ins().brif(
            n,
            go_on,
            &[],
            exit,
            &[BlockArg::Value(file), BlockArg::Value(offset)],
        );
        self.b.switch_to_block(go_on);
        Ok(())
    }

    fn host_call(&mut self, h: HostFn, args: &[Value]) -> R<()> {
        let table = self.b.ins().load(PTR, flags(), self.ctx, ctx_offsets::HOST);
        let fptr = self.b.ins().load(PTR, flags(), table, host_fn_offset(h));
        let sig = self.host_sigs[&h];
        let mut all = vec![self.ctx];
        all.extend_from_slice(args);
        let call = self.b.ins().call_indirect(sig, fptr, &all);
        let status = self.b.inst_results(call)[0];
        self.check_status(status);
        Ok(())
    }

    /// Leaves the function with `status` when it is not 0.
    fn check_status(&mut self, status: Value) {
        let cont = self.b.create_block();
        self.b
            .ins()
            .brif(status, self.fault, &[BlockArg::Value(status)], cont, &[]);
        self.b.switch_to_block(cont);
    }

    fn slot(&mut self, size: u32) -> StackSlot {
        self.b.create_sized_stack_slot(StackSlotData::new(
            StackSlotKind::ExplicitSlot,
            size.max(4),
            4,
        ))
    }

    fn resource_desc(&mut self, slot: u32) -> Value {
        if slot & dxr_abi::RESOURCE_ALIAS_BIT != 0 {
            // An element chosen at run time: bound by the BindResource before its use.
            let var = self.alias_var(slot);
            return self.b.use_var(var);
        }
        let table = self
            .b
            .ins()
            .load(PTR, flags(), self.ctx, ctx_offsets::RESOURCES);
        self.b
            .ins()
            .iadd_imm_s(table, (slot as i64) * rd::SIZE as i64)
    }

    // ---- memory -----------------------------------------------------------------------------

    fn mem_scalar(k: ScalarKind) -> cl::Type {
        match k {
            ScalarKind::Float => types::F32,
            ScalarKind::Double => types::F64,
            ScalarKind::Int64 | ScalarKind::Uint64 => types::I64,
            _ => types::I32,
        }
    }

    fn load_scalar(&mut self, k: ScalarKind, addr: Value, off: i32) -> Value {
        let v = self.b.ins().load(Self::mem_scalar(k), flags(), addr, off);
        if k == ScalarKind::Bool {
            self.b.ins().icmp_imm_s(IntCC::NotEqual, v, 0)
        } else {
            v
        }
    }

    fn store_scalar(&mut self, k: ScalarKind, v: Value, addr: Value, off: i32) {
        let v = if k == ScalarKind::Bool {
            self.b.ins().uextend(types::I32, v)
        } else {
            v
        };
        self.b.ins().store(flags(), v, addr, off);
    }

    /// Lane `i` of a value of type `t`, as a scalar of the element kind.
    fn lane(&mut self, v: Value, t: &Type, i: u8) -> Value {
        match t {
            Type::Vector(k, _) if k.is_64bit() => self.load_scalar(*k, v, 8 * i as i32),
            Type::Vector(k, _) => {
                let x = self.b.ins().extractlane(v, i);
                if *k == ScalarKind::Bool {
                    self.b.ins().ireduce(types::I8, x)
                } else {
                    x
                }
            }
            _ => v,
        }
    }

    /// A vector of kind `k` from scalar lanes (1 lane gives the scalar itself).
    fn build(&mut self, k: ScalarKind, lanes: &[Value]) -> Value {
        if lanes.len() == 1 {
            return lanes[0];
        }
        if k.is_64bit() {
            let s = self.slot(8 * lanes.len() as u32);
            let dst = self.b.ins().stack_addr(PTR, s, 0);
            for (i, l) in lanes.iter().enumerate() {
                self.store_scalar(k, *l, dst, 8 * i as i32);
            }
            return dst;
        }
        let widen = |g: &mut Self, v: Value| {
            if k == ScalarKind::Bool {
                g.b.ins().uextend(types::I32, v)
            } else {
                v
            }
        };
        let ty = if k == ScalarKind::Float {
            types::F32X4
        } else {
            types::I32X4
        };
        let first = widen(self, lanes[0]);
        let mut v = self.b.ins().splat(ty, first);
        for (i, l) in lanes.iter().enumerate().skip(1) {
            let l = widen(self, *l);
            v = self.b.ins().insertlane(v, l, i as u8);
        }
        v
    }

    fn load_value(&mut self, t: &Type, addr: Value, off: i32) -> R<Value> {
        // RayQuery handles and resources in memory (slot + 1) are `uint`s.
        let t = if let Type::RayQuery(_) | Type::Resource(_) = t {
            &Type::UINT
        } else {
            t
        };
        if matches!(t, Type::Matrix(..)) || is_wide(t) {
            // A matrix value is the address of its row-major elements: copy them out.
            let size = self.m.size_of(t);
            let s = self.slot(size);
            let dst = self.b.ins().stack_addr(PTR, s, 0);
            self.copy_bytes(dst, 0, addr, off, size);
            return Ok(dst);
        }
        let (Some(k), Some(n)) = (t.scalar_kind(), t.components()) else {
            return err("load of a non-value type");
        };
        let lanes: Vec<Value> = (0..n)
            .map(|i| self.load_scalar(k, addr, off + 4 * i as i32))
            .collect();
        Ok(self.build(k, &lanes))
    }

    fn store_value(&mut self, t: &Type, v: Value, addr: Value, off: i32) -> R<()> {
        let t = if let Type::RayQuery(_) | Type::Resource(_) = t {
            &Type::UINT
        } else {
            t
        };
        if matches!(t, Type::Matrix(..)) || is_wide(t) {
            let size = self.m.size_of(t);
            self.copy_bytes(addr, off, v, 0, size);
            return Ok(());
        }
        let (Some(k), Some(n)) = (t.scalar_kind(), t.components()) else {
            return err("store of a non-value type");
        };
        for i in 0..n {
            let l = self.lane(v, t, i);
            self.store_scalar(k, l, addr, off + 4 * i as i32);
        }
        Ok(())
    }

    /// Copies an r×c matrix between row-major memory and buffer memory stored column by
    /// column: `to_columns` writes `dst` column-major from a row-major `src`, else the reverse.
    #[allow(clippy::too_many_arguments)]
    fn transpose_copy(
        &mut self,
        dst: Value,
        doff: i32,
        src: Value,
        soff: i32,
        k: ScalarKind,
        r: u8,
        c: u8,
        to_columns: bool,
    ) {
        let w = k.size() as i32;
        let t = Self::mem_scalar(k);
        for i in 0..r as i32 {
            for j in 0..c as i32 {
                let (row, col) = ((i * c as i32 + j) * w, (j * r as i32 + i) * w);
                let (so, d) = if to_columns { (row, col) } else { (col, row) };
                let v = self.b.ins().load(t, flags(), src, soff + so);
                self.b.ins().store(flags(), v, dst, doff + d);
            }
        }
    }

    /// Whether a place is in buffer memory (a structured or typed buffer's elements).
    fn in_buffer(&self, p: &ir::Place) -> bool {
        matches!(p.root, ir::PlaceRoot::Global(g) if matches!(
            self.m.global(g).kind,
            ir::GlobalKind::Resource { ty: ir::ResourceType::Buffer { .. }, .. }
        ))
    }

    fn has_matrix(&self, t: &Type) -> bool {
        match t {
            Type::Matrix(..) => true,
            Type::Array(e, _) => self.has_matrix(e),
            Type::Struct(s) => self
                .m
                .struct_def(*s)
                .fields
                .iter()
                .any(|(_, f)| self.has_matrix(f)),
            _ => false,
        }
    }

    /// Copies an aggregate between buffer memory (`*_buf`) and private memory, converting the
    /// matrices inside that the buffer stores column by column (those not `row_major`).
    #[allow(clippy::too_many_arguments)]
    fn copy_typed(
        &mut self,
        dst: Value,
        doff: i32,
        dst_buf: bool,
        src: Value,
        soff: i32,
        src_buf: bool,
        ty: &Type,
        row_major: bool,
    ) {
        match ty {
            Type::Struct(s) => {
                let fields = self.m.struct_def(*s).fields.clone();
                for (i, (_, ft)) in fields.iter().enumerate() {
                    let o = self.m.field_offset(*s, i as u32) as i32;
                    let rm = self.m.row_major_fields.contains(&(s.0, i as u32));
                    self.copy_typed(dst, doff + o, dst_buf, src, soff + o, src_buf, ft, rm);
                }
            }
            Type::Array(e, n) if self.has_matrix(e) => {
                let stride = self.m.size_of(e) as i32;
                for i in 0..*n as i32 {
                    let o = i * stride;
                    self.copy_typed(dst, doff + o, dst_buf, src, soff + o, src_buf, e, row_major);
                }
            }
            Type::Matrix(k, r, c) if !row_major && src_buf != dst_buf => {
                self.transpose_copy(dst, doff, src, soff, *k, *r, *c, dst_buf);
            }
            t => {
                let size = self.m.size_of(t);
                self.copy_bytes(dst, doff, src, soff, size);
            }
        }
    }

    fn copy_bytes(&mut self, dst: Value, doff: i32, src: Value, soff: i32, size: u32) {
        let mut o = 0i32;
        while o + 8 <= size as i32 {
            let v = self.b.ins().load(types::I64, flags(), src, soff + o);
            self.b.ins().store(flags(), v, dst, doff + o);
            o += 8;
        }
        while o + 4 <= size as i32 {
            let v = self.b.ins().load(types::I32, flags(), src, soff + o);
            self.b.ins().store(flags(), v, dst, doff + o);
            o += 4;
        }
    }

    fn zero_bytes(&mut self, dst: Value, doff: i32, size: u32) {
        let z64 = self.b.ins().iconst(types::I64, 0);
        let z32 = self.iconst(0);
        let mut o = 0i32;
        while o + 8 <= size as i32 {
            self.b.ins().store(flags(), z64, dst, doff + o);
            o += 8;
        }
        while o + 4 <= size as i32 {
            self.b.ins().store(flags(), z32, dst, doff + o);
            o += 4;
        }
    }

    /// Runs `body` only when `valid` (i8) is true.
    fn guarded(&mut self, valid: Option<Value>, body: impl FnOnce(&mut Self) -> R<()>) -> R<()> {
        match valid {
            None => body(self),
            Some(v) => {
                let then = self.b.create_block();
                let done = self.b.create_block();
                self.b.ins().brif(v, then, &[], done, &[]);
                self.b.switch_to_block(then);
                body(self)?;
                self.b.ins().jump(done, &[]);
                self.b.switch_to_block(done);
                Ok(())
            }
        }
    }

    /// A whole constant-buffer field (no path) of aggregate type: its `row_major` and type.
    fn cbuffer_field(&self, p: &ir::Place) -> Option<(bool, Type)> {
        match (p.root, p.path.is_empty()) {
            (ir::PlaceRoot::Global(g), true) => match &self.m.global(g).kind {
                ir::GlobalKind::CBufferField { row_major, ty, .. }
                    if matches!(ty, Type::Struct(_) | Type::Array(..)) =>
                {
                    Some((*row_major, ty.clone()))
                }
                _ => None,
            },
            _ => None,
        }
    }

    /// Copies a value of type `ty` from constant-buffer layout at `src + so` to private layout at
    /// `dst + doff` (the layouts of `ir::Module::cbuffer_size`).
    fn cbuffer_copy(
        &mut self,
        ty: &Type,
        src: Value,
        so: i32,
        dst: Value,
        doff: i32,
        row_major: bool,
    ) -> R<()> {
        let word = |g: &mut Self, s: i32, d: i32| {
            let v = g.b.ins().load(types::I32, flags(), src, so + s);
            g.b.ins().store(flags(), v, dst, doff + d);
        };
        match ty {
            Type::Scalar(_) | Type::Vector(..) => {
                for i in 0..(self.m.size_of(ty) / 4) as i32 {
                    word(self, i * 4, i * 4);
                }
            }
            Type::Matrix(_, r, c) => {
                for i in 0..*r as i32 {
                    for j in 0..*c as i32 {
                        let s = if row_major {
                            i * 16 + j * 4
                        } else {
                            j * 16 + i * 4
                        };
                        word(self, s, (i * *c as i32 + j) * 4);
                    }
                }
            }
            Type::Array(e, n) => {
                let Some((es, _)) = self.m.cbuffer_size(e, row_major) else {
                    return err("array element without constant-buffer layout");
                };
                let stride = es.div_ceil(16) * 16;
                let ps = self.m.size_of(e);
                for i in 0..*n {
                    self.cbuffer_copy(
                        e,
                        src,
                        so + (i * stride) as i32,
                        dst,
                        doff + (i * ps) as i32,
                        row_major,
                    )?;
                }
            }
            Type::Struct(s) => {
                let Some(offsets) = self.m.cbuffer_field_offsets(*s, row_major) else {
                    return err("struct without constant-buffer layout");
                };
                let fields = self.m.struct_def(*s).fields.clone();
                for (i, ((_, ft), co)) in fields.iter().zip(offsets).enumerate() {
                    let po = self.m.field_offset(*s, i as u32);
                    self.cbuffer_copy(ft, src, so + co as i32, dst, doff + po as i32, row_major)?;
                }
            }
            _ => return err("constant-buffer copy of a non-numeric type"),
        }
        Ok(())
    }

    // ---- places -----------------------------------------------------------------------------

    fn root_type(&self, r: ir::PlaceRoot) -> Type {
        match r {
            ir::PlaceRoot::Local(l) => self.f.locals[l.0 as usize].ty.clone(),
            ir::PlaceRoot::Param(i) => self.f.params[i as usize].ty.clone(),
            ir::PlaceRoot::Global(g) => match &self.m.global(g).kind {
                ir::GlobalKind::CBufferField { ty, .. }
                | ir::GlobalKind::Static { ty, .. }
                | ir::GlobalKind::Constant { ty, .. }
                | ir::GlobalKind::GroupShared { ty, .. } => ty.clone(),
                ir::GlobalKind::Resource { ty, .. } => Type::Resource(ty.clone()),
            },
        }
    }

    /// Resolves a place to its storage and the type it denotes.
    fn place(&mut self, p: &ir::Place) -> R<(Loc, Type)> {
        let mut ty = self.root_type(p.root);
        // In buffer memory: whether the innermost struct field passed is `row_major`.
        let mut in_buffer = false;
        let mut field_row_major = false;
        let mut layout = Layout::Plain;
        let mut dyn_bound: Option<Value> = None;
        let mut texel_valid: Option<Value> = None;
        let storage = match p.root {
            ir::PlaceRoot::Local(l) => Some(self.locals[l.0 as usize]),
            ir::PlaceRoot::Param(i) => Some(self.params[i as usize]),
            ir::PlaceRoot::Global(_) => None,
        };
        let (mut addr, mut offset) = match (storage, p.root) {
            // Locals and parameters are stored alike.
            (Some(Storage::Var(v)), _) => {
                let comps = match p.path.as_slice() {
                    [] => None,
                    [ir::PlaceElem::Components(c)] => Some(c.clone()),
                    [ir::PlaceElem::Lane(ix)] => {
                        let i = self.expr(*ix)?;
                        let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
                        return Ok((Loc::VarLane(v, ty.clone(), i), Type::Scalar(k)));
                    }
                    _ => return err("path into a value variable"),
                };
                let var_ty = ty.clone();
                let rty = match &comps {
                    Some(c) => Type::vec(
                        var_ty.scalar_kind().unwrap_or(ScalarKind::Float),
                        c.len() as u8,
                    ),
                    None => var_ty.clone(),
                };
                return Ok((Loc::Var(v, var_ty, comps), rty));
            }
            (Some(Storage::Mem(s)), _) => (self.b.ins().stack_addr(PTR, s, 0), 0),
            (Some(Storage::Ptr(v)), _) => (v, 0),
            (None, ir::PlaceRoot::Local(_) | ir::PlaceRoot::Param(_)) => {
                return err("a local or parameter without storage")
            }
            (None, ir::PlaceRoot::Global(g)) => match &self.m.global(g).kind {
                ir::GlobalKind::CBufferField { slot, offset, .. } => {
                    let desc = self.resource_desc(*slot);
                    let data = self.b.ins().load(PTR, flags(), desc, rd::DATA);
                    (data, *offset as i32)
                }
                ir::GlobalKind::Resource {
                    slot,
                    ty: ir::ResourceType::Buffer { .. },
                } => {
                    // Buffer elements: the element count bounds the first index.
                    let desc = self.resource_desc(*slot);
                    let data = self.b.ins().load(PTR, flags(), desc, rd::DATA);
                    let count = self.b.ins().load(types::I32, flags(), desc, rd::WIDTH);
                    dyn_bound = Some(count);
                    (data, 0)
                }
                ir::GlobalKind::Static { offset, .. } => {
                    let base = self
                        .b
                        .ins()
                        .load(PTR, flags(), self.ctx, ctx_offsets::STATICS);
                    (base, *offset as i32)
                }
                ir::GlobalKind::Constant { offset, .. } => {
                    let Some(gv) = self.constants else {
                        return err("a constant without a constant block");
                    };
                    let base = self.b.ins().symbol_value(PTR, gv);
                    (base, *offset as i32)
                }
                ir::GlobalKind::GroupShared { offset, .. } => {
                    let base = self
                        .b
                        .ins()
                        .load(PTR, flags(), self.ctx, ctx_offsets::GROUPSHARED);
                    (base, *offset as i32)
                }
                ir::GlobalKind::Resource {
                    ty: ir::ResourceType::ByteAddress { .. },
                    ..
                } => {
                    // A word of a byte-address buffer (atomics), bounds-checked.
                    let Some(ir::PlaceElem::Byte(o)) = p.path.first() else {
                        return err("a byte-address buffer used as a memory place");
                    };
                    let o = self.expr(*o)?;
                    let (ptr, ok) = self.raw_address(g, o, 4)?;
                    texel_valid = Some(ok);
                    ty = Type::UINT;
                    (ptr, 0)
                }
                ir::GlobalKind::Resource {
                    slot,
                    ty:
                        rt @ (ir::ResourceType::RwTexture2D(k, n)
                        | ir::ResourceType::Texture(_, k, n, true)),
                } => {
                    let Some(ir::PlaceElem::Texel(c)) = p.path.first() else {
                        return err("a texture used as a memory place without a texel");
                    };
                    let c = self.expr(*c)?;
                    let (addr, inb) = if matches!(rt, ir::ResourceType::Texture(..)) {
                        self.layered_texel_address(*slot, c, *n)?
                    } else {
                        self.texel_address(*slot, c, *n)?
                    };
                    texel_valid = Some(inb);
                    ty = Type::vec(*k, *n);
                    (addr, 0)
                }
                ir::GlobalKind::Resource { .. } => return err("a resource used as a memory place"),
            },
        };
        let mut valid: Option<Value> = texel_valid;
        let mut comps = None;
        for e in &p.path {
            match e {
                ir::PlaceElem::Texel(_) | ir::PlaceElem::Byte(_) => {}
                ir::PlaceElem::Base(b) => ty = Type::Struct(*b),
                ir::PlaceElem::Field(i) => {
                    let Type::Struct(s) = ty else {
                        return err("field of a non-struct");
                    };
                    offset += self.m.field_offset(s, *i) as i32;
                    field_row_major = self.m.row_major_fields.contains(&(s.0, *i));
                    ty = self.m.struct_def(s).fields[*i as usize].1.clone();
                }
                ir::PlaceElem::Index(ix) | ir::PlaceElem::Lane(ix) if layout != Layout::Plain => {
                    // A row of a column-major matrix, or a lane of such a row.
                    let (elem, n, step) = match (&ty, layout) {
                        (Type::Matrix(k, r, c), Layout::Columns) => {
                            (Type::vec(*k, *c), *r as u32, k.size() as i64)
                        }
                        (Type::Vector(k, n), Layout::Strided(st)) => {
                            (Type::Scalar(*k), *n as u32, st as i64)
                        }
                        _ => return err("index into a column-major matrix"),
                    };
                    let i = self.expr(*ix)?;
                    let inb = self
                        .b
                        .ins()
                        .icmp_imm_s(IntCC::UnsignedLessThan, i, n as i64);
                    let zero = self.iconst(0);
                    let safe = self.b.ins().select(inb, i, zero);
                    let wide = self.b.ins().uextend(PTR, safe);
                    let scaled = self.b.ins().imul_imm_s(wide, step);
                    addr = self.b.ins().iadd(addr, scaled);
                    valid = Some(match valid {
                        Some(v) => self.b.ins().band(v, inb),
                        None => inb,
                    });
                    layout = match (&ty, layout) {
                        (Type::Matrix(k, r, _), Layout::Columns) => {
                            Layout::Strided(k.size() as i32 * *r as i32)
                        }
                        _ => Layout::Plain,
                    };
                    ty = elem;
                    continue;
                }
                ir::PlaceElem::Index(ix) | ir::PlaceElem::Lane(ix) => {
                    // A matrix in private memory is an array of its rows, a vector one of its
                    // components.
                    if matches!(ty, Type::Resource(ir::ResourceType::Buffer { .. })) {
                        in_buffer = true;
                    }
                    let (elem, n) = match ty {
                        Type::Array(elem, n) => (elem, n),
                        Type::Matrix(k, r, c) => (Box::new(Type::vec(k, c)), r as u32),
                        Type::Vector(k, n) => (Box::new(Type::Scalar(k)), n as u32),
                        Type::Resource(ir::ResourceType::Buffer { elem, .. }) => (elem, 0),
                        _ => return err("index of a non-array"),
                    };
                    let i = self.expr(*ix)?;
                    let inb = match dyn_bound.take() {
                        Some(count) => self.b.ins().icmp(IntCC::UnsignedLessThan, i, count),
                        None => self
                            .b
                            .ins()
                            .icmp_imm_s(IntCC::UnsignedLessThan, i, n as i64),
                    };
                    let zero = self.iconst(0);
                    let safe = self.b.ins().select(inb, i, zero);
                    let wide = self.b.ins().uextend(PTR, safe);
                    let scaled = self.b.ins().imul_imm_s(wide, self.m.size_of(&elem) as i64);
                    addr = self.b.ins().iadd(addr, scaled);
                    valid = Some(match valid {
                        Some(v) => self.b.ins().band(v, inb),
                        None => inb,
                    });
                    ty = *elem;
                }
                ir::PlaceElem::Components(c) => {
                    let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
                    comps = Some(c.clone());
                    ty = Type::vec(k, c.len() as u8);
                }
            }
            // A matrix reached in buffer memory is column-major unless its field says
            // `row_major`.
            if in_buffer && layout == Layout::Plain && !field_row_major {
                if let Type::Matrix(..) = ty {
                    layout = Layout::Columns;
                }
            }
        }
        Ok((
            Loc::Mem {
                addr,
                offset,
                valid,
                comps,
                layout,
            },
            ty,
        ))
    }

    fn read(&mut self, p: &ir::Place) -> R<Value> {
        let (loc, ty) = self.place(p)?;
        if let (
            Type::Matrix(k, r, c),
            Loc::Mem {
                addr,
                offset,
                valid,
                layout: Layout::Columns,
                ..
            },
        ) = (&ty, &loc)
        {
            // Column-major in the buffer, row-major as a value.
            let (k, r, c, a, o, v) = (*k, *r, *c, *addr, *offset, *valid);
            let dst = self.mat_slot(k, r, c);
            if v.is_some() {
                self.zero_bytes(dst, 0, k.size() * r as u32 * c as u32);
            }
            self.guarded(v, |g| {
                g.transpose_copy(dst, 0, a, o, k, r, c, false);
                Ok(())
            })?;
            return Ok(dst);
        }
        if let (
            Type::Matrix(k, r, c),
            Loc::Mem {
                addr,
                offset,
                valid,
                ..
            },
        ) = (&ty, &loc)
        {
            let (k, r, c) = (*k, *r, *c);
            let row_major = match p.root {
                ir::PlaceRoot::Global(g) => match self.m.global(g).kind {
                    ir::GlobalKind::CBufferField { row_major, .. } => Some(row_major),
                    _ => None,
                },
                _ => None,
            };
            let size = k.size() * r as u32 * c as u32;
            let s = self.slot(size);
            let dst = self.b.ins().stack_addr(PTR, s, 0);
            if let Some(row_major) = row_major {
                // Constant-buffer packing: one 16-byte register per row or column.
                for i in 0..r {
                    for j in 0..c {
                        let o = if row_major {
                            i as i32 * 16 + j as i32 * 4
                        } else {
                            j as i32 * 16 + i as i32 * 4
                        };
                        let v = self
                            .b
                            .ins()
                            .load(Self::mem_scalar(k), flags(), *addr, offset + o);
                        self.b
                            .ins()
                            .store(flags(), v, dst, (i as i32 * c as i32 + j as i32) * 4);
                    }
                }
            } else {
                if valid.is_some() {
                    self.zero_bytes(dst, 0, size);
                }
                let (a, o) = (*addr, *offset);
                self.guarded(*valid, |g| {
                    g.copy_bytes(dst, 0, a, o, size);
                    Ok(())
                })?;
            }
            return Ok(dst);
        }
        match loc {
            Loc::Var(v, var_ty, comps) => {
                let val = self.b.use_var(v);
                match comps {
                    None => Ok(val),
                    Some(c) => Ok(self.swizzle(val, &var_ty, &c)),
                }
            }
            Loc::VarLane(v, var_ty, i) => {
                // Past the last component: 0.
                let val = self.b.use_var(v);
                let mut r = self.zero(&ty)?;
                for j in 0..var_ty.components().unwrap_or(1) {
                    let l = self.lane(val, &var_ty, j);
                    let hit = self.b.ins().icmp_imm_s(IntCC::Equal, i, j as i64);
                    r = self.b.ins().select(hit, l, r);
                }
                Ok(r)
            }
            Loc::Mem {
                addr,
                offset,
                valid,
                comps,
                layout,
            } => {
                let val = match (comps, layout) {
                    (comps, Layout::Strided(st)) => {
                        // A row of a column-major matrix: lanes `st` apart.
                        let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
                        let idx: Vec<u8> = match comps {
                            Some(c) => c,
                            None => (0..ty.components().unwrap_or(1)).collect(),
                        };
                        let lanes: Vec<Value> = idx
                            .iter()
                            .map(|i| self.load_scalar(k, addr, offset + st * *i as i32))
                            .collect();
                        self.build(k, &lanes)
                    }
                    (None, _) => self.load_value(&ty, addr, offset)?,
                    (Some(c), _) => {
                        let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
                        let w = k.size() as i32;
                        let lanes: Vec<Value> = c
                            .iter()
                            .map(|i| self.load_scalar(k, addr, offset + w * *i as i32))
                            .collect();
                        self.build(k, &lanes)
                    }
                };
                match valid {
                    None => Ok(val),
                    Some(ok) => {
                        let z = self.zero(&ty)?;
                        Ok(self.b.ins().select(ok, val, z))
                    }
                }
            }
        }
    }

    fn write(&mut self, p: &ir::Place, v: Value) -> R<()> {
        let (loc, ty) = self.place(p)?;
        if let (
            Type::Matrix(k, r, c),
            Loc::Mem {
                addr,
                offset,
                valid,
                layout: Layout::Columns,
                ..
            },
        ) = (&ty, &loc)
        {
            let (k, r, c, a, o) = (*k, *r, *c, *addr, *offset);
            return self.guarded(*valid, |g| {
                g.transpose_copy(a, o, v, 0, k, r, c, true);
                Ok(())
            });
        }
        if let (
            Type::Matrix(..),
            Loc::Mem {
                addr,
                offset,
                valid,
                ..
            },
        ) = (&ty, &loc)
        {
            let size = self.m.size_of(&ty);
            let (a, o) = (*addr, *offset);
            return self.guarded(*valid, |g| {
                g.copy_bytes(a, o, v, 0, size);
                Ok(())
            });
        }
        match loc {
            Loc::VarLane(var, var_ty, i) => {
                // Past the last component: dropped.
                let mut cur = self.b.use_var(var);
                let k = var_ty.scalar_kind().unwrap_or(ScalarKind::Float);
                let l = if k == ScalarKind::Bool {
                    self.b.ins().uextend(types::I32, v)
                } else {
                    v
                };
                for j in 0..var_ty.components().unwrap_or(1) {
                    let ins = self.b.ins().insertlane(cur, l, j);
                    let hit = self.b.ins().icmp_imm_s(IntCC::Equal, i, j as i64);
                    cur = self.b.ins().select(hit, ins, cur);
                }
                self.b.def_var(var, cur);
                Ok(())
            }
            Loc::Var(var, var_ty, comps) => {
                match comps {
                    None => self.b.def_var(var, v),
                    Some(c) => {
                        let mut cur = self.b.use_var(var);
                        let k = var_ty.scalar_kind().unwrap_or(ScalarKind::Float);
                        for (j, ci) in c.iter().enumerate() {
                            let mut l = self.lane(v, &ty, j as u8);
                            if k == ScalarKind::Bool {
                                l = self.b.ins().uextend(types::I32, l);
                            }
                            cur = self.b.ins().insertlane(cur, l, *ci);
                        }
                        self.b.def_var(var, cur);
                    }
                }
                Ok(())
            }
            Loc::Mem {
                addr,
                offset,
                valid,
                comps,
                layout: Layout::Strided(st),
            } => self.guarded(valid, |g| {
                let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
                let idx: Vec<u8> = match comps {
                    Some(c) => c,
                    None => (0..ty.components().unwrap_or(1)).collect(),
                };
                for (j, ci) in idx.iter().enumerate() {
                    let l = g.lane(v, &ty, j as u8);
                    g.store_scalar(k, l, addr, offset + st * *ci as i32);
                }
                Ok(())
            }),
            Loc::Mem {
                addr,
                offset,
                valid,
                comps,
                ..
            } => self.guarded(valid, |g| match comps {
                None => g.store_value(&ty, v, addr, offset),
                Some(c) => {
                    let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
                    let w = k.size() as i32;
                    for (j, ci) in c.iter().enumerate() {
                        let l = g.lane(v, &ty, j as u8);
                        g.store_scalar(k, l, addr, offset + w * *ci as i32);
                    }
                    Ok(())
                }
            }),
        }
    }

    /// The address of an aggregate place (struct or array in memory).
    fn address(&mut self, p: &ir::Place) -> R<(Value, i32, Option<Value>, Type)> {
        let (loc, ty) = self.place(p)?;
        match loc {
            Loc::Mem {
                addr,
                offset,
                valid,
                comps: None,
                ..
            } => Ok((addr, offset, valid, ty)),
            _ => err("address of a value place"),
        }
    }

    fn swizzle(&mut self, v: Value, t: &Type, pat: &[u8]) -> Value {
        let k = t.scalar_kind().unwrap_or(ScalarKind::Float);
        if t.components() == Some(1) {
            let lanes = vec![v; pat.len()];
            return self.build(k, &lanes);
        }
        let lanes: Vec<Value> = pat.iter().map(|i| self.lane(v, t, *i)).collect();
        self.build(k, &lanes)
    }

    // ---- statements -------------------------------------------------------------------------

    fn stmt(&mut self, s: &ir::Stmt) -> R<()> {
        match s {
            ir::Stmt::Store(p, v) => {
                let v = self.expr(*v)?;
                self.write(p, v)
            }
            ir::Stmt::Copy(d, s) if self.cbuffer_field(s).is_some() => {
                // From constant-buffer packing into private (C-like) layout.
                let Some((row_major, ty)) = self.cbuffer_field(s) else {
                    return err("constant-buffer copy");
                };
                let (sa, so, _, _) = self.address(s)?;
                let (da, doff, dv, _) = self.address(d)?;
                self.guarded(dv, |g| g.cbuffer_copy(&ty, sa, so, da, doff, row_major))
            }
            ir::Stmt::Copy(d, s) => {
                let (sa, so, sv, ty) = self.address(s)?;
                let (da, doff, dv, _) = self.address(d)?;
                let size = self.m.size_of(&ty);
                let valid = match (sv, dv) {
                    (Some(a), Some(b)) => Some(self.b.ins().band(a, b)),
                    (a, b) => a.or(b),
                };
                let (sb, db) = (self.in_buffer(s), self.in_buffer(d));
                self.guarded(valid, |g| {
                    if (sb || db) && g.has_matrix(&ty) {
                        // Matrices inside change between buffer and private layout.
                        g.copy_typed(da, doff, db, sa, so, sb, &ty, false);
                    } else {
                        g.copy_bytes(da, doff, sa, so, size);
                    }
                    Ok(())
                })
            }
            ir::Stmt::Zero(p) => {
                let (loc, ty) = self.place(p)?;
                match loc {
                    Loc::Var(var, vt, None) => {
                        let z = self.zero(&vt)?;
                        self.b.def_var(var, z);
                        Ok(())
                    }
                    Loc::Mem {
                        addr,
                        offset,
                        valid,
                        comps: None,
                        ..
                    } => {
                        let size = self.m.size_of(&ty);
                        self.guarded(valid, |g| {
                            g.zero_bytes(addr, offset, size);
                            Ok(())
                        })
                    }
                    _ => {
                        let z = self.zero(&ty)?;
                        self.write(p, z)
                    }
                }
            }
            ir::Stmt::If(c, t, e) => {
                let c = self.expr(*c)?;
                let then = self.b.create_block();
                let els = self.b.create_block();
                let done = self.b.create_block();
                self.b.ins().brif(c, then, &[], els, &[]);
                self.b.switch_to_block(then);
                self.block(t)?;
                if !self.terminated() {
                    self.b.ins().jump(done, &[]);
                }
                self.b.switch_to_block(els);
                self.block(e)?;
                if !self.terminated() {
                    self.b.ins().jump(done, &[]);
                }
                self.b.switch_to_block(done);
                Ok(())
            }
            ir::Stmt::Loop(body, cont) => {
                let site = self.span;
                let head = self.b.create_block();
                let cblock = self.b.create_block();
                let exit = self.b.create_block();
                self.b.ins().jump(head, &[]);
                self.b.switch_to_block(head);
                self.loop_tick(site)?;
                self.loops.push((cblock, exit));
                self.block(body)?;
                if !self.terminated() {
                    self.b.ins().jump(cblock, &[]);
                }
                self.b.switch_to_block(cblock);
                self.block(cont)?;
                if !self.terminated() {
                    self.b.ins().jump(head, &[]);
                }
                self.loops.pop();
                self.b.switch_to_block(exit);
                Ok(())
            }
            ir::Stmt::Break | ir::Stmt::Continue => {
                let Some((c, e)) = self.loops.last().copied() else {
                    return err("break outside a loop");
                };
                let target = if matches!(s, ir::Stmt::Break) { e } else { c };
                self.b.ins().jump(target, &[]);
                Ok(())
            }
            ir::Stmt::Return(v) => {
                if let Some(v) = v {
                    let ty = self.f.expr(*v).ty.clone();
                    let val = self.expr(*v)?;
                    let Some(rp) = self.ret_ptr else {
                        return err("return value without a return slot");
                    };
                    self.store_value(&ty, val, rp, 0)?;
                }
                let z = self.iconst(0);
                self.b.ins().return_(&[z]);
                Ok(())
            }
            ir::Stmt::BindResource {
                alias,
                first,
                count,
                index,
            } => self.bind_resource(*alias, *first, *count, *index),
            ir::Stmt::ReturnAggregate(p) => {
                let Some(rp) = self.ret_ptr else {
                    return err("aggregate return without a return slot");
                };
                let (sa, so, sv, ty) = self.address(p)?;
                let size = self.m.size_of(&ty);
                if sv.is_some() {
                    self.zero_bytes(rp, 0, size);
                }
                self.guarded(sv, |g| {
                    g.copy_bytes(rp, 0, sa, so, size);
                    Ok(())
                })?;
                let z = self.iconst(0);
                self.b.ins().return_(&[z]);
                Ok(())
            }
            ir::Stmt::Call(fid, args, result) => self.call(*fid, args, *result),
            ir::Stmt::TraceRay(t) => self.trace_ray(t),
            // Both end the shader: the host returns a status that every caller passes up.
            ir::Stmt::Barrier { sync, device } => {
                let mode = self.iconst(
                    (*sync as i64 * dxr_abi::barrier::SYNC as i64)
                        | (*device as i64 * dxr_abi::barrier::DEVICE as i64),
                );
                self.host_call(HostFn::Barrier, &[mode])
            }
            ir::Stmt::CounterAdd { buffer, delta, old } => {
                let ir::GlobalKind::Resource { slot, .. } = self.m.global(*buffer).kind else {
                    return err("a counter on a non-resource");
                };
                let s = self.slot(4);
                let out = self.b.ins().stack_addr(PTR, s, 0);
                let sv = self.slot_value(slot);
                let d = self.iconst(*delta as i64);
                self.host_call(HostFn::CounterAdd, &[sv, d, out])?;
                let v = self.b.ins().load(types::I32, flags(), out, 0);
                let p = ir::Place::root(ir::PlaceRoot::Local(*old));
                self.write(&p, v)
            }
            ir::Stmt::Printf { format, args } => {
                // One 64-bit word a lane, in a stack buffer.
                let s = self.slot((args.len() * 8) as u32);
                let buf = self.b.ins().stack_addr(PTR, s, 0);
                for (i, a) in args.iter().enumerate() {
                    let v = self.expr(*a)?;
                    self.b.ins().store(flags(), v, buf, (i * 8) as i32);
                }
                let (Some(&gv), Some(text)) = (
                    self.strings.get(*format as usize),
                    self.m.strings.get(*format as usize),
                ) else {
                    return err("printf format string missing");
                };
                let fmt = self.b.ins().symbol_value(PTR, gv);
                let len = self.iconst(text.len() as i64);
                let count = self.iconst(args.len() as i64);
                self.host_call(HostFn::Printf, &[fmt, len, buf, count])
            }
            ir::Stmt::IgnoreHit => self.host_call(HostFn::IgnoreHit, &[]),
            ir::Stmt::AcceptHitAndEndSearch => self.host_call(HostFn::AcceptHitAndEndSearch, &[]),
            ir::Stmt::ReportHit {
                t,
                kind,
                attributes,
                attr_type,
                result,
            } => {
                let tv = self.expr(*t)?;
                let kv = self.expr(*kind)?;
                let (a, o, _, _) = self.address(attributes)?;
                let ptr = self.b.ins().iadd_imm_s(a, o as i64);
                let size = self.iconst(self.m.size_of(&Type::Struct(*attr_type)) as i64);
                let s = self.slot(4);
                let out = self.b.ins().stack_addr(PTR, s, 0);
                self.host_call(HostFn::ReportHit, &[tv, kv, ptr, size, out])?;
                let r = self.load_scalar(ScalarKind::Bool, out, 0);
                self.write(&ir::Place::root(ir::PlaceRoot::Local(*result)), r)
            }
            ir::Stmt::CallShader {
                index,
                param,
                param_type,
            } => {
                let iv = self.expr(*index)?;
                let (a, o, _, _) = self.address(param)?;
                let ptr = self.b.ins().iadd_imm_s(a, o as i64);
                let size = self.iconst(self.m.size_of(&Type::Struct(*param_type)) as i64);
                let id = self.iconst(self.m.layout_id(*param_type) as i64);
                self.host_call(HostFn::CallShader, &[iv, ptr, size, id])
            }
            ir::Stmt::RayQuery {
                handle,
                op,
                args,
                accel,
                ray,
                result,
            } => self.ray_query(*handle, *op, args, *accel, ray.as_ref(), *result),
            ir::Stmt::RawStore(g, addr, value) => {
                let vt = self.f.expr(*value).ty.clone();
                let a = self.expr(*addr)?;
                let v = self.expr(*value)?;
                let (ptr, ok) = self.raw_address(*g, a, self.m.size_of(&vt))?;
                self.guarded(Some(ok), |g| g.store_value(&vt, v, ptr, 0))
            }
            ir::Stmt::Atomic(op, place, value, old) => {
                let v = self.expr(*value)?;
                let (loc, ty) = self.place(place)?;
                let Loc::Mem {
                    addr,
                    offset,
                    valid,
                    comps: None,
                    ..
                } = loc
                else {
                    return err("atomic on a non-memory place");
                };
                let signed = ty.scalar_kind() == Some(ScalarKind::Int);
                use cranelift_codegen::ir::AtomicRmwOp as A;
                let rmw = match op {
                    ir::AtomicOp::Add => A::Add,
                    ir::AtomicOp::Min if signed => A::Smin,
                    ir::AtomicOp::Min => A::Umin,
                    ir::AtomicOp::Max if signed => A::Smax,
                    ir::AtomicOp::Max => A::Umax,
                    ir::AtomicOp::And => A::And,
                    ir::AtomicOp::Or => A::Or,
                    ir::AtomicOp::Xor => A::Xor,
                    ir::AtomicOp::Exchange => A::Xchg,
                };
                // Out-of-range atomics do nothing and return 0.
                let s = self.slot(4);
                let old_addr = self.b.ins().stack_addr(PTR, s, 0);
                let zero = self.iconst(0);
                self.b.ins().store(flags(), zero, old_addr, 0);
                self.guarded(valid, |g| {
                    let p = g.b.ins().iadd_imm_s(addr, offset as i64);
                    let r = g.b.ins().atomic_rmw(types::I32, flags(), rmw, p, v);
                    g.b.ins().store(flags(), r, old_addr, 0);
                    Ok(())
                })?;
                if let Some(o) = old {
                    let r = self.b.ins().load(types::I32, flags(), old_addr, 0);
                    self.write(o, r)?;
                }
                Ok(())
            }
            ir::Stmt::AtomicCompareExchange(place, compare, value, old) => {
                let c = self.expr(*compare)?;
                let v = self.expr(*value)?;
                let (loc, _) = self.place(place)?;
                let Loc::Mem {
                    addr,
                    offset,
                    valid,
                    comps: None,
                    ..
                } = loc
                else {
                    return err("compare-exchange on a non-memory place");
                };
                // Out of range: nothing happens and the original reads as 0.
                let s = self.slot(4);
                let old_addr = self.b.ins().stack_addr(PTR, s, 0);
                let zero = self.iconst(0);
                self.b.ins().store(flags(), zero, old_addr, 0);
                self.guarded(valid, |g| {
                    let p = g.b.ins().iadd_imm_s(addr, offset as i64);
                    let r = g.b.ins().atomic_cas(flags(), p, c, v);
                    g.b.ins().store(flags(), r, old_addr, 0);
                    Ok(())
                })?;
                if let Some(o) = old {
                    let r = self.b.ins().load(types::I32, flags(), old_addr, 0);
                    self.write(o, r)?;
                }
                Ok(())
            }
            ir::Stmt::TextureStore(g, coord, value) => {
                let (slot, k, n, layered) = match self.m.global(*g).kind {
                    ir::GlobalKind::Resource {
                        slot,
                        ty: ir::ResourceType::RwTexture2D(k, n),
                    } => (slot, k, n, false),
                    ir::GlobalKind::Resource {
                        slot,
                        ty: ir::ResourceType::Texture(_, k, n, true),
                    } => (slot, k, n, true),
                    _ => return err("texture store to a non-texture"),
                };
                let c = self.expr(*coord)?;
                let v = self.expr(*value)?;
                let (addr, inb) = if layered {
                    self.layered_texel_address(slot, c, n)?
                } else {
                    self.texel_address(slot, c, n)?
                };
                let vt = Type::vec(k, n);
                self.guarded(Some(inb), |g| g.store_value(&vt, v, addr, 0))
            }
        }
    }

    /// The address of `size` bytes at byte `addr` of a byte-address buffer, and whether they are
    /// inside it.
    fn raw_address(&mut self, g: ir::GlobalId, addr: Value, size: u32) -> R<(Value, Value)> {
        let ir::GlobalKind::Resource { slot, .. } = self.m.global(g).kind else {
            return err("raw access to a non-resource");
        };
        let desc = self.resource_desc(slot);
        let data = self.b.ins().load(PTR, flags(), desc, rd::DATA);
        let len = self.b.ins().load(types::I64, flags(), desc, rd::LEN);
        let a64 = self.b.ins().uextend(PTR, addr);
        let end = self.b.ins().iadd_imm_s(a64, size as i64);
        let ok = self.b.ins().icmp(IntCC::UnsignedLessThanOrEqual, end, len);
        let zero = self.b.ins().iconst(PTR, 0);
        let off = self.b.ins().select(ok, a64, zero);
        let ptr = self.b.ins().iadd(data, off);
        Ok((ptr, ok))
    }

    /// The address of texel `coord` (uint2) and whether it is inside the texture.
    fn texel_address(&mut self, slot: u32, coord: Value, n: u8) -> R<(Value, Value)> {
        let desc = self.resource_desc(slot);
        let data = self.b.ins().load(PTR, flags(), desc, rd::DATA);
        let w = self.b.ins().load(types::I32, flags(), desc, rd::WIDTH);
        let h = self.b.ins().load(types::I32, flags(), desc, rd::HEIGHT);
        let x = self.b.ins().extractlane(coord, 0);
        let y = self.b.ins().extractlane(coord, 1);
        let inx = self.b.ins().icmp(IntCC::UnsignedLessThan, x, w);
        let iny = self.b.ins().icmp(IntCC::UnsignedLessThan, y, h);
        let inb = self.b.ins().band(inx, iny);
        let x64 = self.b.ins().uextend(PTR, x);
        let y64 = self.b.ins().uextend(PTR, y);
        let w64 = self.b.ins().uextend(PTR, w);
        let row = self.b.ins().imul(y64, w64);
        let idx = self.b.ins().iadd(row, x64);
        let bytes = self.b.ins().imul_imm_s(idx, 4 * n as i64);
        let zero = self.b.ins().iconst(PTR, 0);
        let bytes = self.b.ins().select(inb, bytes, zero);
        let addr = self.b.ins().iadd(data, bytes);
        Ok((addr, inb))
    }

    /// [`Self::texel_address`] for a texture of layers: `coord` is (x, y, layer).
    fn layered_texel_address(&mut self, slot: u32, coord: Value, n: u8) -> R<(Value, Value)> {
        let desc = self.resource_desc(slot);
        let data = self.b.ins().load(PTR, flags(), desc, rd::DATA);
        let w = self.b.ins().load(types::I32, flags(), desc, rd::WIDTH);
        let h = self.b.ins().load(types::I32, flags(), desc, rd::HEIGHT);
        let d = self.b.ins().load(types::I32, flags(), desc, rd::DEPTH);
        let x = self.b.ins().extractlane(coord, 0);
        let y = self.b.ins().extractlane(coord, 1);
        let z = self.b.ins().extractlane(coord, 2);
        let inx = self.b.ins().icmp(IntCC::UnsignedLessThan, x, w);
        let iny = self.b.ins().icmp(IntCC::UnsignedLessThan, y, h);
        let inz = self.b.ins().icmp(IntCC::UnsignedLessThan, z, d);
        let inb = self.b.ins().band(inx, iny);
        let inb = self.b.ins().band(inb, inz);
        let [x64, y64, z64, w64, h64] = [x, y, z, w, h].map(|v| self.b.ins().uextend(PTR, v));
        let layer = self.b.ins().imul(z64, h64);
        let row = self.b.ins().iadd(layer, y64);
        let row = self.b.ins().imul(row, w64);
        let idx = self.b.ins().iadd(row, x64);
        let bytes = self.b.ins().imul_imm_s(idx, 4 * n as i64);
        let zero = self.b.ins().iconst(PTR, 0);
        let bytes = self.b.ins().select(inb, bytes, zero);
        let addr = self.b.ins().iadd(data, bytes);
        Ok((addr, inb))
    }

    /// A binding slot as an i32 for host calls: constant, or an alias's element slot (−1 when
    /// its index was out of range).
    /// The binding slots of a sampling expression's texture and sampler.
    fn texture_sampler_slots(&self, texture: ir::GlobalId, sampler: ir::GlobalId) -> R<(u32, u32)> {
        match (&self.m.global(texture).kind, &self.m.global(sampler).kind) {
            (
                ir::GlobalKind::Resource { slot: ts, .. },
                ir::GlobalKind::Resource { slot: ss, .. },
            ) => Ok((*ts, *ss)),
            _ => err("sampling from a non-resource"),
        }
    }

    fn slot_value(&mut self, slot: u32) -> Value {
        if slot & dxr_abi::RESOURCE_ALIAS_BIT == 0 {
            return self.iconst(slot as i64);
        }
        let var = self.alias_slot_var(slot);
        self.b.use_var(var)
    }

    fn alias_slot_var(&mut self, slot: u32) -> Variable {
        if let Some(v) = self.alias_slots.get(&slot) {
            return *v;
        }
        let v = self.b.declare_var(types::I32);
        self.alias_slots.insert(slot, v);
        v
    }

    fn alias_var(&mut self, slot: u32) -> Variable {
        if let Some(v) = self.aliases.get(&slot) {
            return *v;
        }
        let v = self.b.declare_var(PTR);
        self.aliases.insert(slot, v);
        v
    }

    /// Starts every resource alias of the function at the null descriptor, so each path has a
    /// value (BindResource then points it at an element).
    fn init_aliases(&mut self, b: &ir::Block) {
        for (st, _) in b {
            match st {
                ir::Stmt::BindResource { alias, .. } if !self.aliases.contains_key(alias) => {
                    let table = self
                        .b
                        .ins()
                        .load(PTR, flags(), self.ctx, ctx_offsets::RESOURCES);
                    let null = self.b.ins().iadd_imm_s(table, -(rd::SIZE as i64));
                    let var = self.alias_var(*alias);
                    self.b.def_var(var, null);
                    let minus_one = self.iconst(-1);
                    let svar = self.alias_slot_var(*alias);
                    self.b.def_var(svar, minus_one);
                }
                ir::Stmt::If(_, t, e) | ir::Stmt::Loop(t, e) => {
                    self.init_aliases(t);
                    self.init_aliases(e);
                }
                _ => {}
            }
        }
    }

    fn bind_resource(&mut self, alias: u32, first: u32, count: u32, index: ir::ExprId) -> R<()> {
        let i = self.expr(index)?;
        let inb = self
            .b
            .ins()
            .icmp_imm_s(IntCC::UnsignedLessThan, i, count as i64);
        let i64v = self.b.ins().uextend(types::I64, i);
        let slot = self.b.ins().iadd_imm_s(i64v, first as i64);
        let null = self.b.ins().iconst(types::I64, -1);
        let slot = self.b.ins().select(inb, slot, null);
        let table = self
            .b
            .ins()
            .load(PTR, flags(), self.ctx, ctx_offsets::RESOURCES);
        let off = self.b.ins().imul_imm_s(slot, rd::SIZE as i64);
        let desc = self.b.ins().iadd(table, off);
        let var = self.alias_var(alias);
        self.b.def_var(var, desc);
        let slot32 = self.b.ins().ireduce(types::I32, slot);
        let svar = self.alias_slot_var(alias);
        self.b.def_var(svar, slot32);
        Ok(())
    }

    fn trace_ray(&mut self, t: &ir::TraceRay) -> R<()> {
        use dxr_abi::TraceRayArgs as A;
        let ir::GlobalKind::Resource { slot, .. } = self.m.global(t.accel).kind else {
            return err("TraceRay on a non-resource");
        };
        let vals = [
            self.expr(t.flags)?,
            self.expr(t.mask)?,
            self.expr(t.contribution)?,
            self.expr(t.multiplier)?,
            self.expr(t.miss)?,
        ];
        let ss = self.slot(std::mem::size_of::<A>() as u32);
        let args = self.b.ins().stack_addr(PTR, ss, 0);
        let accel = self.slot_value(slot);
        self.b
            .ins()
            .store(flags(), accel, args, offset_of!(A, accel_slot) as i32);
        let offs = [
            offset_of!(A, ray_flags),
            offset_of!(A, instance_mask),
            offset_of!(A, ray_contribution),
            offset_of!(A, geometry_multiplier),
            offset_of!(A, miss_index),
        ];
        for (v, o) in vals.iter().zip(offs) {
            self.b.ins().store(flags(), *v, args, o as i32);
        }
        let psize = self.m.size_of(&Type::Struct(t.payload_type));
        let ps = self.iconst(psize as i64);
        self.b
            .ins()
            .store(flags(), ps, args, offset_of!(A, payload_size) as i32);
        let pid = self.iconst(self.m.layout_id(t.payload_type) as i64);
        self.b
            .ins()
            .store(flags(), pid, args, offset_of!(A, payload_type) as i32);
        let (ra, ro, _, _) = self.address(&t.ray)?;
        self.copy_bytes(args, offset_of!(A, ray) as i32, ra, ro, 32);
        let (pa, po, _, _) = self.address(&t.payload)?;
        let payload = self.b.ins().iadd_imm_s(pa, po as i64);
        self.host_call(HostFn::TraceRay, &[args, payload])
    }

    /// A RayQuery method: 32-bit arguments (for TraceRayInline: accel slot, flags, mask and the
    /// 8 ray words) go in a buffer, up to 12 result words come back in another.
    fn ray_query(
        &mut self,
        handle: Option<ir::ExprId>,
        op: Option<dxr_abi::RayQueryOp>,
        args: &[ir::ExprId],
        accel: Option<ir::GlobalId>,
        ray: Option<&ir::Place>,
        result: Option<ir::LocalId>,
    ) -> R<()> {
        let h = match handle {
            Some(h) => self.expr(h)?,
            None => self.iconst(-1),
        };
        let ss = self.slot(4 * 12);
        let buf = self.b.ins().stack_addr(PTR, ss, 0);
        let mut off = 0;
        if let Some(g) = accel {
            let ir::GlobalKind::Resource { slot, .. } = self.m.global(g).kind else {
                return err("TraceRayInline on a non-resource");
            };
            let s = self.slot_value(slot);
            self.b.ins().store(flags(), s, buf, 0);
            off = 4;
        }
        for a in args {
            let v = self.expr(*a)?;
            self.b.ins().store(flags(), v, buf, off);
            off += 4;
        }
        if let Some(r) = ray {
            let (ra, ro, _, _) = self.address(r)?;
            self.copy_bytes(buf, off, ra, ro, 32);
        }
        let os = self.slot(4 * 12);
        let out = self.b.ins().stack_addr(PTR, os, 0);
        // u32::MAX allocates a query.
        let opv = self.iconst(op.map_or(-1, |o| o as i64));
        self.host_call(HostFn::RayQuery, &[h, opv, buf, out])?;
        if let Some(l) = result {
            let ty = self.f.locals[l.0 as usize].ty.clone();
            let v = self.load_value(&ty, out, 0)?;
            self.write(&ir::Place::root(ir::PlaceRoot::Local(l)), v)?;
        }
        Ok(())
    }

    fn call(&mut self, fid: ir::FuncId, args: &[ir::Arg], result: Option<ir::LocalId>) -> R<()> {
        let callee = self.m.function(fid);
        let Some(fref) = self.funcs.get(&fid.0).copied() else {
            return err("call to an undeclared function");
        };
        let _ = self.callee_sigs.get(&fid.0);
        let mut vals = vec![self.ctx];
        let ret_slot = if callee.ret != Type::Void {
            let s = self.slot(self.m.size_of(&callee.ret));
            let a = self.b.ins().stack_addr(PTR, s, 0);
            vals.push(a);
            Some(s)
        } else {
            None
        };
        // Out and inout arguments go through temporaries and are copied back after the call,
        // in parameter order.
        let mut copy_back = Vec::new();
        for (p, a) in callee.params.iter().zip(args) {
            match a {
                ir::Arg::Value(e) => {
                    let v = self.expr(*e)?;
                    // Matrices go by pointer; the callee gets its own copy.
                    let v = if let Type::Matrix(..) = p.ty {
                        self.load_value(&p.ty, v, 0)?
                    } else {
                        v
                    };
                    vals.push(v);
                }
                ir::Arg::Aggregate(place) | ir::Arg::Ref(place) => {
                    let size = self.m.size_of(&p.ty);
                    let s = self.slot(size);
                    let tmp = self.b.ins().stack_addr(PTR, s, 0);
                    let copy_in =
                        matches!(a, ir::Arg::Aggregate(_)) || p.kind == ir::ParamKind::InOut;
                    if p.ty.is_value() {
                        if copy_in {
                            let v = self.read(place)?;
                            self.store_value(&p.ty, v, tmp, 0)?;
                        } else {
                            self.zero_bytes(tmp, 0, size);
                        }
                    } else if copy_in {
                        let (sa, so, _, _) = self.address(place)?;
                        self.copy_bytes(tmp, 0, sa, so, size);
                    } else {
                        self.zero_bytes(tmp, 0, size);
                    }
                    if matches!(a, ir::Arg::Ref(_)) {
                        copy_back.push((place.clone(), p.ty.clone(), tmp));
                    }
                    vals.push(tmp);
                }
            }
        }
        let call = self.b.ins().call(fref, &vals);
        let status = self.b.inst_results(call)[0];
        self.check_status(status);
        for (place, ty, tmp) in copy_back {
            if ty.is_value() {
                let v = self.load_value(&ty, tmp, 0)?;
                self.write(&place, v)?;
            } else {
                let (da, doff, _, _) = self.address(&place)?;
                let size = self.m.size_of(&ty);
                self.copy_bytes(da, doff, tmp, 0, size);
            }
        }
        if let (Some(l), Some(s)) = (result, ret_slot) {
            let a = self.b.ins().stack_addr(PTR, s, 0);
            let ty = callee.ret.clone();
            let place = ir::Place::root(ir::PlaceRoot::Local(l));
            if ty.is_value() {
                let v = self.load_value(&ty, a, 0)?;
                self.write(&place, v)?;
            } else {
                let (da, doff, _, _) = self.address(&place)?;
                self.copy_bytes(da, doff, a, 0, self.m.size_of(&ty));
            }
        }
        Ok(())
    }

    // ---- expressions ------------------------------------------------------------------------

    fn expr(&mut self, id: ir::ExprId) -> R<Value> {
        let e = self.f.expr(id);
        let ty = e.ty.clone();
        if let Type::Matrix(k, r, c) = ty {
            if let Some(v) = self.matrix_expr(&e.kind, k, r, c)? {
                return Ok(v);
            }
        }
        if let (Type::Vector(k, n), true) = (&ty, is_wide(&ty)) {
            if let Some(v) = self.wide_expr(&e.kind, *k, *n)? {
                return Ok(v);
            }
        }
        match &e.kind {
            ExprKind::Literal(l) => Ok(match l {
                ir::Literal::Bool(b) => self.b.ins().iconst(types::I8, *b as i64),
                ir::Literal::Int(i) => self.iconst(*i as i64),
                ir::Literal::Uint(u) => self.iconst(*u as i32 as i64),
                ir::Literal::Float(f) => self.b.ins().f32const(*f),
                ir::Literal::Int64(i) => self.b.ins().iconst(types::I64, *i),
                ir::Literal::Uint64(u) => self.b.ins().iconst(types::I64, *u as i64),
                ir::Literal::Double(d) => self.b.ins().f64const(*d),
            }),
            ExprKind::Load(p) => self.read(p),
            ExprKind::Compose(parts) => {
                let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
                let mut lanes = Vec::new();
                for p in parts {
                    let pt = self.f.expr(*p).ty.clone();
                    let v = self.expr(*p)?;
                    for i in 0..pt.components().unwrap_or(1) {
                        lanes.push(self.lane(v, &pt, i));
                    }
                }
                Ok(self.build(k, &lanes))
            }
            ExprKind::Splat(v) => {
                let st = self.f.expr(*v).ty.clone();
                let x = self.expr(*v)?;
                let n = ty.components().unwrap_or(1) as usize;
                let k = st.scalar_kind().unwrap_or(ScalarKind::Float);
                Ok(self.build(k, &vec![x; n]))
            }
            ExprKind::Swizzle(v, pat) => {
                let st = self.f.expr(*v).ty.clone();
                let x = self.expr(*v)?;
                Ok(self.swizzle(x, &st, pat))
            }
            ExprKind::Unary(op, v) => {
                let x = self.expr(*v)?;
                let k = ty.scalar_kind().unwrap_or(ScalarKind::Float);
                Ok(match op {
                    ir::UnaryOp::Neg if k.is_float() => self.b.ins().fneg(x),
                    ir::UnaryOp::Neg => self.b.ins().ineg(x),
                    ir::UnaryOp::BitNot => self.b.ins().bnot(x),
                    ir::UnaryOp::Not => {
                        if ty.components() == Some(1) {
                            self.b.ins().bxor_imm_s(x, 1)
                        } else {
                            let one = self.iconst(1);
                            let ones = self.b.ins().splat(types::I32X4, one);
                            self.b.ins().bxor(x, ones)
                        }
                    }
                })
            }
            ExprKind::Binary(op, a, b) => {
                let ot = self.f.expr(*a).ty.clone();
                let x = self.expr(*a)?;
                let y = self.expr(*b)?;
                self.binary(*op, &ot, x, y)
            }
            ExprKind::Convert(v) => {
                let st = self.f.expr(*v).ty.clone();
                let x = self.expr(*v)?;
                self.convert(x, &st, &ty)
            }
            ExprKind::Select(c, a, b) => {
                let ct = self.f.expr(*c).ty.clone();
                let cv = self.expr(*c)?;
                let x = self.expr(*a)?;
                let y = self.expr(*b)?;
                if ct.components() == Some(1) {
                    Ok(self.b.ins().select(cv, x, y))
                } else {
                    let mask = self.b.ins().ineg(cv);
                    let vt = value_type(&ty).unwrap_or(types::I32X4);
                    let mask = if vt == types::F32X4 {
                        self.b.ins().bitcast(
                            types::F32X4,
                            MemFlagsData::new().with_endianness(cl::Endianness::Little),
                            mask,
                        )
                    } else {
                        mask
                    };
                    Ok(self.b.ins().bitselect(mask, x, y))
                }
            }
            ExprKind::Math(f, args) => self.math(*f, args, &ty),
            ExprKind::SystemValue(sv) => {
                let info = sv.info();
                let field = match sv {
                    Intrinsic::DispatchRaysIndex => Some(ctx_offsets::DISPATCH_INDEX),
                    Intrinsic::DispatchRaysDimensions => Some(ctx_offsets::DISPATCH_DIMS),
                    _ => None,
                };
                if let Some(offset) = field {
                    // Read from the context (two host calls per ray were a tenth of a simple
                    // shader's time); a stage the table does not allow still goes to the host,
                    // which reports it.
                    let stage =
                        self.b
                            .ins()
                            .load(types::I32, flags(), self.ctx, ctx_offsets::STAGE);
                    let one = self.iconst(1);
                    let bit = self.b.ins().ishl(one, stage);
                    let allowed = self.b.ins().band_imm_u(bit, info.stages.0 as i64);
                    let refuse = self.b.create_block();
                    let go_on = self.b.create_block();
                    self.b.ins().brif(allowed, go_on, &[], refuse, &[]);
                    self.b.set_cold_block(refuse);
                    self.b.switch_to_block(refuse);
                    let ss = self.slot(16);
                    let out = self.b.ins().stack_addr(PTR, ss, 0);
                    let i = self.iconst(*sv as i64);
                    self.host_call(HostFn::SysVal, &[i, out])?;
                    self.b.ins().jump(go_on, &[]);
                    self.b.switch_to_block(go_on);
                    return self.load_value(&ty, self.ctx, offset);
                }
                let words = info.returns.words() as u32;
                let ss = self.slot(4 * words.max(1));
                let out = self.b.ins().stack_addr(PTR, ss, 0);
                let i = self.iconst(*sv as i64);
                self.host_call(HostFn::SysVal, &[i, out])?;
                match info.returns {
                    ValueType::Bool => Ok(self.load_scalar(ScalarKind::Bool, out, 0)),
                    _ => self.load_value(&ty, out, 0),
                }
            }
            ExprKind::MatrixResize(_) => err("matrix resize with a non-matrix result"),
            ExprKind::ResourceSlot(g) => {
                let ir::GlobalKind::Resource { slot, .. } = self.m.global(*g).kind else {
                    return err("resource slot of a non-resource");
                };
                let s = self.slot_value(slot);
                Ok(self.b.ins().iadd_imm_s(s, 1))
            }
            ExprKind::ResourceInfo(g, what) => {
                let ir::GlobalKind::Resource { slot, .. } = self.m.global(*g).kind else {
                    return err("resource info of a non-resource");
                };
                let desc = self.resource_desc(slot);
                Ok(match what {
                    ir::ResourceInfo::Width => {
                        self.b.ins().load(types::I32, flags(), desc, rd::WIDTH)
                    }
                    ir::ResourceInfo::Height => {
                        self.b.ins().load(types::I32, flags(), desc, rd::HEIGHT)
                    }
                    ir::ResourceInfo::Depth => {
                        self.b.ins().load(types::I32, flags(), desc, rd::DEPTH)
                    }
                    ir::ResourceInfo::Cubes => {
                        let d = self.b.ins().load(types::I32, flags(), desc, rd::DEPTH);
                        self.b.ins().udiv_imm_u(d, 6)
                    }
                    ir::ResourceInfo::Stride => {
                        self.b.ins().load(types::I32, flags(), desc, rd::STRIDE)
                    }
                    ir::ResourceInfo::Bytes => {
                        let l = self.b.ins().load(types::I64, flags(), desc, rd::LEN);
                        self.b.ins().ireduce(types::I32, l)
                    }
                })
            }
            ExprKind::RawLoad(g, addr) => {
                let a = self.expr(*addr)?;
                let (ptr, ok) = self.raw_address(*g, a, self.m.size_of(&ty))?;
                let done = self.b.create_block();
                let vt = value_type(&ty).unwrap_or(types::I32);
                self.b.append_block_param(done, vt);
                let then = self.b.create_block();
                let z = self.zero(&ty)?;
                self.b
                    .ins()
                    .brif(ok, then, &[], done, &[BlockArg::Value(z)]);
                self.b.switch_to_block(then);
                let v = self.load_value(&ty, ptr, 0)?;
                self.b.ins().jump(done, &[BlockArg::Value(v)]);
                self.b.switch_to_block(done);
                Ok(self.b.block_params(done)[0])
            }
            ExprKind::Gather {
                texture,
                sampler,
                uv,
                channel,
            } => {
                let (ts, ss) = self.texture_sampler_slots(*texture, *sampler)?;
                let uvt = self.f.expr(*uv).ty.clone();
                let uvv = self.expr(*uv)?;
                let u = self.lane(uvv, &uvt, 0);
                let v = self.lane(uvv, &uvt, 1);
                let s = self.slot(16);
                let out = self.b.ins().stack_addr(PTR, s, 0);
                let tsv = self.slot_value(ts);
                let ssv = self.slot_value(ss);
                let c = self.iconst(*channel as i64);
                self.host_call(HostFn::Gather, &[tsv, ssv, u, v, c, out])?;
                self.load_value(&ty, out, 0)
            }
            ExprKind::Sample {
                texture,
                sampler,
                uv,
                lod,
            } => {
                let (ts, ss) = self.texture_sampler_slots(*texture, *sampler)?;
                let uvt = self.f.expr(*uv).ty.clone();
                let uvv = self.expr(*uv)?;
                let l = self.expr(*lod)?;
                if let ir::GlobalKind::Resource {
                    ty: ir::ResourceType::Texture(shape, ..),
                    ..
                } = self.m.global(*texture).kind
                {
                    // Layered shapes: the (u, v, w) vector goes by pointer.
                    let cs = self.slot(16);
                    let cp = self.b.ins().stack_addr(PTR, cs, 0);
                    self.store_value(&Type::vec(ScalarKind::Float, 4), uvv, cp, 0)?;
                    let s = self.slot(16);
                    let out = self.b.ins().stack_addr(PTR, s, 0);
                    let tsv = self.slot_value(ts);
                    let ssv = self.slot_value(ss);
                    let shv = self.iconst(shape as i64);
                    self.host_call(HostFn::SampleLayers, &[tsv, ssv, shv, cp, l, out])?;
                    return self.load_value(&ty, out, 0);
                }
                let u = self.lane(uvv, &uvt, 0);
                let v = self.lane(uvv, &uvt, 1);
                let s = self.slot(16);
                let out = self.b.ins().stack_addr(PTR, s, 0);
                let tsv = self.slot_value(ts);
                let ssv = self.slot_value(ss);
                self.host_call(HostFn::Sample, &[tsv, ssv, u, v, l, out])?;
                self.load_value(&ty, out, 0)
            }
            ExprKind::TextureLoad(g, coord) => {
                let (slot, n, layered) = match self.m.global(*g).kind {
                    ir::GlobalKind::Resource {
                        slot,
                        ty: ir::ResourceType::RwTexture2D(_, n) | ir::ResourceType::Texture2D(_, n),
                    } => (slot, n, false),
                    ir::GlobalKind::Resource {
                        slot,
                        ty: ir::ResourceType::Texture(_, _, n, _),
                    } => (slot, n, true),
                    _ => return err("texture load from a non-texture"),
                };
                let c = self.expr(*coord)?;
                let (addr, inb) = if layered {
                    self.layered_texel_address(slot, c, n)?
                } else {
                    self.texel_address(slot, c, n)?
                };
                let done = self.b.create_block();
                let vt = value_type(&ty).unwrap_or(types::F32X4);
                self.b.append_block_param(done, vt);
                let then = self.b.create_block();
                let z = self.zero(&ty)?;
                self.b
                    .ins()
                    .brif(inb, then, &[], done, &[BlockArg::Value(z)]);
                self.b.switch_to_block(then);
                let v = self.load_value(&ty, addr, 0)?;
                self.b.ins().jump(done, &[BlockArg::Value(v)]);
                self.b.switch_to_block(done);
                Ok(self.b.block_params(done)[0])
            }
        }
    }

    /// Applies a scalar operation lane by lane (for operations Cranelift has no SIMD form of).
    fn per_lane(
        &mut self,
        t: &Type,
        rk: ScalarKind,
        x: Value,
        y: Value,
        f: &mut dyn FnMut(&mut Self, Value, Value) -> Value,
    ) -> Value {
        let n = t.components().unwrap_or(1);
        if n == 1 {
            return f(self, x, y);
        }
        let lanes: Vec<Value> = (0..n)
            .map(|i| {
                let a = self.lane(x, t, i);
                let b = self.lane(y, t, i);
                f(self, a, b)
            })
            .collect();
        self.build(rk, &lanes)
    }

    fn binary(&mut self, op: ir::BinaryOp, t: &Type, x: Value, y: Value) -> R<Value> {
        use ir::BinaryOp as B;
        let k = t.scalar_kind().unwrap_or(ScalarKind::Float);
        if let (Type::Vector(_, n), true) = (t, is_wide(t)) {
            let mut lanes = Vec::new();
            for i in 0..*n {
                let a = self.lane(x, t, i);
                let b = self.lane(y, t, i);
                lanes.push(self.binary(op, &Type::Scalar(k), a, b)?);
            }
            let rk = if op.is_comparison() {
                ScalarKind::Bool
            } else {
                k
            };
            return Ok(self.build(rk, &lanes));
        }
        let vector = t.components() != Some(1);
        if op.is_comparison() {
            let v = if k.is_float() {
                let cc = match op {
                    B::Eq => FloatCC::Equal,
                    B::Ne => FloatCC::NotEqual,
                    B::Lt => FloatCC::LessThan,
                    B::Le => FloatCC::LessThanOrEqual,
                    B::Gt => FloatCC::GreaterThan,
                    _ => FloatCC::GreaterThanOrEqual,
                };
                self.b.ins().fcmp(cc, x, y)
            } else {
                let signed = k.is_signed();
                let cc = match (op, signed) {
                    (B::Eq, _) => IntCC::Equal,
                    (B::Ne, _) => IntCC::NotEqual,
                    (B::Lt, true) => IntCC::SignedLessThan,
                    (B::Le, true) => IntCC::SignedLessThanOrEqual,
                    (B::Gt, true) => IntCC::SignedGreaterThan,
                    (B::Ge, true) => IntCC::SignedGreaterThanOrEqual,
                    (B::Lt, false) => IntCC::UnsignedLessThan,
                    (B::Le, false) => IntCC::UnsignedLessThanOrEqual,
                    (B::Gt, false) => IntCC::UnsignedGreaterThan,
                    _ => IntCC::UnsignedGreaterThanOrEqual,
                };
                self.b.ins().icmp(cc, x, y)
            };
            if vector {
                // Lane masks (all ones) → 0/1 lanes.
                let v = if k == ScalarKind::Float {
                    self.b.ins().bitcast(
                        types::I32X4,
                        MemFlagsData::new().with_endianness(cl::Endianness::Little),
                        v,
                    )
                } else {
                    v
                };
                return Ok(self.b.ins().ushr_imm_s(v, 31));
            }
            return Ok(v);
        }
        let float = k.is_float();
        Ok(match (op, k) {
            (B::Add, _) if float => self.b.ins().fadd(x, y),
            (B::Sub, _) if float => self.b.ins().fsub(x, y),
            (B::Mul, _) if float => self.b.ins().fmul(x, y),
            (B::Div, _) if float => self.b.ins().fdiv(x, y),
            (B::Rem, _) if float => {
                // fmod-style: x - y * trunc(x / y), the sign of x.
                let q = self.b.ins().fdiv(x, y);
                let t = self.b.ins().trunc(q);
                let m = self.b.ins().fmul(y, t);
                self.b.ins().fsub(x, m)
            }
            (B::Add, _) => self.b.ins().iadd(x, y),
            (B::Sub, _) => self.b.ins().isub(x, y),
            (B::Mul, _) => self.b.ins().imul(x, y),
            (B::Div | B::Rem, _) => {
                let signed = k.is_signed();
                let rem = op == B::Rem;
                self.per_lane(t, k, x, y, &mut |g, a, b| g.guarded_div(a, b, signed, rem))
            }
            (B::Shl | B::Shr, _) => {
                let signed = k.is_signed();
                let left = op == B::Shl;
                let mask = k.size() as i64 * 8 - 1;
                self.per_lane(t, k, x, y, &mut |g, a, b| {
                    // Shift counts are masked to the operand width (DXC).
                    let s = g.b.ins().band_imm_s(b, mask);
                    if left {
                        g.b.ins().ishl(a, s)
                    } else if signed {
                        g.b.ins().sshr(a, s)
                    } else {
                        g.b.ins().ushr(a, s)
                    }
                })
            }
            (B::And | B::LogicalAnd, _) => self.b.ins().band(x, y),
            (B::Or | B::LogicalOr, _) => self.b.ins().bor(x, y),
            (B::Xor, _) => self.b.ins().bxor(x, y),
            _ => return err(format!("binary {} on {:?}", op.name(), k)),
        })
    }

    /// Integer division without traps: x / 0 gives 0xFFFFFFFF (D3D's unsigned rule, also used for
    /// signed as our policy), and INT_MIN / -1 wraps.
    fn guarded_div(&mut self, a: Value, b: Value, signed: bool, rem: bool) -> Value {
        let ty = self.b.func.dfg.value_type(a);
        let is_zero = self.b.ins().icmp_imm_s(IntCC::Equal, b, 0);
        let one = self.b.ins().iconst(ty, 1);
        let mut safe = self.b.ins().select(is_zero, one, b);
        if signed {
            let int_min = if ty == types::I64 {
                i64::MIN
            } else {
                i32::MIN as i64
            };
            let min = self.b.ins().icmp_imm_s(IntCC::Equal, a, int_min);
            let neg1 = self.b.ins().icmp_imm_s(IntCC::Equal, b, -1);
            let both = self.b.ins().band(min, neg1);
            safe = self.b.ins().select(both, one, safe);
        }
        let r = match (signed, rem) {
            (true, false) => self.b.ins().sdiv(a, safe),
            (true, true) => self.b.ins().srem(a, safe),
            (false, false) => self.b.ins().udiv(a, safe),
            (false, true) => self.b.ins().urem(a, safe),
        };
        let all = self.b.ins().iconst(ty, -1);
        self.b.ins().select(is_zero, all, r)
    }

    fn convert(&mut self, x: Value, from: &Type, to: &Type) -> R<Value> {
        let (Some(kf), Some(kt)) = (from.scalar_kind(), to.scalar_kind()) else {
            return err("conversion of a non-value");
        };
        let n = to.components().unwrap_or(1);
        let lanes: Vec<Value> = (0..n)
            .map(|i| {
                let l = self.lane(x, from, i);
                self.convert_scalar(l, kf, kt)
            })
            .collect();
        Ok(self.build(kt, &lanes))
    }

    fn convert_scalar(&mut self, x: Value, from: ScalarKind, to: ScalarKind) -> Value {
        use ScalarKind::*;
        let tt = Self::mem_scalar(to);
        match (from, to) {
            _ if from == to => x,
            (Bool, Float | Double) => {
                let i = self.b.ins().uextend(types::I32, x);
                self.b.ins().fcvt_from_uint(tt, i)
            }
            (Bool, _) => self.b.ins().uextend(tt, x),
            (Float | Double, Bool) => {
                let z = self.fzero(from);
                self.b.ins().fcmp(FloatCC::NotEqual, x, z)
            }
            (_, Bool) => self.b.ins().icmp_imm_s(IntCC::NotEqual, x, 0),
            (Float, Double) => self.b.ins().fpromote(types::F64, x),
            (Double, Float) => self.demote(x),
            (Float | Double, _) if to.is_signed() => self.b.ins().fcvt_to_sint_sat(tt, x),
            (Float | Double, _) => self.b.ins().fcvt_to_uint_sat(tt, x),
            (_, Float | Double) if from.is_signed() => self.b.ins().fcvt_from_sint(tt, x),
            (_, Float | Double) => self.b.ins().fcvt_from_uint(tt, x),
            // Integer to integer: same width keeps the bits; narrower wraps; wider extends by
            // the source's signedness.
            _ if from.size() == to.size() => x,
            _ if from.size() > to.size() => self.b.ins().ireduce(tt, x),
            _ if from.is_signed() => self.b.ins().sextend(tt, x),
            _ => self.b.ins().uextend(tt, x),
        }
    }

    /// `0.0` of a float kind.
    fn fzero(&mut self, k: ScalarKind) -> Value {
        if k == ScalarKind::Double {
            self.b.ins().f64const(0.0)
        } else {
            self.b.ins().f32const(0.0)
        }
    }

    /// `double` → `float` rounding toward zero, a finite overflow giving the largest finite
    /// float (fact sheet §9.3): round to nearest, then step one ulp toward zero when that went
    /// away from zero. INF and NaN pass through.
    fn demote(&mut self, x: Value) -> Value {
        let f = self.b.ins().fdemote(types::F32, x);
        let back = self.b.ins().fpromote(types::F64, f);
        let ab = self.b.ins().fabs(back);
        let ax = self.b.ins().fabs(x);
        let away = self.b.ins().fcmp(FloatCC::GreaterThan, ab, ax);
        let bits = self.bitcast_to(f, types::I32);
        let down = self.b.ins().iadd_imm_s(bits, -1);
        let bits = self.b.ins().select(away, down, bits);
        self.bitcast_to(bits, types::F32)
    }

    /// IEEE minNum/maxNum: the non-NaN operand wins (Cranelift's fmin/fmax propagate NaN).
    fn min_max_float(&mut self, x: Value, y: Value, max: bool, vector: bool) -> Value {
        let r = if max {
            self.b.ins().fmax(x, y)
        } else {
            self.b.ins().fmin(x, y)
        };
        let xn = self.b.ins().fcmp(FloatCC::Unordered, x, x);
        let yn = self.b.ins().fcmp(FloatCC::Unordered, y, y);
        if vector {
            let le = MemFlagsData::new().with_endianness(cl::Endianness::Little);
            let xn = self.b.ins().bitcast(types::F32X4, le, xn);
            let yn = self.b.ins().bitcast(types::F32X4, le, yn);
            let r = self.b.ins().bitselect(xn, y, r);
            self.b.ins().bitselect(yn, x, r)
        } else {
            let r = self.b.ins().select(xn, y, r);
            self.b.ins().select(yn, x, r)
        }
    }

    /// Σ x[i]·y[i] in lane order, so the result does not depend on the vector width.
    fn dot(&mut self, x: Value, y: Value, t: &Type) -> Value {
        let p = self.b.ins().fmul(x, y);
        let n = t.components().unwrap_or(1);
        let mut acc = self.lane(p, t, 0);
        for i in 1..n {
            let l = self.lane(p, t, i);
            acc = self.b.ins().fadd(acc, l);
        }
        acc
    }

    /// A pure float host function (transcendentals), lane by lane.
    fn host_math(&mut self, op: dxr_abi::MathOp, x: Value, y: Option<Value>) -> Value {
        let table = self.b.ins().load(PTR, flags(), self.ctx, ctx_offsets::HOST);
        let h = if y.is_some() {
            HostFn::Math2
        } else {
            HostFn::Math1
        };
        let fptr = self.b.ins().load(PTR, flags(), table, host_fn_offset(h));
        let sig = self.host_sigs[&h];
        let opv = self.iconst(op as i64);
        let mut args = vec![opv, x];
        args.extend(y);
        let call = self.b.ins().call_indirect(sig, fptr, &args);
        self.b.inst_results(call)[0]
    }

    /// Applies `f` to each lane of `x` (of type `t`), building a value of kind `out`.
    fn map1(
        &mut self,
        t: &Type,
        out: ScalarKind,
        x: Value,
        f: &mut dyn FnMut(&mut Self, Value) -> Value,
    ) -> Value {
        let n = t.components().unwrap_or(1);
        let lanes: Vec<Value> = (0..n)
            .map(|i| {
                let l = self.lane(x, t, i);
                f(self, l)
            })
            .collect();
        self.build(out, &lanes)
    }

    fn fconst(&mut self, t: &Type, v: f32) -> Value {
        let c = self.b.ins().f32const(v);
        if t.components() == Some(1) {
            c
        } else {
            self.b.ins().splat(types::F32X4, c)
        }
    }

    fn int_dot(&mut self, x: Value, y: Value, t: &Type) -> Value {
        let p = self.b.ins().imul(x, y);
        let n = t.components().unwrap_or(1);
        let mut acc = self.lane(p, t, 0);
        for i in 1..n {
            let l = self.lane(p, t, i);
            acc = self.b.ins().iadd(acc, l);
        }
        acc
    }

    /// The determinant of a row-major n×n matrix by Laplace expansion along the first row.
    fn determinant(&mut self, m: &[Value], n: usize) -> Value {
        if n == 1 {
            return m[0];
        }
        if n == 2 {
            let a = self.b.ins().fmul(m[0], m[3]);
            let b = self.b.ins().fmul(m[1], m[2]);
            return self.b.ins().fsub(a, b);
        }
        let mut acc: Option<Value> = None;
        for j in 0..n {
            let minor: Vec<Value> = (1..n)
                .flat_map(|r| (0..n).filter(move |c| *c != j).map(move |c| r * n + c))
                .map(|i| m[i])
                .collect();
            let d = self.determinant(&minor, n - 1);
            let t = self.b.ins().fmul(m[j], d);
            acc = Some(match acc {
                None => t,
                Some(a) if j % 2 == 1 => self.b.ins().fsub(a, t),
                Some(a) => self.b.ins().fadd(a, t),
            });
        }
        acc.unwrap_or(m[0])
    }

    fn frac(&mut self, x: Value) -> Value {
        let f = self.b.ins().floor(x);
        self.b.ins().fsub(x, f)
    }

    fn bitcast_to(&mut self, x: Value, to: cl::Type) -> Value {
        let le = MemFlagsData::new().with_endianness(cl::Endianness::Little);
        if self.b.func.dfg.value_type(x) == to {
            x
        } else {
            self.b.ins().bitcast(to, le, x)
        }
    }

    fn math(&mut self, f: ir::MathFn, args: &[ir::ExprId], rty: &Type) -> R<Value> {
        use dxr_abi::MathOp as O;
        use ir::MathFn as M;
        if f == M::Mul {
            return self.mul_vector(args, rty);
        }
        let at = self.f.expr(args[0]).ty.clone();
        let mut v = Vec::new();
        for a in args {
            v.push(self.expr(*a)?);
        }
        let k = at.scalar_kind().unwrap_or(ScalarKind::Float);
        let vector = at.components() != Some(1);
        let float = k.is_float();
        Ok(match f {
            M::Mul | M::Transpose => return err("matrix-valued math on the scalar path"),
            M::Determinant => {
                // `v[0]` points at the row-major matrix.
                let Some((n, _)) = at.matrix_dims() else {
                    return err("determinant of a non-matrix");
                };
                let n = n as usize;
                let elems: Vec<Value> = (0..n * n)
                    .map(|i| self.load_scalar(ScalarKind::Float, v[0], i as i32 * 4))
                    .collect();
                self.determinant(&elems, n)
            }
            M::Faceforward => {
                // dot(i, ng) < 0 ? n : −n
                let d = self.dot(v[1], v[2], &at);
                let zero = self.b.ins().f32const(0.0);
                let lt = self.b.ins().fcmp(FloatCC::LessThan, d, zero);
                let neg = self.b.ins().fneg(v[0]);
                let lanes: Vec<Value> = (0..at.components().unwrap_or(1))
                    .map(|i| {
                        let p = self.lane(v[0], &at, i);
                        let q = self.lane(neg, &at, i);
                        self.b.ins().select(lt, p, q)
                    })
                    .collect();
                self.build(ScalarKind::Float, &lanes)
            }
            M::Ldexp => {
                let e = self.map1(&at, ScalarKind::Float, v[1], &mut |g, x| {
                    g.host_math(O::Exp2, x, None)
                });
                self.b.ins().fmul(v[0], e)
            }
            M::Frexp | M::FrexpExponent => {
                // Bits: exponent field e8 = (u >> 23) & 0xFF. Zero and denormals (e8 = 0) give
                // 0 and 0; otherwise the mantissa keeps the sign with the exponent field set to
                // 126 (so it lies in [0.5, 1)) and the exponent is e8 − 126.
                let lanes: Vec<Value> = (0..at.components().unwrap_or(1))
                    .map(|i| {
                        let x = self.lane(v[0], &at, i);
                        let u = self.bitcast_to(x, types::I32);
                        let e8 = self.b.ins().ushr_imm_u(u, 23);
                        let e8 = self.b.ins().band_imm_u(e8, 0xFF);
                        let zero_i = self.b.ins().iconst(types::I32, 0);
                        let is_zero = self.b.ins().icmp_imm_u(IntCC::Equal, e8, 0);
                        if f == M::FrexpExponent {
                            let e = self.b.ins().iadd_imm_s(e8, -126);
                            let e = self.b.ins().select(is_zero, zero_i, e);
                            self.b.ins().fcvt_from_sint(types::F32, e)
                        } else {
                            let m = self.b.ins().band_imm_u(u, 0x807F_FFFF);
                            let m = self.b.ins().bor_imm_u(m, 0x3F00_0000);
                            let m = self.b.ins().select(is_zero, zero_i, m);
                            self.bitcast_to(m, types::F32)
                        }
                    })
                    .collect();
                self.build(ScalarKind::Float, &lanes)
            }
            M::Dot => self.dot_any(v[0], v[1], &at)?,
            M::Length => {
                let d = self.dot(v[0], v[0], &at);
                self.b.ins().sqrt(d)
            }
            M::Distance => {
                let d = self.b.ins().fsub(v[0], v[1]);
                let s = self.dot(d, d, &at);
                self.b.ins().sqrt(s)
            }
            M::Normalize => {
                let d = self.dot(v[0], v[0], &at);
                let s = self.b.ins().sqrt(d);
                let one = self.b.ins().f32const(1.0);
                let r = self.b.ins().fdiv(one, s);
                let r = if vector {
                    self.b.ins().splat(types::F32X4, r)
                } else {
                    r
                };
                self.b.ins().fmul(v[0], r)
            }
            M::Reflect => {
                let d = self.dot(v[0], v[1], &at);
                let two = self.b.ins().f32const(2.0);
                let d2 = self.b.ins().fmul(two, d);
                let d2 = if vector {
                    self.b.ins().splat(types::F32X4, d2)
                } else {
                    d2
                };
                let m = self.b.ins().fmul(d2, v[1]);
                self.b.ins().fsub(v[0], m)
            }
            M::Refract => {
                // d = dot(i, n); k = 1 − eta²(1 − d²); k ≥ 0 ? eta·i − (eta·d + sqrt(k))·n : 0
                let (i, n, eta) = (v[0], v[1], v[2]);
                let d = self.dot(i, n, &at);
                let one = self.b.ins().f32const(1.0);
                let d2 = self.b.ins().fmul(d, d);
                let omd = self.b.ins().fsub(one, d2);
                let e2 = self.b.ins().fmul(eta, eta);
                let t = self.b.ins().fmul(e2, omd);
                let kk = self.b.ins().fsub(one, t);
                let sk = self.b.ins().sqrt(kk);
                let ed = self.b.ins().fmul(eta, d);
                let c = self.b.ins().fadd(ed, sk);
                let (etav, cv) = if vector {
                    (
                        self.b.ins().splat(types::F32X4, eta),
                        self.b.ins().splat(types::F32X4, c),
                    )
                } else {
                    (eta, c)
                };
                let a = self.b.ins().fmul(etav, i);
                let bb = self.b.ins().fmul(cv, n);
                let r = self.b.ins().fsub(a, bb);
                let zero = self.b.ins().f32const(0.0);
                let ok = self.b.ins().fcmp(FloatCC::GreaterThanOrEqual, kk, zero);
                let z = self.zero(&at)?;
                self.b.ins().select(ok, r, z)
            }
            M::Cross => {
                let a: Vec<Value> = (0..3).map(|i| self.lane(v[0], &at, i)).collect();
                let b: Vec<Value> = (0..3).map(|i| self.lane(v[1], &at, i)).collect();
                let mut c = Vec::new();
                for (i, j) in [(1, 2), (2, 0), (0, 1)] {
                    let p = self.b.ins().fmul(a[i], b[j]);
                    let q = self.b.ins().fmul(a[j], b[i]);
                    c.push(self.b.ins().fsub(p, q));
                }
                self.build(ScalarKind::Float, &c)
            }
            M::Sqrt => self.b.ins().sqrt(v[0]),
            M::Rsqrt => {
                let s = self.b.ins().sqrt(v[0]);
                let one = self.fconst(&at, 1.0);
                self.b.ins().fdiv(one, s)
            }
            M::Rcp => {
                let one = self.fconst(&at, 1.0);
                self.b.ins().fdiv(one, v[0])
            }
            M::Floor => self.b.ins().floor(v[0]),
            M::Ceil => self.b.ins().ceil(v[0]),
            M::Trunc => self.b.ins().trunc(v[0]),
            M::Round => self.b.ins().nearest(v[0]),
            M::Frac => self.frac(v[0]),
            M::Abs => match k {
                ScalarKind::Float | ScalarKind::Double => self.b.ins().fabs(v[0]),
                ScalarKind::Int | ScalarKind::Int64 => self.b.ins().iabs(v[0]),
                _ => v[0],
            },
            M::Min | M::Max => {
                let max = f == M::Max;
                self.min_max(k, v[0], v[1], max, vector)
            }
            M::Clamp => {
                let lo = self.min_max(k, v[0], v[1], true, vector);
                self.min_max(k, lo, v[2], false, vector)
            }
            M::Saturate => {
                let z = self.fconst(&at, 0.0);
                let o = self.fconst(&at, 1.0);
                let lo = self.min_max_float(v[0], z, true, vector);
                self.min_max_float(lo, o, false, vector)
            }
            M::Lerp => {
                let d = self.b.ins().fsub(v[1], v[0]);
                let m = self.b.ins().fmul(v[2], d);
                self.b.ins().fadd(v[0], m)
            }
            M::Mad if float => {
                let m = self.b.ins().fmul(v[0], v[1]);
                self.b.ins().fadd(m, v[2])
            }
            M::Mad => {
                let m = self.b.ins().imul(v[0], v[1]);
                self.b.ins().iadd(m, v[2])
            }
            M::Fma => self.b.ins().fma(v[0], v[1], v[2]),
            M::Fmod => {
                // q = x/y; f = frac(|q|), negated when q < 0; result f·y (DXC's lowering).
                let (x, y) = (v[0], v[1]);
                let n = at.components().unwrap_or(1);
                let lanes: Vec<Value> = (0..n)
                    .map(|i| {
                        let a = self.lane(x, &at, i);
                        let b = self.lane(y, &at, i);
                        let q = self.b.ins().fdiv(a, b);
                        let aq = self.b.ins().fabs(q);
                        let fr = self.frac(aq);
                        let neg = self.b.ins().fneg(fr);
                        let zero = self.b.ins().f32const(0.0);
                        let lt = self.b.ins().fcmp(FloatCC::LessThan, q, zero);
                        let fr = self.b.ins().select(lt, neg, fr);
                        self.b.ins().fmul(fr, b)
                    })
                    .collect();
                self.build(ScalarKind::Float, &lanes)
            }
            M::Step => {
                // step(y, x) = x < y ? 0 : 1
                let (y, x) = (v[0], v[1]);
                let n = at.components().unwrap_or(1);
                let lanes: Vec<Value> = (0..n)
                    .map(|i| {
                        let yl = self.lane(y, &at, i);
                        let xl = self.lane(x, &at, i);
                        let lt = self.b.ins().fcmp(FloatCC::LessThan, xl, yl);
                        let zero = self.b.ins().f32const(0.0);
                        let one = self.b.ins().f32const(1.0);
                        self.b.ins().select(lt, zero, one)
                    })
                    .collect();
                self.build(ScalarKind::Float, &lanes)
            }
            M::Smoothstep => {
                // t = saturate((x − a)/(b − a)); t·t·(3 − 2t)
                let num = self.b.ins().fsub(v[2], v[0]);
                let den = self.b.ins().fsub(v[1], v[0]);
                let q = self.b.ins().fdiv(num, den);
                let z = self.fconst(&at, 0.0);
                let o = self.fconst(&at, 1.0);
                let lo = self.min_max_float(q, z, true, vector);
                let t = self.min_max_float(lo, o, false, vector);
                let two = self.fconst(&at, 2.0);
                let three = self.fconst(&at, 3.0);
                let tt = self.b.ins().fmul(two, t);
                let s = self.b.ins().fsub(three, tt);
                let t2 = self.b.ins().fmul(t, t);
                self.b.ins().fmul(t2, s)
            }
            M::Degrees => {
                let c = self.fconst(&at, 180.0 / std::f32::consts::PI);
                self.b.ins().fmul(v[0], c)
            }
            M::Radians => {
                let c = self.fconst(&at, std::f32::consts::PI / 180.0);
                self.b.ins().fmul(v[0], c)
            }
            M::Sin
            | M::Cos
            | M::Tan
            | M::Asin
            | M::Acos
            | M::Atan
            | M::Sinh
            | M::Cosh
            | M::Tanh
            | M::Exp2
            | M::Log2 => {
                let op = match f {
                    M::Sin => O::Sin,
                    M::Cos => O::Cos,
                    M::Tan => O::Tan,
                    M::Asin => O::Asin,
                    M::Acos => O::Acos,
                    M::Atan => O::Atan,
                    M::Sinh => O::Sinh,
                    M::Cosh => O::Cosh,
                    M::Tanh => O::Tanh,
                    M::Exp2 => O::Exp2,
                    _ => O::Log2,
                };
                self.map1(&at, ScalarKind::Float, v[0], &mut |g, x| {
                    g.host_math(op, x, None)
                })
            }
            M::Exp => {
                // exp(x) = exp2(x · log2(e))
                let c = self.fconst(&at, std::f32::consts::LOG2_E);
                let x = self.b.ins().fmul(v[0], c);
                self.map1(&at, ScalarKind::Float, x, &mut |g, x| {
                    g.host_math(O::Exp2, x, None)
                })
            }
            M::Log | M::Log10 => {
                let l = self.map1(&at, ScalarKind::Float, v[0], &mut |g, x| {
                    g.host_math(O::Log2, x, None)
                });
                let c = if f == M::Log {
                    std::f32::consts::LN_2
                } else {
                    std::f32::consts::LN_2 / std::f32::consts::LN_10
                };
                let c = self.fconst(&at, c);
                self.b.ins().fmul(l, c)
            }
            M::Pow => {
                let two = matches!(self.f.expr(args[1]).kind, ExprKind::Literal(ir::Literal::Float(x)) if x == 2.0);
                if two {
                    // A constant exponent of 2 is x·x (DXC), so pow(-2, 2) = 4.
                    self.b.ins().fmul(v[0], v[0])
                } else {
                    // pow(x, y) = exp2(y · log2(x)): NaN for x < 0 and for pow(0, 0).
                    let l = self.map1(&at, ScalarKind::Float, v[0], &mut |g, x| {
                        g.host_math(O::Log2, x, None)
                    });
                    let p = self.b.ins().fmul(v[1], l);
                    self.map1(&at, ScalarKind::Float, p, &mut |g, x| {
                        g.host_math(O::Exp2, x, None)
                    })
                }
            }
            M::Atan2 => {
                let (y, x) = (v[0], v[1]);
                let n = at.components().unwrap_or(1);
                let lanes: Vec<Value> = (0..n)
                    .map(|i| {
                        let yl = self.lane(y, &at, i);
                        let xl = self.lane(x, &at, i);
                        self.host_math(O::Atan2, yl, Some(xl))
                    })
                    .collect();
                self.build(ScalarKind::Float, &lanes)
            }
            M::Sign => self.map1(&at, ScalarKind::Int, v[0], &mut |g, x| {
                let (gt, lt) = match k {
                    ScalarKind::Float | ScalarKind::Double => {
                        let z = g.fzero(k);
                        (
                            g.b.ins().fcmp(FloatCC::GreaterThan, x, z),
                            g.b.ins().fcmp(FloatCC::LessThan, x, z),
                        )
                    }
                    ScalarKind::Int | ScalarKind::Int64 => (
                        g.b.ins().icmp_imm_s(IntCC::SignedGreaterThan, x, 0),
                        g.b.ins().icmp_imm_s(IntCC::SignedLessThan, x, 0),
                    ),
                    _ => (
                        g.b.ins().icmp_imm_s(IntCC::NotEqual, x, 0),
                        g.b.ins().iconst(types::I8, 0),
                    ),
                };
                let gt = g.b.ins().uextend(types::I32, gt);
                let lt = g.b.ins().uextend(types::I32, lt);
                g.b.ins().isub(gt, lt)
            }),
            M::IsNan | M::IsInf | M::IsFinite => {
                self.map1(&at, ScalarKind::Bool, v[0], &mut |g, x| match f {
                    M::IsNan => g.b.ins().fcmp(FloatCC::Unordered, x, x),
                    _ => {
                        let a = g.b.ins().fabs(x);
                        let inf = g.b.ins().f32const(f32::INFINITY);
                        let cc = if f == M::IsInf {
                            FloatCC::Equal
                        } else {
                            FloatCC::LessThan
                        };
                        g.b.ins().fcmp(cc, a, inf)
                    }
                })
            }
            M::Any | M::All => {
                let n = at.components().unwrap_or(1);
                let mut acc: Option<Value> = None;
                for i in 0..n {
                    let l = self.lane(v[0], &at, i);
                    let b = self.convert_scalar(l, k, ScalarKind::Bool);
                    acc = Some(match acc {
                        None => b,
                        Some(a) if f == M::Any => self.b.ins().bor(a, b),
                        Some(a) => self.b.ins().band(a, b),
                    });
                }
                acc.unwrap_or_else(|| self.b.ins().iconst(types::I8, 0))
            }
            // Bit positions and counts are `uint` for 64-bit operands too.
            M::Countbits => self.map1(&at, ScalarKind::Uint, v[0], &mut |g, x| {
                let c = g.b.ins().popcnt(x);
                g.narrow_to_i32(c)
            }),
            M::Reversebits => {
                let out = if k.is_64bit() {
                    ScalarKind::Uint64
                } else {
                    ScalarKind::Uint
                };
                self.map1(&at, out, v[0], &mut |g, x| g.b.ins().bitrev(x))
            }
            M::Firstbitlow => self.map1(&at, ScalarKind::Uint, v[0], &mut |g, x| {
                let tz = g.b.ins().ctz(x);
                let tz = g.narrow_to_i32(tz);
                let none = g.iconst(-1);
                let zero = g.b.ins().icmp_imm_s(IntCC::Equal, x, 0);
                g.b.ins().select(zero, none, tz)
            }),
            M::Firstbithigh => self.map1(&at, ScalarKind::Uint, v[0], &mut |g, x| {
                // For signed kinds, the first bit that differs from the sign: search ~x when
                // x < 0.
                let x = if k.is_signed() {
                    let neg = g.b.ins().icmp_imm_s(IntCC::SignedLessThan, x, 0);
                    let inv = g.b.ins().bnot(x);
                    g.b.ins().select(neg, inv, x)
                } else {
                    x
                };
                let lz = g.b.ins().clz(x);
                let lz = g.narrow_to_i32(lz);
                let top = g.iconst(k.size() as i64 * 8 - 1);
                let idx = g.b.ins().isub(top, lz);
                let none = g.iconst(-1);
                let zero = g.b.ins().icmp_imm_s(IntCC::Equal, x, 0);
                g.b.ins().select(zero, none, idx)
            }),
            M::Asuint | M::Asint | M::Asfloat => {
                let to = value_type(rty).unwrap_or(types::I32);
                self.bitcast_to(v[0], to)
            }
            M::F32tof16 => self.map1(&at, ScalarKind::Uint, v[0], &mut |g, x| {
                let r = g.host_math(O::F32ToF16, x, None);
                g.bitcast_to(r, types::I32)
            }),
            M::F16tof32 => self.map1(&at, ScalarKind::Float, v[0], &mut |g, x| {
                let bits = g.bitcast_to(x, types::F32);
                g.host_math(O::F16ToF32, bits, None)
            }),
        })
    }

    /// A fresh r × c row-major matrix whose element (i, j) is element `src(i, j)` (an index into
    /// the row-major elements) of the matrix at `m`.
    fn rearrange(
        &mut self,
        m: Value,
        k: ScalarKind,
        r: u8,
        c: u8,
        src: impl Fn(i32, i32) -> i32,
    ) -> Value {
        let dst = self.mat_slot(k, r, c);
        let w = k.size() as i32;
        let t = Self::mem_scalar(k);
        for i in 0..r as i32 {
            for j in 0..c as i32 {
                let v = self.b.ins().load(t, flags(), m, src(i, j) * w);
                self.b.ins().store(flags(), v, dst, (i * c as i32 + j) * w);
            }
        }
        dst
    }

    /// A 64-bit integer result of a bit count as `uint`.
    fn narrow_to_i32(&mut self, v: Value) -> Value {
        if self.b.func.dfg.value_type(v) == types::I64 {
            self.b.ins().ireduce(types::I32, v)
        } else {
            v
        }
    }

    /// `-v` (64-bit vectors lane by lane).
    fn negate(&mut self, v: Value, t: &Type) -> Value {
        let k = t.scalar_kind().unwrap_or(ScalarKind::Float);
        if is_wide(t) {
            return self.map1(t, k, v, &mut |g, l| {
                if k.is_float() {
                    g.b.ins().fneg(l)
                } else {
                    g.b.ins().ineg(l)
                }
            });
        }
        if k.is_float() {
            self.b.ins().fneg(v)
        } else {
            self.b.ins().ineg(v)
        }
    }

    /// A fresh row-major matrix slot and its address.
    fn mat_slot(&mut self, k: ScalarKind, r: u8, c: u8) -> Value {
        let s = self.slot(k.size() * r as u32 * c as u32);
        self.b.ins().stack_addr(PTR, s, 0)
    }

    fn mat_row(&mut self, m: Value, k: ScalarKind, c: u8, i: u8) -> Value {
        let w = k.size() as i32;
        let lanes: Vec<Value> = (0..c)
            .map(|j| self.load_scalar(k, m, (i as i32 * c as i32 + j as i32) * w))
            .collect();
        self.build(k, &lanes)
    }

    fn mat_store_row(&mut self, m: Value, k: ScalarKind, c: u8, i: u8, row: Value) {
        let t = Type::vec(k, c);
        let w = k.size() as i32;
        for j in 0..c {
            let l = self.lane(row, &t, j);
            self.store_scalar(k, l, m, (i as i32 * c as i32 + j as i32) * w);
        }
    }

    /// Matrix-valued expressions produce the address of a fresh row-major slot. `None` means
    /// the generic path handles it (loads, system values, calls' results).
    /// Expressions with a 64-bit vector result, lane by lane (`None`: the generic path, which
    /// goes through `lane` and `build`, handles it).
    fn wide_expr(&mut self, kind: &ExprKind, k: ScalarKind, n: u8) -> R<Option<Value>> {
        let t = Type::Vector(k, n);
        Ok(Some(match kind {
            ExprKind::Unary(op, a) => {
                let x = self.expr(*a)?;
                let mut lanes = Vec::new();
                for i in 0..n {
                    let l = self.lane(x, &t, i);
                    lanes.push(match op {
                        ir::UnaryOp::Neg if k.is_float() => self.b.ins().fneg(l),
                        ir::UnaryOp::Neg => self.b.ins().ineg(l),
                        ir::UnaryOp::BitNot => self.b.ins().bnot(l),
                        ir::UnaryOp::Not => return err("`!` with a 64-bit result"),
                    });
                }
                self.build(k, &lanes)
            }
            ExprKind::Select(c, a, b) => {
                let ct = self.f.expr(*c).ty.clone();
                let cv = self.expr(*c)?;
                let x = self.expr(*a)?;
                let y = self.expr(*b)?;
                let mut lanes = Vec::new();
                for i in 0..n {
                    let ci = self.lane(cv, &ct, i.min(ct.components().unwrap_or(1) - 1));
                    let xl = self.lane(x, &t, i);
                    let yl = self.lane(y, &t, i);
                    lanes.push(self.b.ins().select(ci, xl, yl));
                }
                self.build(k, &lanes)
            }
            ExprKind::Math(ir::MathFn::Mul, args) => self.mul_vector(args, &t)?,
            ExprKind::Math(f, args) => {
                let ats: Vec<Type> = args.iter().map(|a| self.f.expr(*a).ty.clone()).collect();
                let mut vals = Vec::new();
                for a in args {
                    vals.push(self.expr(*a)?);
                }
                let mut lanes = Vec::new();
                for i in 0..n {
                    let ls: Vec<Value> = vals
                        .iter()
                        .zip(&ats)
                        .map(|(v, at)| self.lane(*v, at, i))
                        .collect();
                    lanes.push(self.scalar_math64(*f, k, &ls)?);
                }
                self.build(k, &lanes)
            }
            _ => return Ok(None),
        }))
    }

    /// The math intrinsics defined on 64-bit scalars, on one lane.
    fn scalar_math64(&mut self, f: ir::MathFn, k: ScalarKind, v: &[Value]) -> R<Value> {
        use ir::MathFn as M;
        Ok(match f {
            M::Abs if k.is_float() => self.b.ins().fabs(v[0]),
            M::Abs if k.is_signed() => self.b.ins().iabs(v[0]),
            M::Abs => v[0],
            M::Min | M::Max => self.min_max(k, v[0], v[1], f == M::Max, false),
            M::Clamp => {
                let lo = self.min_max(k, v[0], v[1], true, false);
                self.min_max(k, lo, v[2], false, false)
            }
            M::Mad if k.is_float() => {
                let m = self.b.ins().fmul(v[0], v[1]);
                self.b.ins().fadd(m, v[2])
            }
            M::Mad => {
                let m = self.b.ins().imul(v[0], v[1]);
                self.b.ins().iadd(m, v[2])
            }
            M::Fma => self.b.ins().fma(v[0], v[1], v[2]),
            _ => return err(format!("`{}` on 64-bit vectors", f.name())),
        })
    }

    fn matrix_expr(&mut self, kind: &ExprKind, k: ScalarKind, r: u8, c: u8) -> R<Option<Value>> {
        let w = k.size() as i32;
        Ok(Some(match kind {
            ExprKind::Compose(parts) => {
                let dst = self.mat_slot(k, r, c);
                let mut idx = 0i32;
                for p in parts {
                    let pt = self.f.expr(*p).ty.clone();
                    let v = self.expr(*p)?;
                    for i in 0..pt.components().unwrap_or(1) {
                        let l = self.lane(v, &pt, i);
                        self.store_scalar(k, l, dst, idx * w);
                        idx += 1;
                    }
                }
                dst
            }
            ExprKind::Splat(s) => {
                let v = self.expr(*s)?;
                let dst = self.mat_slot(k, r, c);
                for i in 0..(r as i32 * c as i32) {
                    self.store_scalar(k, v, dst, i * w);
                }
                dst
            }
            ExprKind::Unary(_, a) => {
                let m = self.expr(*a)?;
                let dst = self.mat_slot(k, r, c);
                for i in 0..r {
                    let row = self.mat_row(m, k, c, i);
                    let neg = self.negate(row, &Type::vec(k, c));
                    self.mat_store_row(dst, k, c, i, neg);
                }
                dst
            }
            ExprKind::Binary(op, a, b) => {
                let x = self.expr(*a)?;
                let y = self.expr(*b)?;
                let dst = self.mat_slot(k, r, c);
                let rt = Type::vec(k, c);
                for i in 0..r {
                    let xr = self.mat_row(x, k, c, i);
                    let yr = self.mat_row(y, k, c, i);
                    let v = self.binary(*op, &rt, xr, yr)?;
                    self.mat_store_row(dst, k, c, i, v);
                }
                dst
            }
            ExprKind::Convert(a) => {
                let from = self
                    .f
                    .expr(*a)
                    .ty
                    .scalar_kind()
                    .unwrap_or(ScalarKind::Float);
                let m = self.expr(*a)?;
                let dst = self.mat_slot(k, r, c);
                for i in 0..(r as i32 * c as i32) {
                    let v = self.load_scalar(from, m, i * from.size() as i32);
                    let v = self.convert_scalar(v, from, k);
                    self.store_scalar(k, v, dst, i * w);
                }
                dst
            }
            ExprKind::MatrixResize(a) => {
                let Some((_, sc)) = self.f.expr(*a).ty.matrix_dims() else {
                    return err("resize of a non-matrix");
                };
                let m = self.expr(*a)?;
                self.rearrange(m, k, r, c, |i, j| i * sc as i32 + j)
            }
            ExprKind::Math(ir::MathFn::Transpose, args) => {
                let m = self.expr(args[0])?;
                // The source is c × r.
                self.rearrange(m, k, r, c, |i, j| j * r as i32 + i)
            }
            ExprKind::Math(ir::MathFn::Mul, args) => {
                // Matrix × matrix: row i of the result is Σ_k A[i][k] · B[k].
                let Some((_, inner)) = self.f.expr(args[0]).ty.matrix_dims() else {
                    return err("matrix product of a non-matrix");
                };
                let a = self.expr(args[0])?;
                let b = self.expr(args[1])?;
                let dst = self.mat_slot(k, r, c);
                for i in 0..r {
                    let mut acc: Option<Value> = None;
                    for kk in 0..inner {
                        let s = self.load_scalar(k, a, (i as i32 * inner as i32 + kk as i32) * w);
                        let row = self.mat_row(b, k, c, kk);
                        let sv = self.build(k, &vec![s; c as usize]);
                        let rt = Type::vec(k, c);
                        let p = self.binary(ir::BinaryOp::Mul, &rt, sv, row)?;
                        acc = Some(match acc {
                            None => p,
                            Some(x) => self.binary(ir::BinaryOp::Add, &rt, x, p)?,
                        });
                    }
                    let row = acc.ok_or_else(|| JitError("empty matrix product".into()))?;
                    self.mat_store_row(dst, k, c, i, row);
                }
                dst
            }
            _ => return Ok(None),
        }))
    }

    /// `mul` with a vector result or a dot product.
    fn mul_vector(&mut self, args: &[ir::ExprId], rty: &Type) -> R<Value> {
        let ta = self.f.expr(args[0]).ty.clone();
        let tb = self.f.expr(args[1]).ty.clone();
        let a = self.expr(args[0])?;
        let b = self.expr(args[1])?;
        let k = rty.scalar_kind().unwrap_or(ScalarKind::Float);
        match (&ta, &tb) {
            (Type::Vector(..), Type::Vector(..)) => self.dot_any(a, b, &ta),
            (Type::Matrix(_, r, c), _) => {
                // M × v: r[i] = Σ_j M[i][j]·v[j], one dot product per row.
                let mut lanes = Vec::new();
                for i in 0..*r {
                    let row = self.mat_row(a, k, *c, i);
                    let rt = Type::vec(k, *c);
                    lanes.push(self.dot_any(row, b, &rt)?);
                }
                Ok(self.build(k, &lanes))
            }
            (_, Type::Matrix(_, r, c)) => {
                // v × M: Σ_i v[i]·M[i], accumulated row by row in order.
                let rt = Type::vec(k, *c);
                let mut acc: Option<Value> = None;
                for i in 0..*r {
                    let s = self.lane(a, &ta, i);
                    let row = self.mat_row(b, k, *c, i);
                    let sv = self.build(k, &vec![s; *c as usize]);
                    let p = self.binary(ir::BinaryOp::Mul, &rt, sv, row)?;
                    acc = Some(match acc {
                        None => p,
                        Some(x) => self.binary(ir::BinaryOp::Add, &rt, x, p)?,
                    });
                }
                acc.ok_or_else(|| JitError("empty vector-matrix product".into()))
            }
            _ => err("mul with unexpected shapes"),
        }
    }

    /// `dot` of any kind and width: products summed in lane order.
    fn dot_any(&mut self, x: Value, y: Value, t: &Type) -> R<Value> {
        let k = t.scalar_kind().unwrap_or(ScalarKind::Float);
        if !is_wide(t) {
            return Ok(if k == ScalarKind::Float {
                self.dot(x, y, t)
            } else {
                self.int_dot(x, y, t)
            });
        }
        let st = Type::Scalar(k);
        let mut acc: Option<Value> = None;
        for i in 0..t.components().unwrap_or(1) {
            let a = self.lane(x, t, i);
            let b = self.lane(y, t, i);
            let p = self.binary(ir::BinaryOp::Mul, &st, a, b)?;
            acc = Some(match acc {
                None => p,
                Some(s) => self.binary(ir::BinaryOp::Add, &st, s, p)?,
            });
        }
        acc.ok_or_else(|| JitError("empty dot product".into()))
    }

    fn min_max(&mut self, k: ScalarKind, x: Value, y: Value, max: bool, vector: bool) -> Value {
        match k {
            ScalarKind::Float | ScalarKind::Double => self.min_max_float(x, y, max, vector),
            _ if k.is_signed() && max => self.b.ins().smax(x, y),
            _ if k.is_signed() => self.b.ins().smin(x, y),
            _ if max => self.b.ins().umax(x, y),
            _ => self.b.ins().umin(x, y),
        }
    }
}
