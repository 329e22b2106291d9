//! Differential testing of the JIT against the IR interpreter on generated programs: random,
//! well-typed expressions and statements over scalars and vectors of float, int, uint and
//! bool, fed with the values where lowerings go wrong (NaN, ±∞, ±0, denormals, INT_MIN, −1,
//! huge shifts), each result written to a buffer. Both backends must agree bit for bit, but
//! for NaN payloads (undefined in D3D: a NaN equals any NaN, and float bits reach integers
//! only from inputs).
//! `DXR_DIFF_PROGRAMS=N` and `DXR_DIFF_SEED=S` for longer local runs.

use std::fmt::Write as _;

/// Input words: bit patterns of special floats and integers.
const INPUTS: &[u32] = &[
    0x0000_0000, // +0
    0x8000_0000, // -0, INT_MIN
    0x3F80_0000, // 1.0
    0xBF80_0000, // -1.0
    0x7F80_0000, // +inf
    0xFF80_0000, // -inf
    0x7FC0_0000, // NaN
    0x0000_0001, // smallest denormal, 1
    0x807F_FFFF, // negative denormal
    0x7F7F_FFFF, // FLT_MAX
    0xFFFF_FFFF, // -1, NaN
    0x4049_0FDB, // pi
    0x3F00_0000, // 0.5
    0x4B00_0001, // 2^23 + 1
    0x0000_0021, // 33 (shift counts)
    0x0000_0007, // 7
    0x7FFF_FFFF, // INT_MAX
    0x4F80_0000, // 2^32 as float
    0xC2F6_E979, // -123.456
    0x3E99_999A, // 0.3
];

#[derive(Clone, Copy, PartialEq)]
enum K {
    F,
    I,
    U,
    B,
    /// `double`
    D,
    /// `int64_t`
    L,
}

impl K {
    fn name(self, n: u8) -> String {
        let s = match self {
            K::F => "float",
            K::I => "int",
            K::U => "uint",
            K::B => "bool",
            K::D => "double",
            K::L => "int64_t",
        };
        if n == 1 {
            s.into()
        } else {
            format!("{s}{n}")
        }
    }
}

struct Gen {
    r: hlsl_tests::Rng,
    locals: Vec<(String, K, u8)>,
    /// Matrix locals: name, rows, columns.
    mats: Vec<(String, u8, u8)>,
}

impl Gen {
    fn leaf(&mut self, k: K, n: u8) -> String {
        // A local of the type, sometimes.
        let matching: Vec<String> = self
            .locals
            .iter()
            .filter(|(_, lk, ln)| *lk == k && *ln == n)
            .map(|(name, _, _)| name.clone())
            .collect();
        if !matching.is_empty() && self.r.below(3) == 0 {
            return self.r.pick(&matching).clone();
        }
        if n > 1 {
            let parts: Vec<String> = (0..n).map(|_| self.leaf(k, 1)).collect();
            return format!("{}({})", k.name(n), parts.join(", "));
        }
        let i = self.r.below(INPUTS.len());
        match (k, self.r.below(5)) {
            (K::F, 0) => self
                .r
                .pick(&["0.25", "-3.5", "1e30", "0.0", "-0.0", "7.0"])
                .to_string(),
            (K::I, 0) => self
                .r
                .pick(&["-1", "3", "31", "-2147483647", "100"])
                .to_string(),
            (K::U, 0) => self.r.pick(&["1u", "32u", "0xFFFFFFFFu", "5u"]).to_string(),
            (K::B, 0) => self.r.pick(&["true", "false"]).to_string(),
            (K::D, 0) => self.r.pick(&["0.1", "-2.5", "1e300", "0.0"]).to_string(),
            (K::L, 0) => self
                .r
                .pick(&["-1", "5000000000", "-9000000000000000000", "3"])
                .to_string(),
            (K::D, _) => {
                let j = self.r.below(INPUTS.len());
                format!("asdouble(In[{i}], In[{j}])")
            }
            (K::L, _) => {
                let j = self.r.below(INPUTS.len());
                format!("((int64_t)asint(In[{i}]) * 4294967296 + In[{j}])")
            }
            (K::F, _) => format!("asfloat(In[{i}])"),
            (K::I, _) => format!("asint(In[{i}])"),
            (K::U, _) => format!("In[{i}]"),
            (K::B, _) => format!("(In[{i}] > {}u)", self.r.below(8)),
        }
    }

