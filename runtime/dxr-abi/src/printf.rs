//! `printf` format strings, C's conversions plus Vulkan's `%vN…` vectors. The compiler parses a
//! format to check the arguments against it; the runtime parses it again to print. Every
//! argument lane reaches the runtime as one 64-bit word: `i64` for `%d %i`, `u64` for
//! `%u %x %X %o %c`, `f64` bits for `%f %F %e %E %g %G %a %A`.

/// What a conversion prints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Conv {
    /// `%d`, `%i`
    Signed,
    /// `%u`
    Unsigned,
    /// `%o`
    Octal,
    /// `%x`
    HexLower,
    /// `%X`
    HexUpper,
    /// `%c` (the low byte)
    Char,
    /// `%f %F %e %E %g %G %a %A`, with the letter.
    Float(char),
}

impl Conv {
    /// Whether the argument is an integer (`true`) or a float.
    pub fn integer(self) -> bool {
        !matches!(self, Conv::Float(_))
    }
}

/// One conversion: `%[flags][width][.precision][length]conversion`, or `%vN…` for a vector of
/// `lanes` components printed as `x, y, z`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Spec {
    /// Any of `-+ 0#`.
    pub flags: String,
    /// Minimum width.
    pub width: Option<usize>,
    /// Precision.
    pub precision: Option<usize>,
    /// The conversion.
    pub conv: Conv,
    /// 1, or the `N` of `%vN…`.
    pub lanes: usize,
}

/// A piece of a parsed format.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Piece {
    /// Literal text (`%%` already folded).
    Text(String),
    /// An argument.
    Arg(Spec),
}

/// Parses a format string; the error names what is wrong with the conversion at its byte offset.
pub fn parse(fmt: &str) -> Result<Vec<Piece>, String> {
    let mut out = Vec::new();
    let mut text = String::new();
    let b = fmt.as_bytes();
    let mut i = 0;
    while i < b.len() {
        let c = fmt[i..].chars().next().unwrap_or('\0');
        if c != '%' {
            text.push(c);
            i += c.len_utf8();
            continue;
        }
        let start = i;
        i += 1;
        if b.get(i) == Some(&b'%') {
            text.push('%');
            i += 1;
            continue;
        }
        let mut flags = String::new();
        while let Some(&f) = b.get(i).filter(|f| b"-+ 0#".contains(f)) {
            flags.push(f as char);
            i += 1;
        }
        let number = |i: &mut usize| -> Option<usize> {
            let s = *i;
            while b.get(*i).is_some_and(u8::is_ascii_digit) {
                *i += 1;
            }
            fmt[s..*i].parse().ok()
        };
        let width = number(&mut i);
        let precision = if b.get(i) == Some(&b'.') {
            i += 1;
            Some(number(&mut i).unwrap_or(0))
        } else {
            None
        };
        let mut lanes = 1;
        if b.get(i) == Some(&b'v') {
            match b.get(i + 1) {
                Some(n @ b'2'..=b'4') => {
                    lanes = (n - b'0') as usize;
                    i += 2;
                }
                _ => {
                    return Err(format!(
                        "`{}` at byte {start}: a vector conversion is `%v2…`, `%v3…` or `%v4…`",
                        &fmt[start..(i + 2).min(fmt.len())]
                    ))
                }
            }
        }
        // Length modifiers change nothing: every lane arrives as 64 bits.
        while b.get(i).is_some_and(|c| b"hlLqjzt".contains(c)) {
            i += 1;
        }
        let conv = match b.get(i) {
            Some(b'd' | b'i') => Conv::Signed,
            Some(b'u') => Conv::Unsigned,
            Some(b'o') => Conv::Octal,
            Some(b'x') => Conv::HexLower,
            Some(b'X') => Conv::HexUpper,
            Some(b'c') => Conv::Char,
            Some(&c @ (b'f' | b'F' | b'e' | b'E' | b'g' | b'G' | b'a' | b'A')) => {
                Conv::Float(c as char)
            }
            Some(b's') => {
                return Err(format!(
                    "`%s` at byte {start}: shaders have no strings to print"
                ))
            }
            other => {
                let end = (i + other.map_or(0, |_| 1)).min(fmt.len());
                return Err(format!(
                    "`{}` at byte {start} is not a conversion (use %d %i %u %x %X %o %c %f %e %g %a, or %%)",
                    &fmt[start..end]
                ));
            }
        };
        i += 1;
        if !text.is_empty() {
            out.push(Piece::Text(std::mem::take(&mut text)));
        }
        out.push(Piece::Arg(Spec {
            flags,
            width,
            precision,
            conv,
            lanes,
        }));
    }
    if !text.is_empty() {
        out.push(Piece::Text(text));
    }
    Ok(out)
}

