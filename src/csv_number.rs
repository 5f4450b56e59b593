//! The numbers of a CSV trace's fields, parsed from bytes: the plain
//! decimals a trace is made of by an exact fast path (eight digits at a
//! time, then Clinger's one division up to 2^53, one 128-bit integer
//! division and a rounding for 17 to 19 digits), anything else by
//! `fast-float2`, and a field `fast-float2` refuses once more by std's
//! parser after a Unicode trim, so every spelling std accepts gives std's
//! value (all three round correctly) and every spelling it refuses is
//! refused.

/// A field's number: the plain decimals a trace is made of by
/// `plain_decimal`, else `fast-float2` on the ASCII-trimmed bytes, else
/// std's parser on the Unicode-trimmed text.
#[inline]
pub fn parse_number(b: &[u8]) -> Option<f64> {
    let t = b.trim_ascii();
    match plain_decimal(t) {
        Some(v) => Some(v),
        None => parse_other(b, t),
    }
}

/// [`parse_number`] past the fast path, out of line: `fast-float2`'s
/// frame (its digit buffer) is set up only for the fields that need it.
#[inline(never)]
fn parse_other(b: &[u8], t: &[u8]) -> Option<f64> {
    match fast_float2::parse::<f64, _>(t) {
        Ok(v) => Some(v),
        Err(_) => std::str::from_utf8(b).ok()?.trim().parse().ok(),
    }
}

/// Reads the digits of `b` from `i` into `m` (m·10 + d for each), eight at a
/// time where it can (no chain of one multiply per digit); the index of
/// the first byte that is not a digit.
#[inline]
fn digit_run(b: &[u8], mut i: usize, m: &mut u64) -> usize {
    while let Some(c) = b.get(i..i + 8) {
        let w = u64::from_le_bytes(c.try_into().expect("8 bytes"));
        // Eight ASCII digits: every byte 0x30..=0x39.
        if (w & 0xf0f0_f0f0_f0f0_f0f0) | ((w.wrapping_add(0x0606_0606_0606_0606) & 0xf0f0_f0f0_f0f0_f0f0) >> 4)
            != 0x3333_3333_3333_3333
        {
            break;
        }
        let mut v = w - 0x3030_3030_3030_3030;
        v = (v * 10) + (v >> 8);
        v = ((v & 0x00ff_00ff_00ff_00ff).wrapping_mul(6_553_601)) >> 16;
        v = ((v & 0x0000_ffff_0000_ffff).wrapping_mul(42_949_672_960_001)) >> 32;
        *m = m.wrapping_mul(100_000_000).wrapping_add(v);
        i += 8;
    }
    while let Some(&c) = b.get(i) {
        let d = c.wrapping_sub(b'0');
        if d >= 10 {
            break;
        }
        *m = m.wrapping_mul(10).wrapping_add(u64::from(d));
        i += 1;
    }
    i
}

/// Powers of ten that f64 holds exactly.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20,
    1e21, 1e22,
];

/// `[-]D[.D]` (digits on both sides of a point, no exponent) whose digits
/// make an integer m ≤ 2^53 with at most 22 of them after the point: then
/// m and 10^k are exact in f64 and one IEEE division rounds m / 10^k
/// correctly (Clinger's fast path), the value every correct parser gives.
/// `None` for anything else, left to the full parsers.
#[inline]
fn plain_decimal(b: &[u8]) -> Option<f64> {
    let (neg, digits) = match b.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, b),
    };
    // At most 19 digits (and a point): m < 10^19 cannot overflow a u64.
    let n = digits.len();
    if n > 20 {
        return None;
    }
    let mut m: u64 = 0;
    let mut i = digit_run(digits, 0, &mut m);
    let int_digits = i;
    let frac_digits = if i < n {
        if digits[i] != b'.' {
            return None;
        }
        let j = digit_run(digits, i + 1, &mut m);
        if j != n {
            return None;
        }
        i = j;
        j - int_digits - 1
    } else {
        0
    };
    if int_digits == 0 || (i > int_digits && frac_digits == 0) || int_digits + frac_digits > 19 {
        return None;
    }
    let v = if m <= 1 << 53 && frac_digits < POW10.len() {
        m as f64 / POW10[frac_digits]
    } else if m > 1 << 53 && frac_digits <= 20 {
        wide_decimal(m, frac_digits)?
    } else {
        return None;
    };
    Some(if neg { -v } else { v })
}