    /// A `floatRxC` matrix expression.
    fn mexpr(&mut self, r: u8, c: u8, depth: u32) -> String {
        let t = format!("float{r}x{c}");
        let locals: Vec<String> = self
            .mats
            .iter()
            .filter(|(_, mr, mc)| *mr == r && *mc == c)
            .map(|(n, _, _)| n.clone())
            .collect();
        if !locals.is_empty() && self.r.below(3) == 0 {
            return self.r.pick(&locals).clone();
        }
        let d = depth.saturating_sub(1);
        match if depth == 0 { 0 } else { self.r.below(6) } {
            1 => format!("transpose({})", self.mexpr(c, r, d)),
            2 => format!("({} + {})", self.mexpr(r, c, d), self.mexpr(r, c, d)),
            3 => format!("({} * {})", self.mexpr(r, c, d), self.expr(K::F, 1, d)),
            4 => {
                let k = 2 + self.r.below(3) as u8;
                format!("mul({}, {})", self.mexpr(r, k, d), self.mexpr(k, c, d))
            }
            5 if r < 4 && c < 4 => format!("(({t}){})", self.mexpr(4, 4, d)),
            _ => {
                let parts: Vec<String> = (0..r * c).map(|_| self.leaf(K::F, 1)).collect();
                format!("{t}({})", parts.join(", "))
            }
        }
    }

    /// An integer binary operator; a divisor reads an input, so it is never the constant 0
    /// (E0254).
    fn int_binary(&mut self, k: K, n: u8, d: u32) -> String {
        let op = *self
            .r
            .pick(&["+", "-", "*", "/", "%", "<<", ">>", "&", "|", "^"]);
        let rhs = if op == "/" || op == "%" {
            format!("({} + {})", self.expr(k, n, d), self.input(k, n))
        } else {
            self.expr(k, n, d)
        };
        format!("({} {op} {rhs})", self.expr(k, n, d))
    }

    /// An input word of the type (never a constant, never a computed value).
    fn input(&mut self, k: K, n: u8) -> String {
        let parts: Vec<String> = (0..n)
            .map(|_| {
                let i = self.r.below(INPUTS.len());
                match k {
                    K::I => format!("asint(In[{i}])"),
                    K::F => format!("asfloat(In[{i}])"),
                    K::D => format!("asdouble(In[{i}], In[{}])", (i + 1) % INPUTS.len()),
                    K::L => format!("(int64_t)asint(In[{i}])"),
                    _ => format!("In[{i}]"),
                }
            })
            .collect();
        if n == 1 {
            parts[0].clone()
        } else {
            format!("{}({})", k.name(n), parts.join(", "))
        }
    }