/// How many 64-bit argument words `pieces` take.
pub fn arg_words(pieces: &[Piece]) -> usize {
    pieces
        .iter()
        .map(|p| match p {
            Piece::Arg(s) => s.lanes,
            Piece::Text(_) => 0,
        })
        .sum()
}

/// Formats `args` (one word a lane, see the module header); missing words print as 0.
pub fn format(pieces: &[Piece], args: &[u64]) -> String {
    let mut out = String::new();
    let mut next = args.iter().copied();
    for p in pieces {
        match p {
            Piece::Text(t) => out.push_str(t),
            Piece::Arg(s) => {
                for lane in 0..s.lanes {
                    if lane > 0 {
                        out.push_str(", ");
                    }
                    out.push_str(&one(s, next.next().unwrap_or(0)));
                }
            }
        }
    }
    out
}

fn one(s: &Spec, word: u64) -> String {
    let has = |f: char| s.flags.contains(f);
    let (sign, body, zero_pad) = match s.conv {
        Conv::Signed => {
            let v = word as i64;
            let digits = min_digits(v.unsigned_abs().to_string(), s.precision);
            (
                sign_of(v < 0, has('+'), has(' ')),
                digits,
                s.precision.is_none(),
            )
        }
        Conv::Unsigned => (
            "",
            min_digits(word.to_string(), s.precision),
            s.precision.is_none(),
        ),
        Conv::Octal => {
            let mut d = min_digits(format!("{word:o}"), s.precision);
            if has('#') && !d.starts_with('0') {
                d.insert(0, '0');
            }
            ("", d, s.precision.is_none())
        }
        Conv::HexLower | Conv::HexUpper => {
            let d = min_digits(format!("{word:x}"), s.precision);
            let d = if has('#') && word != 0 {
                format!("0x{d}")
            } else {
                d
            };
            let d = if s.conv == Conv::HexUpper {
                d.to_uppercase()
            } else {
                d
            };
            ("", d, s.precision.is_none())
        }
        Conv::Char => ("", ((word & 0xFF) as u8 as char).to_string(), false),
        Conv::Float(c) => {
            let v = f64::from_bits(word);
            let upper = c.is_ascii_uppercase();
            let body = if v.is_nan() {
                "nan".to_string()
            } else if v.is_infinite() {
                "inf".to_string()
            } else {
                let a = v.abs();
                let p = s.precision.unwrap_or(6);
                match c.to_ascii_lowercase() {
                    'f' => format!("{a:.p$}"),
                    'e' => exp(a, p),
                    'a' => hex_float(a, s.precision),
                    _ => general(a, s.precision, has('#')),
                }
            };
            let body = if upper { body.to_uppercase() } else { body };
            let sign = sign_of(v.is_sign_negative() && !v.is_nan(), has('+'), has(' '));
            (sign, body, v.is_finite())
        }
    };
    let len = sign.chars().count() + body.chars().count();
    let width = s.width.unwrap_or(0);
    if len >= width {
        return format!("{sign}{body}");
    }
    let pad = width - len;
    if has('-') {
        format!("{sign}{body}{}", " ".repeat(pad))
    } else if has('0') && zero_pad {
        // Zeros go after the sign and any 0x prefix.
        let (prefix, rest) = match body.get(..2) {
            Some("0x" | "0X") => body.split_at(2),
            _ => ("", body.as_str()),
        };
        format!("{sign}{prefix}{}{rest}", "0".repeat(pad))
    } else {
        format!("{}{sign}{body}", " ".repeat(pad))
    }
}

fn sign_of(negative: bool, plus: bool, space: bool) -> &'static str {
    if negative {
        "-"
    } else if plus {
        "+"
    } else if space {
        " "
    } else {
        ""
    }
}

/// C's precision for integers: at least `p` digits (`%.0d` of 0 prints nothing).
fn min_digits(d: String, p: Option<usize>) -> String {
    match p {
        Some(0) if d == "0" => String::new(),
        Some(p) if d.len() < p => format!("{}{d}", "0".repeat(p - d.len())),
        _ => d,
    }
}