/// m / 10^k correctly rounded (to nearest, ties to even) for
/// 2^53 < m < 2^64 and k ≤ 20: a 17- to 19-digit decimal, which Clinger's
/// path cannot take since m is not exact in f64, by integer division.
/// `None` when the value is 2^54 or more (s below would be negative),
/// left to the full parser.
///
/// With bm and bp the bit lengths of m and p = 10^k (p < 2^67), s =
/// 54 + bp − bm ≥ 0 puts q = ⌊m·2^s / p⌋ in (2^53, 2^55) and m·2^s
/// below 2^55·p < 2^122, so the shift cannot overflow. q's bits below the 53
/// kept (one or two) and the remainder's being non-zero (the sticky bit)
/// round it; the rounded 53-bit (or 2^53) integer times 2^(drop − s) is
/// exact in f64 (no value here is near the subnormals: v ≥ 2^53 / 10^20).
#[inline]
fn wide_decimal(m: u64, k: usize) -> Option<f64> {
    let p = 10u128.pow(k as u32);
    let bm = 64 - m.leading_zeros();
    let bp = 128 - p.leading_zeros();
    let s = (54 + bp).checked_sub(bm)?;
    let n = u128::from(m) << s;
    let (q, r) = (n / p, n % p);
    let drop = (128 - q.leading_zeros()) - 53;
    let mut mant = (q >> drop) as u64;
    let below = (q & ((1 << drop) - 1)) as u64;
    let half = 1u64 << (drop - 1);
    if below > half || (below == half && (r != 0 || mant & 1 == 1)) {
        mant += 1;
    }
    Some(mant as f64 * f64::from_bits(((1023 + i64::from(drop) - i64::from(s)) as u64) << 52))
}

/// A field that is empty once trimmed (as `csv::Trim::All` trims a `StringRecord`).
#[inline]
pub fn blank(b: &[u8]) -> bool {
    b.iter().all(u8::is_ascii_whitespace)
        || (!b.is_ascii() && std::str::from_utf8(b).is_ok_and(|s| s.trim().is_empty()))
}

#[cfg(test)]
mod tests {
    use super::parse_number;

    /// Every spelling either parser might treat differently: where std
    /// accepts, the value is the same bits; where std refuses, so does the
    /// reader.
    #[test]
    fn parses_as_std_does() {
        let cases = [
            "0",
            "-0",
            "+0",
            "1",
            "1.",
            ".5",
            "-.5",
            "+1.5",
            "1e5",
            "1E5",
            "1e+5",
            "1e-5",
            "1.e5",
            ".e5",
            "e5",
            "1e",
            "1e+",
            "+",
            "-",
            "",
            ".",
            "0x10",
            "1_0",
            "1,0",
            "1d5",
            "inf",
            "-inf",
            "+inf",
            "INF",
            "Infinity",
            "infinity",
            "infin",
            "nan",
            "NaN",
            "-nan",
            "+nan",
            "nan(1)",
            " 1",
            "1 ",
            " 1 ",
            "\t1\t",
            "1\u{a0}",
            "\u{a0}1",
            "1.2.3",
            "--1",
            "1e5.5",
            "0.07370605468750001",
            "1e400",
            "1e-400",
            "4.9e-324",
            "179.99999999999997",
            "00012",
            "1e0000000000000000000000005",
            "١",
            "0.1f",
            "1f64",
        ];
        for s in cases {
            same_as_std(s);
        }
    }

    fn same_as_std(s: &str) {
        // NaN compares as NaN, whatever its sign bit.
        let key = |v: Option<f64>| v.map(|v| if v.is_nan() { u64::MAX } else { v.to_bits() });
        let std: Option<f64> = s.trim().parse().ok();
        let ours = parse_number(s.as_bytes());
        assert_eq!(key(ours), key(std), "`{s}`: ours {ours:?}, std {std:?}");
    }

    /// A xorshift64* stream from `x`, its output multiplied by `mul`.
    fn xorshift(mut x: u64, mul: u64) -> impl FnMut() -> u64 {
        move || {
            x ^= x >> 12;
            x ^= x << 25;
            x ^= x >> 27;
            x.wrapping_mul(mul)
        }
    }