    fn expr(&mut self, k: K, n: u8, depth: u32) -> String {
        if depth == 0 || self.r.below(4) == 0 {
            return self.leaf(k, n);
        }
        let d = depth - 1;
        let t = k.name(n);
        match k {
            K::F => match self.r.below(17) {
                0 => format!("(-({}))", self.expr(k, n, d)),
                1..=3 => {
                    let op = self.r.pick(&["+", "-", "*", "/", "%"]);
                    format!("({} {op} {})", self.expr(k, n, d), self.expr(k, n, d))
                }
                4 => {
                    let f = self.r.pick(&[
                        "abs", "floor", "ceil", "trunc", "round", "frac", "sqrt", "rsqrt", "rcp",
                        "sin", "cos", "exp", "exp2", "log", "log2", "saturate", "tan", "atan",
                        "sinh", "tanh", "degrees", "radians",
                    ]);
                    format!("{f}({})", self.expr(k, n, d))
                }
                5 => {
                    let f = self.r.pick(&["min", "max", "pow", "fmod", "step", "atan2"]);
                    format!("{f}({}, {})", self.expr(k, n, d), self.expr(k, n, d))
                }
                6 => {
                    let f = self.r.pick(&["lerp", "mad", "clamp", "smoothstep"]);
                    format!(
                        "{f}({}, {}, {})",
                        self.expr(k, n, d),
                        self.expr(k, n, d),
                        self.expr(k, n, d)
                    )
                }
                7 => {
                    let c = self.expr(K::B, 1, d);
                    format!("({c} ? {} : {})", self.expr(k, n, d), self.expr(k, n, d))
                }
                8 => {
                    let from = *self.r.pick(&[K::I, K::U, K::B, K::D, K::L]);
                    format!("(({t}){})", self.expr(from, n, d))
                }
                9 if n == 1 => {
                    let m = 2 + self.r.below(3) as u8;
                    let f = self.r.pick(&["dot", "distance"]);
                    format!("{f}({}, {})", self.expr(k, m, d), self.expr(k, m, d))
                }
                9 => format!("normalize({})", self.expr(k, n, d)),
                10 if n == 3 => format!("cross({}, {})", self.expr(k, 3, d), self.expr(k, 3, d)),
                10 if n == 1 => format!("length({})", self.expr(k, 3, d)),
                11 if n > 1 => {
                    // A swizzle of a wider vector.
                    let m = n.max(2) + self.r.below((5 - n.max(2)) as usize) as u8;
                    let pat: String = (0..n)
                        .map(|_| ['x', 'y', 'z', 'w'][self.r.below(m as usize)])
                        .collect();
                    format!("({}).{pat}", self.expr(k, m, d))
                }
                12 => format!("asfloat({})", self.expr(K::U, n, d)),
                13 => format!("f16tof32({})", self.expr(K::U, n, d)),
                // Matrices: products with vectors, rows and elements at run-time indices (out of
                // range reads 0), determinants.
                14 if n > 1 => {
                    let m = 2 + self.r.below(3) as u8;
                    if self.r.below(2) == 0 {
                        format!("mul({}, {})", self.mexpr(n, m, d), self.expr(k, m, d))
                    } else {
                        format!("mul({}, {})", self.expr(k, m, d), self.mexpr(m, n, d))
                    }
                }
                14 => {
                    let m = 2 + self.r.below(3) as u8;
                    format!("determinant({})", self.mexpr(m, m, d))
                }
                15 if n > 1 => {
                    // A row: n columns.
                    let r = 2 + self.r.below(3) as u8;
                    let i = self.expr(K::U, 1, 1);
                    format!("({})[({i}) & 3u]", self.mexpr(r, n, d))
                }
                15 | 16 if n == 1 => {
                    let (r, c) = (2 + self.r.below(3) as u8, 2 + self.r.below(3) as u8);
                    let (i, j) = (self.expr(K::U, 1, 1), self.expr(K::U, 1, 1));
                    format!("({})[({i}) % 5u][({j}) & 3u]", self.mexpr(r, c, d))
                }
                _ => self.leaf(k, n),
            },
            K::I | K::U => match self.r.below(12) {
                0 => format!("(-({}))", self.expr(k, n, d)),
                1 => format!("(~{})", self.expr(k, n, d)),
                2..=4 => self.int_binary(k, n, d),
                5 => {
                    let f = self.r.pick(&["min", "max"]);
                    format!("{f}({}, {})", self.expr(k, n, d), self.expr(k, n, d))
                }
                6 => {
                    let f = if k == K::I {
                        *self.r.pick(&["abs", "sign", "firstbithigh"])
                    } else {
                        *self
                            .r
                            .pick(&["countbits", "reversebits", "firstbithigh", "firstbitlow"])
                    };
                    if f == "sign" || f == "firstbithigh" && k == K::I {
                        format!("(({t}){f}({}))", self.expr(k, n, d))
                    } else {
                        format!("{f}({})", self.expr(k, n, d))
                    }
                }
                7 => {
                    let c = self.expr(K::B, 1, d);
                    format!("({c} ? {} : {})", self.expr(k, n, d), self.expr(k, n, d))
                }
                8 => {
                    // Float → int saturates, NaN → 0.
                    let from = *self.r.pick(&[K::F, K::I, K::U, K::B, K::D, K::L]);
                    format!("(({t}){})", self.expr(from, n, d))
                }
                // Bits of floats only from inputs: a computed NaN's payload and sign are
                // undefined (D3D), so they must not reach an integer.
                9 if k == K::U => format!("asuint({})", self.input(K::F, n)),
                9 => format!("asint({})", self.input(K::F, n)),
                10 if k == K::U => format!("f32tof16({})", self.input(K::F, n)),
                10 => format!("clamp({}, -5, 5)", self.expr(k, n, d)),
                11 if n == 1 => {
                    let m = 2 + self.r.below(3) as u8;
                    format!("dot({}, {})", self.expr(k, m, d), self.expr(k, m, d))
                }
                _ => self.leaf(k, n),
            },
            K::D => match self.r.below(7) {
                0 => format!("(-({}))", self.expr(k, n, d)),
                1 | 2 => {
                    let op = self.r.pick(&["+", "-", "*", "/"]);
                    format!("({} {op} {})", self.expr(k, n, d), self.expr(k, n, d))
                }
                3 => {
                    let f = self.r.pick(&["min", "max"]);
                    format!("{f}({}, {})", self.expr(k, n, d), self.expr(k, n, d))
                }
                4 => {
                    let f = self.r.pick(&["mad", "fma", "clamp"]);
                    format!(
                        "{f}({}, {}, {})",
                        self.expr(k, n, d),
                        self.expr(k, n, d),
                        self.expr(k, n, d)
                    )
                }
                5 => {
                    let from = *self.r.pick(&[K::F, K::I, K::U, K::L]);
                    format!("(({t}){})", self.expr(from, n, d))
                }
                6 => format!("abs({})", self.expr(k, n, d)),
                _ => self.leaf(k, n),
            },
            K::L => match self.r.below(7) {
                0 => format!("(-({}))", self.expr(k, n, d)),
                1..=3 => self.int_binary(k, n, d),
                4 => {
                    let f = self.r.pick(&["min", "max", "abs"]);
                    if *f == "abs" {
                        format!("abs({})", self.expr(k, n, d))
                    } else {
                        format!("{f}({}, {})", self.expr(k, n, d), self.expr(k, n, d))
                    }
                }
                5 => {
                    let from = *self.r.pick(&[K::F, K::I, K::U, K::D]);
                    format!("(({t}){})", self.expr(from, n, d))
                }
                6 => {
                    let c = self.expr(K::B, 1, d);
                    format!("({c} ? {} : {})", self.expr(k, n, d), self.expr(k, n, d))
                }
                _ => self.leaf(k, n),
            },
            K::B => match self.r.below(7) {
                0 => format!("(!{})", self.expr(k, n, d)),
                1 | 2 => {
                    let from = *self.r.pick(&[K::F, K::I, K::U, K::D, K::L]);
                    let op = self.r.pick(&["<", "<=", ">", ">=", "==", "!="]);
                    format!("({} {op} {})", self.expr(from, n, d), self.expr(from, n, d))
                }
                3 if n == 1 => {
                    let op = self.r.pick(&["&&", "||"]);
                    format!("({} {op} {})", self.expr(k, n, d), self.expr(k, n, d))
                }
                4 => {
                    let f = self.r.pick(&["isnan", "isinf", "isfinite"]);
                    format!("{f}({})", self.expr(K::F, n, d))
                }
                5 if n == 1 => {
                    let f = self.r.pick(&["any", "all"]);
                    let m = 1 + self.r.below(4) as u8;
                    let from = *self.r.pick(&[K::F, K::I, K::B]);
                    format!("{f}({})", self.expr(from, m, d))
                }
                6 => format!("(({t}){})", self.expr(K::F, n, d)),
                _ => self.leaf(k, n),
            },
        }
    }