/// `%e`: one digit, `p` decimals, an exponent of at least two digits with its sign.
fn exp(a: f64, p: usize) -> String {
    let s = format!("{a:.p$e}");
    let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
    let e: i32 = e.parse().unwrap_or(0);
    format!("{m}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
}

/// `%g`: `%e` or `%f` by the exponent, trailing zeros removed unless `#`.
fn general(a: f64, p: Option<usize>, keep_zeros: bool) -> String {
    let p = p.unwrap_or(6).max(1);
    let x = if a == 0.0 {
        0
    } else {
        let e = exp(a, p - 1);
        e.split_once('e')
            .and_then(|(_, e)| e.parse::<i32>().ok())
            .unwrap_or(0)
    };
    let s = if x < -4 || x >= p as i32 {
        exp(a, p - 1)
    } else {
        let decimals = (p as i32 - 1 - x).max(0) as usize;
        format!("{a:.decimals$}")
    };
    if keep_zeros {
        return s;
    }
    let (m, e) = match s.split_once('e') {
        Some((m, e)) => (m.to_string(), format!("e{e}")),
        None => (s.clone(), String::new()),
    };
    let m = if m.contains('.') {
        m.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        m
    };
    format!("{m}{e}")
}

/// `%a`: hexadecimal floating point, `0x1.8p+1` for 3.
fn hex_float(a: f64, p: Option<usize>) -> String {
    if a == 0.0 {
        return match p {
            Some(p) if p > 0 => format!("0x0.{}p+0", "0".repeat(p)),
            _ => "0x0p+0".into(),
        };
    }
    let bits = a.to_bits();
    let raw_exp = ((bits >> 52) & 0x7FF) as i64;
    let (lead, e) = if raw_exp == 0 {
        (0, -1022)
    } else {
        (1, raw_exp - 1023)
    };
    let frac = bits & ((1u64 << 52) - 1);
    let mut digits = format!("{frac:013x}");
    match p {
        Some(p) if p < 13 => digits.truncate(p),
        Some(p) => digits.push_str(&"0".repeat(p - 13)),
        None => {
            let t = digits.trim_end_matches('0').len();
            digits.truncate(t);
        }
    }
    let dot = if digits.is_empty() { "" } else { "." };
    format!(
        "0x{lead}{dot}{digits}p{}{}",
        if e < 0 { '-' } else { '+' },
        e.abs()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f(fmt: &str, args: &[u64]) -> String {
        format(&parse(fmt).expect("parses"), args)
    }

    #[test]
    fn conversions_follow_c() {
        assert_eq!(
            f(
                "%d|%5d|%-5d|%05d|%+d|% d",
                &[(-42i64) as u64, 42, 42, 42, 42, 42]
            ),
            "-42|   42|42   |00042|+42| 42"
        );
        assert_eq!(
            f("%u %x %X %#x %o %#o %c", &[7, 255, 255, 255, 8, 8, 65]),
            "7 ff FF 0xff 10 010 A"
        );
        assert_eq!(f("%.3d|%.0d", &[5, 0]), "005|");
        let d = |v: f64| v.to_bits();
        assert_eq!(
            f(
                "%f %.2f %8.3f %-8.1f|",
                &[d(1.5), d(-2.345), d(1.23456), d(2.0)]
            ),
            "1.500000 -2.35    1.235 2.0     |"
        );
        assert_eq!(
            f(
                "%e %.2E %g %g %g %G",
                &[
                    d(1234.5),
                    d(0.000123),
                    d(100000.0),
                    d(1e6),
                    d(0.0001),
                    d(1e-5)
                ]
            ),
            "1.234500e+03 1.23E-04 100000 1e+06 0.0001 1E-05"
        );
        assert_eq!(
            f("%g %#g %.3g", &[d(0.5), d(0.5), d(1.23456)]),
            "0.5 0.500000 1.23"
        );
        assert_eq!(f("%a %A", &[d(3.0), d(1.0)]), "0x1.8p+1 0X1P+0");
        assert_eq!(
            f(
                "%f %F %f",
                &[d(f64::INFINITY), d(f64::NAN), d(f64::NEG_INFINITY)]
            ),
            "inf NAN -inf"
        );
        assert_eq!(
            f("%v3f|%v2d", &[d(1.0), d(2.0), d(3.0), 4, 5]),
            "1.000000, 2.000000, 3.000000|4, 5"
        );
        assert_eq!(f("100%% %lld %hu", &[3, 4]), "100% 3 4");
    }

    #[test]
    fn bad_conversions_are_named() {
        assert!(parse("%s").unwrap_err().contains("no strings"));
        assert!(parse("%q").unwrap_err().contains("`%q` at byte 0"));
        assert!(parse("%v5f").unwrap_err().contains("vector"));
        assert!(parse("50%").unwrap_err().contains("at byte 2"));
        assert_eq!(arg_words(&parse("%d %v3f %%").unwrap()), 4);
    }
}
