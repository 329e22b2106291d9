//! Calls into the runtime: host functions, their status check, the loop watchdog, float math.

use super::*;

impl Gen<'_, '_> {
    /// Counts one loop iteration against this call's budget; at zero the runtime stops the
    /// thread, naming the loop at `site`. A register decrement and a branch: a memory counter
    /// made tight loops three times slower.
    pub(super) fn loop_tick(&mut self, site: ir::Span) -> R<()> {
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

    /// Stores the register budget back into the thread's counter, before a call that may run
    /// other code with it or a return.
    pub(super) fn store_budget(&mut self) {
        let n = self.b.use_var(self.budget);
        let bp = self
            .b
            .ins()
            .load(PTR, flags(), self.ctx, ctx_offsets::LOOP_BUDGET);
        self.b.ins().store(flags(), n, bp, 0);
    }

    /// Reloads the register budget after such a call.
    pub(super) fn load_budget(&mut self) {
        let bp = self
            .b
            .ins()
            .load(PTR, flags(), self.ctx, ctx_offsets::LOOP_BUDGET);
        let n = self.b.ins().load(types::I64, flags(), bp, 0);
        self.b.def_var(self.budget, n);
    }

    pub(super) fn host_call(&mut self, h: HostFn, args: &[Value]) -> R<()> {
        let table = self.b.ins().load(PTR, flags(), self.ctx, ctx_offsets::HOST);
        let fptr = self.b.ins().load(PTR, flags(), table, host_fn_offset(h));
        let sig = self.host_sigs[&h];
        let mut all = vec![self.ctx];
        all.extend_from_slice(args);
        // TraceRay, CallShader, ReportHit and hit objects (TraceRay, Invoke) run other
        // shaders of this thread.
        let runs_shaders = matches!(
            h,
            HostFn::TraceRay | HostFn::CallShader | HostFn::ReportHit | HostFn::HitObject
        );
        if runs_shaders {
            self.store_budget();
        }
        let call = self.b.ins().call_indirect(sig, fptr, &all);
        if runs_shaders {
            self.load_budget();
        }
        let status = self.b.inst_results(call)[0];
        self.check_status(status);
        Ok(())
    }

    /// Leaves the function with `status` when it is not 0.
    pub(super) fn check_status(&mut self, status: Value) {
        let cont = self.b.create_block();
        self.b
            .ins()
            .brif(status, self.fault, &[BlockArg::Value(status)], cont, &[]);
        self.b.switch_to_block(cont);
    }

    /// A pure float host function (transcendentals), lane by lane.
    pub(super) fn host_math(&mut self, op: dxr_abi::MathOp, x: Value, y: Option<Value>) -> Value {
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
}