    /// A program: locals, statements (assignments, compound assignments, swizzle writes,
    /// dynamic indexing of a local array, a loop, an if), then every local written out.
    fn program(&mut self) -> (String, usize) {
        let mut body = String::new();
        self.locals.clear();
        self.mats.clear();
        for i in 0..2 {
            let (r, c) = (2 + self.r.below(3) as u8, 2 + self.r.below(3) as u8);
            let e = self.mexpr(r, c, 2);
            let _ = writeln!(body, "    float{r}x{c} m{i} = {e};");
            self.mats.push((format!("m{i}"), r, c));
        }
        // A `static` global, initialised from an input (static_init), read and written.
        let g = self.input(K::F, 4);
        let statics = format!(
            "static float4 G = {g} * 2;
"
        );
        self.locals.push(("G".into(), K::F, 4));
        let kinds = [K::F, K::F, K::I, K::U, K::B, K::D, K::L];
        for i in 0..6 {
            let k = *self.r.pick(&kinds);
            let n = 1 + self.r.below(4) as u8;
            let e = self.expr(k, n, 4);
            let name = format!("v{i}");
            let _ = writeln!(body, "    {} {name} = {e};", k.name(n));
            self.locals.push((name, k, n));
        }
        // Calls: out/inout parameters, a struct through a parameter and a return, struct
        // array elements at run-time indices (out of range: reads 0, writes dropped).
        let (saved, saved_mats) = (self.locals.clone(), std::mem::take(&mut self.mats));
        self.locals = vec![("p0".into(), K::F, 4), ("p2".into(), K::I, 1)];
        let (h1, h2, h3) = (
            self.expr(K::F, 1, 3),
            self.expr(K::F, 4, 3),
            self.expr(K::F, 4, 3),
        );
        self.locals = vec![
            ("f".into(), K::F, 1),
            ("s.a".into(), K::F, 1),
            ("s.b".into(), K::I, 3),
            ("s.c".into(), K::F, 2),
        ];
        let (s1, s2, s3) = (
            self.expr(K::F, 1, 3),
            self.expr(K::I, 3, 2),
            self.expr(K::F, 2, 3),
        );
        self.locals = saved;
        self.mats = saved_mats;
        let helpers = format!(
            "struct S {{ float a; int3 b; float2 c; bool d; }};\n\
             float4 h0(inout float4 p0, out float p1, int p2) {{\n    p1 = {h1};\n    \
             p0 = {h2};\n    return {h3};\n}}\n\
             S h1(S s, float f) {{\n    s.a = {s1};\n    s.b += {s2};\n    s.c = {s3};\n    \
             s.d = !s.d;\n    return s;\n}}\n\n"
        );
        let (e1, e2) = (self.expr(K::F, 4, 3), self.expr(K::I, 1, 2));
        let _ = writeln!(
            body,
            "    float4 hx = {e1};\n    float hy;\n    float4 hr = h0(hx, hy, {e2});"
        );
        let (a, b, c, dd, f) = (
            self.expr(K::F, 1, 2),
            self.expr(K::I, 3, 2),
            self.expr(K::F, 2, 2),
            self.expr(K::B, 1, 2),
            self.expr(K::F, 1, 2),
        );
        let _ = writeln!(
            body,
            "    S st = (S)0;\n    st.a = {a};\n    st.b = {b};\n    st.c = {c};\n    st.d = {dd};\n    \
             S st2 = h1(st, {f});\n    S sa[3] = {{ st, st2, st }};"
        );
        let (i, j) = (self.expr(K::U, 1, 2), self.expr(K::U, 1, 2));
        let _ = writeln!(
            body,
            "    sa[({i}) % 4u] = st2;\n    S pick = sa[({j}) & 3u];"
        );
        for (n, k, c) in [
            ("hx", K::F, 4),
            ("hy", K::F, 1),
            ("hr", K::F, 4),
            ("st2.a", K::F, 1),
            ("st2.b", K::I, 3),
            ("st2.c", K::F, 2),
            ("st2.d", K::B, 1),
            ("pick.a", K::F, 1),
            ("pick.b", K::I, 3),
            ("pick.c", K::F, 2),
            ("pick.d", K::B, 1),
        ] {
            self.locals.push((n.to_string(), k, c));
        }
        let _ = writeln!(
            body,
            "    float arr[4] = {{ {}, {}, {}, {} }};",
            self.expr(K::F, 1, 2),
            self.expr(K::F, 1, 2),
            self.expr(K::F, 1, 2),
            self.expr(K::F, 1, 2)
        );
        for _ in 0..6 {
            let (name, k, n) = self.r.pick(&self.locals.clone()).clone();
            match self.r.below(8) {
                0 if k != K::B => {
                    let op = if k == K::F || k == K::D {
                        *self.r.pick(&["+=", "-=", "*=", "/="])
                    } else {
                        *self
                            .r
                            .pick(&["+=", "-=", "*=", "&=", "|=", "^=", "<<=", ">>=", "%="])
                    };
                    let e = if op == "%=" {
                        format!("({} + {})", self.expr(k, n, 3), self.input(k, n))
                    } else {
                        self.expr(k, n, 3)
                    };
                    let _ = writeln!(body, "    {name} {op} {e};");
                }
                1 if n > 1 => {
                    let c = ['x', 'y', 'z', 'w'][self.r.below(n as usize)];
                    let e = self.expr(k, 1, 3);
                    let _ = writeln!(body, "    {name}.{c} = {e};");
                }
                5 => {
                    let (m, r, c) = self.r.pick(&self.mats.clone()).clone();
                    let (i, j) = (self.expr(K::U, 1, 1), self.expr(K::U, 1, 1));
                    let e = self.expr(K::F, 1, 2);
                    let _ = writeln!(body, "    {m}[({i}) % {}u][({j}) & 3u] = {e};", r + 1);
                    let e = self.expr(K::F, c, 2);
                    let _ = writeln!(body, "    {m}[({i}) & 3u] = {e};");
                }
                2 => {
                    // Dynamic indices, in range or not (out of range: reads 0, writes dropped).
                    let ix = self.expr(K::U, 1, 2);
                    let e = self.expr(K::F, 1, 2);
                    let _ = writeln!(body, "    arr[({ix}) % 6u] = {e};");
                    let ix = self.expr(K::U, 1, 2);
                    let _ = writeln!(body, "    arr[0] += arr[({ix}) & 7u];");
                }
                3 => {
                    let c = self.expr(K::B, 1, 3);
                    let e1 = self.expr(k, n, 3);
                    let e2 = self.expr(k, n, 3);
                    let _ = writeln!(
                        body,
                        "    if ({c}) {{ {name} = {e1}; }} else {{ {name} = {e2}; }}"
                    );
                }
                6 => {
                    // A switch with a fall-through case and a default.
                    let sel = self.expr(K::U, 1, 2);
                    let (e1, e2, e3, e4) = (
                        self.expr(k, n, 2),
                        self.expr(k, n, 2),
                        self.expr(k, n, 2),
                        self.expr(k, n, 2),
                    );
                    let _ = writeln!(
                        body,
                        "    switch (({sel}) % 5u) {{ case 0: {name} = {e1}; case 1: {name} = {e2}; break; \
                         case 3: {name} = {e3}; break; default: {name} = {e4}; break; }}"
                    );
                }
                7 => {
                    // do-while with continue and break.
                    let c = self.expr(K::B, 1, 2);
                    let e = self.expr(k, n, 2);
                    let _ = writeln!(
                        body,
                        "    {{ uint it = 0; do {{ it++; if (it == 2u) continue; if ({c} && it > 3u) break; \
                         {name} = {e}; }} while (it < 5u); }}"
                    );
                }
                4 => {
                    let count = 1 + self.r.below(5);
                    let e = self.expr(k, n, 2);
                    let _ = writeln!(
                        body,
                        "    for (uint it = 0; it < {count}u; it++) {{ if (arr[it & 3u] > 100.0) break; {name} = {e}; }}"
                    );
                }
                _ => {
                    let e = self.expr(k, n, 4);
                    let _ = writeln!(body, "    {name} = {e};");
                }
            }
        }
        // Every component as bits.
        let mut w = 0;
        let mut out = String::new();
        for (name, k, n) in self.locals.clone() {
            for c in 0..n {
                let comp = if n == 1 {
                    name.clone()
                } else {
                    format!("{name}.{}", ['x', 'y', 'z', 'w'][c as usize])
                };
                let _ = match k {
                    K::D => writeln!(out, "    OutD[{w}] = {comp};"),
                    K::L => writeln!(out, "    OutL[{w}] = (uint64_t){comp};"),
                    K::F => writeln!(out, "    OutF[{w}] = {comp};"),
                    K::I | K::B => writeln!(out, "    Out[{w}] = (uint){comp};"),
                    K::U => writeln!(out, "    Out[{w}] = {comp};"),
                };
                w += 1;
            }
        }
        for i in 0..4 {
            let _ = writeln!(out, "    OutF[{w}] = arr[{i}];");
            w += 1;
        }
        for (m, r, c) in self.mats.clone() {
            for i in 0..r {
                for j in 0..c {
                    let _ = writeln!(out, "    OutF[{w}] = {m}[{i}][{j}];");
                    w += 1;
                }
            }
        }
        let data: Vec<String> = INPUTS.iter().map(|x| x.to_string()).collect();
        let src = format!(
            "/*@run\n[buffers.In]\ndata = [{}]\n[buffers.Out]\ncount = {w}\n\
             [buffers.OutF]\ncount = {w}\n[buffers.OutD]\ncount = {w}\n\
             [buffers.OutL]\ncount = {w}\n*/\n\
             RWStructuredBuffer<uint> In;\nRWStructuredBuffer<uint> Out;\n\
             RWStructuredBuffer<float> OutF;\nRWStructuredBuffer<double> OutD;\n\
             RWStructuredBuffer<uint64_t> OutL;\n{statics}\n{helpers}\
             [numthreads(1, 1, 1)]\nvoid main() {{\n{body}{out}}}\n",
            data.join(", ")
        );
        (src, w)
    }
}