    /// Random decimals of every length around the fast path's limits (2^53,
    /// 22 digits after the point), and the shortest forms of random values.
    #[test]
    fn random_decimals_parse_as_std_does() {
        let mut next = xorshift(0x2545_f491_4f6c_dd1d, 0x9e37_79b9_7f4a_7c15);
        for _ in 0..200_000 {
            let r = next();
            let int_len = (r % 6) as usize;
            let frac_len = ((r >> 8) % 26) as usize;
            let mut s = String::new();
            if r >> 20 & 1 == 1 {
                s.push('-');
            }
            for k in 0..int_len + frac_len {
                if k == int_len {
                    s.push('.');
                }
                s.push(char::from(b'0' + (next() % 10) as u8));
            }
            same_as_std(&s);
            same_as_std(&format!("{}", f64::from_bits(next() >> 2) * 1e-300));
            same_as_std(&format!("{}", (next() as f64) / (next() as f64)));
            same_as_std(&format!("{}", 9007199254740992u64 + (next() % 5)));
        }
    }

    /// The wide path's territory: 16 to 19 digits, up to 21 after the
    /// point, random, and the exact decimal of the midpoint between two
    /// neighbouring f64s cut to 17, 18 and 19 significant digits (just
    /// below a tie, where a dropped sticky bit rounds the wrong way),
    /// every one as std parses it.
    #[test]
    fn wide_decimals_parse_as_std_does() {
        let mut next = xorshift(0x9e37_79b9_7f4a_7c15, 0x2545_f491_4f6c_dd1d);
        for _ in 0..300_000 {
            let r = next();
            let digits = 16 + (r % 4) as usize;
            let frac = ((r >> 8) % 22) as usize;
            let mut d: String = (0..digits).map(|_| char::from(b'0' + (next() % 10) as u8)).collect();
            if d.starts_with('0') {
                d.replace_range(..1, "1");
            }
            let s = if frac >= digits {
                format!("0.{}{d}", "0".repeat(frac - digits))
            } else {
                format!("{}.{}", &d[..digits - frac], &d[digits - frac..])
            };
            same_as_std(&s);
            // A midpoint between two neighbouring f64s in [2^-10, 2^10).
            let v = f64::from_bits(((1013 + next() % 20) << 52) | (next() >> 12));
            let exact = midpoint_decimal(v);
            for cut in [17, 18, 19] {
                if let Some(t) = cut_digits(&exact, cut) {
                    same_as_std(&t);
                }
            }
        }
    }

    /// The exact decimal of the midpoint between `v` (positive, normal,
    /// below 2^10) and the next f64 up.
    fn midpoint_decimal(v: f64) -> String {
        // v = mant·2^e; the midpoint is (2·mant + 1)·2^(e − 1), exact in
        // decimal with −(e − 1) digits after the point.
        let bits = v.to_bits();
        let mant = (bits & ((1 << 52) - 1)) | (1 << 52);
        let e = ((bits >> 52) as i32) - 1075;
        let num = u128::from(2 * mant + 1);
        let shift = (1 - e) as u32;
        // num / 2^shift = num·5^shift / 10^shift.
        let mut digits = num.to_string();
        // Multiply the decimal string by 5 `shift` times.
        for _ in 0..shift {
            let mut out = Vec::with_capacity(digits.len() + 1);
            let mut c = 0u32;
            for b in digits.bytes().rev() {
                let t = u32::from(b - b'0') * 5 + c;
                out.push(b'0' + (t % 10) as u8);
                c = t / 10;
            }
            if c > 0 {
                out.push(b'0' + c as u8);
            }
            out.reverse();
            digits = String::from_utf8(out).expect("ascii");
        }
        let shift = shift as usize;
        if digits.len() <= shift {
            format!("0.{}{digits}", "0".repeat(shift - digits.len()))
        } else {
            format!("{}.{}", &digits[..digits.len() - shift], &digits[digits.len() - shift..])
        }
    }

    /// `s` with its significant digits cut to `n`, if the cut keeps at
    /// least one digit after the point.
    fn cut_digits(s: &str, n: usize) -> Option<String> {
        let first = s.bytes().position(|b| (b'1'..=b'9').contains(&b))?;
        let mut seen = 0;
        let mut end = first;
        for (i, b) in s.bytes().enumerate().skip(first) {
            if b.is_ascii_digit() {
                seen += 1;
            }
            end = i + 1;
            if seen == n {
                break;
            }
        }
        let t = &s[..end];
        (t.contains('.') && !t.ends_with('.')).then(|| t.to_string())
    }
}
