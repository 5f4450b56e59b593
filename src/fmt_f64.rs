//! Floats written as `format!("{}", v)` writes them (the shortest decimal
//! that reads back to the same bits, never in exponent form: `1`, `0.0736`,
//! `0.0000001`, `-0`), byte for byte, but several times faster: the digits
//! come from `ryu` (shortest round trip, as std's Grisu/Dragon), laid out
//! here in std's `Display` form. The unit tests compare the two on random
//! bit patterns and on the edge cases.

/// Appends `v` as `format!("{v}")` would.
#[inline]
pub fn push_f64(out: &mut Vec<u8>, v: f64) {
    if !v.is_finite() {
        out.extend_from_slice(if v.is_nan() {
            b"NaN"
        } else if v > 0.0 {
            b"inf"
        } else {
            b"-inf"
        });
        return;
    }
    let mut b = ryu::Buffer::new();
    let s = b.format_finite(v).as_bytes();
    let (neg, s) = match s.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, s),
    };
    if neg {
        out.push(b'-');
    }
    // ryu writes `I.F` or `I.FeX` / `IeX`; gather the digits and where the
    // point falls: value = 0.D × 10^e.
    let (mant, exp) = match s.iter().position(|&c| c == b'e') {
        Some(k) => (&s[..k], parse_exp(&s[k + 1..])),
        None => (s, 0),
    };
    let mut digits = [0u8; 32];
    let mut n = 0usize;
    let mut int_len = 0i32;
    let mut seen_point = false;
    for &c in mant {
        if c == b'.' {
            seen_point = true;
            continue;
        }
        if !seen_point {
            int_len += 1;
        }
        if n == 0 && c == b'0' {
            // A leading zero moves the point.
            int_len -= 1;
            continue;
        }
        digits[n] = c;
        n += 1;
    }
    while n > 0 && digits[n - 1] == b'0' {
        n -= 1;
    }
    if n == 0 {
        out.push(b'0');
        return;
    }
    let d = &digits[..n];
    let e = int_len + exp;
    if may_tie(v, n as i32 - e) {
        // ryu breaks a tie between two shortest forms one way, std the
        // other: let std write the few values where one can occur.
        out.truncate(out.len() - usize::from(neg));
        use std::io::Write;
        write!(out, "{v}").expect("writing to a Vec");
        return;
    }
    if e <= 0 {
        out.extend_from_slice(b"0.");
        out.resize(out.len() + (-e) as usize, b'0');
        out.extend_from_slice(d);
    } else if e as usize >= n {
        out.extend_from_slice(d);
        out.resize(out.len() + (e as usize - n), b'0');
    } else {
        out.extend_from_slice(&d[..e as usize]);
        out.push(b'.');
        out.extend_from_slice(&d[e as usize..]);
    }
}

/// Whether two shortest decimal forms of `v` may lie at the same distance
/// from it, given that the shortest form has `frac_digits` digits after the
/// point (negative: zeros before it). The exact value of `v` = m·2^e (m
/// odd) has exactly −e decimal digits after the point when e < 0; a tie
/// needs it to end one digit after the shortest form, with a 5. So when the
/// exact value has more than `frac_digits + 1` digits after the point, or
/// is an integer below 2^53 (written exactly), there is no tie.
#[inline]
fn may_tie(v: f64, frac_digits: i32) -> bool {
    let bits = v.to_bits();
    let exp_field = ((bits >> 52) & 0x7ff) as i32;
    let frac = bits & ((1 << 52) - 1);
    let (m, e) = if exp_field == 0 { (frac, -1074) } else { (frac | 1 << 52, exp_field - 1075) };
    let e = e + m.trailing_zeros() as i32;
    if e >= 0 {
        return v.abs() >= 9_007_199_254_740_992.0;
    }
    -e <= frac_digits + 1
}

fn parse_exp(s: &[u8]) -> i32 {
    let (neg, s) = match s.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, s),
    };
    let v = s.iter().fold(0i32, |a, &c| a * 10 + i32::from(c - b'0'));
    if neg {
        -v
    } else {
        v
    }
}

/// Appends `v` in decimal, as `format!("{v}")` would.
#[inline]
pub fn push_u64(out: &mut Vec<u8>, mut v: u64) {
    let mut b = [0u8; 20];
    let mut i = b.len();
    loop {
        i -= 1;
        b[i] = b'0' + (v % 10) as u8;
        v /= 10;
        if v == 0 {
            break;
        }
    }
    out.extend_from_slice(&b[i..]);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(v: f64) {
        let mut out = Vec::new();
        push_f64(&mut out, v);
        assert_eq!(std::str::from_utf8(&out).unwrap(), format!("{v}"), "bits {:#x}", v.to_bits());
    }

    #[test]
    fn edge_cases_match_std() {
        for v in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            0.0736,
            180.0,
            179.99999999999997,
            1e-7,
            1e-5,
            1e15,
            1e16,
            1e17,
            1.5e300,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            123456789012345680.0,
            0.07370605468750001,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            check(v);
        }
        for k in -330..=310 {
            check(10f64.powi(k));
            check(-1.234_567_890_123_456_7 * 10f64.powi(k));
        }
    }

    #[test]
    fn random_bit_patterns_match_std() {
        // xorshift64*: every exponent and mantissa, uniformly over the bits.
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..300_000 {
            x ^= x >> 12;
            x ^= x << 25;
            x ^= x >> 27;
            check(f64::from_bits(x.wrapping_mul(0x2545_f491_4f6c_dd1d)));
        }
        // Few mantissa bits: the values where two shortest forms can tie.
        for _ in 0..300_000 {
            x ^= x >> 12;
            x ^= x << 25;
            x ^= x >> 27;
            let r = x.wrapping_mul(0x2545_f491_4f6c_dd1d);
            let keep = (r % 53) as u32;
            let mask = !((1u64 << (52 - keep)) - 1) | 0xfff0_0000_0000_0000;
            check(f64::from_bits(r & mask));
        }
        for k in 0..100_000u64 {
            check((1u64 << 50) as f64 + k as f64 * 0.25);
            check((1u64 << 53) as f64 + k as f64 * 2.0);
            check(k as f64 / 1024.0);
        }
        // Values like a trace's: volts near 0.1, angles in [0, 180).
        for i in 0..300_000u32 {
            let t = f64::from(i) * 1.234_567e-3;
            check(0.07 * t.sin());
            check((t * 57.3) % 180.0);
        }
    }

    #[test]
    fn integers_match_std() {
        let mut out = Vec::new();
        for v in [0u64, 1, 9, 10, 255, 65535, u64::MAX] {
            out.clear();
            push_u64(&mut out, v);
            assert_eq!(out, v.to_string().as_bytes());
        }
    }
}