#[test]
fn generated_programs_agree_with_the_interpreter() {
    let programs: usize = hlsl_tests::env_number("DXR_DIFF_PROGRAMS", 150);
    let seed: u64 = hlsl_tests::env_number("DXR_DIFF_SEED", 0x00D1_FFE2_E471_A100);
    let dir = std::env::temp_dir().join(format!("dxr-differential-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let mut g = Gen {
        r: hlsl_tests::Rng(seed | 1),
        locals: Vec::new(),
        mats: Vec::new(),
    };
    let (mut ran, mut rejected, mut values) = (0, Vec::new(), 0);
    let mut failures = Vec::new();
    for p in 0..programs {
        let (src, words) = g.program();
        let path = dir.join(format!("program-{p}.hlsl"));
        std::fs::write(&path, &src).expect("writable temporary file");
        let run = dxr_driver::load(&path).expect("a generated run file loads");
        let opts = dxr_driver::RenderOptions {
            dispatch: Some([1, 1, 1]),
            threads: Some(1),
            ..Default::default()
        };
        let jit = dxr_driver::render(&run, &opts);
        if let Err(dxr_driver::RunError::Compile(msg)) = &jit {
            rejected.push(format!("program {p}:\n{msg}"));
            continue;
        }
        ran += 1;
        values += words;
        let interp = dxr_driver::render(
            &run,
            &dxr_driver::RenderOptions {
                backend: dxr_driver::Backend::Interpreter,
                ..opts
            },
        );
        let problems = hlsl_tests::compare_runs(&jit, &interp);
        if !problems.is_empty() {
            failures.push(format!(
                "{}: {}\n{src}",
                path.display(),
                problems.join("; ")
            ));
        } else {
            let _ = std::fs::remove_file(&path);
        }
    }
    println!(
        "differential: {programs} generated programs, {ran} ran both ways ({values} values), \
         {} rejected by the compiler, {} disagreed",
        rejected.len(),
        failures.len()
    );
    // The generator writes well-typed HLSL: a rejection is a generator or compiler bug.
    assert!(
        rejected.is_empty(),
        "the compiler rejected generated programs:\n{}",
        rejected.join("\n")
    );
    assert!(
        failures.is_empty(),
        "the JIT and the interpreter disagree:\n{}",
        failures.join("\n")
    );
}
