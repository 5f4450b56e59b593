//! `$readmemh` words: fields concatenated MSB first, each in two's
//! complement of its width, written as fixed-width lower-case hex.

use super::layout::Layout;

/// Appends one word (and a newline) to `out`.
pub fn push_word(out: &mut String, layout: &Layout, values: &[i128]) {
    // Bits MSB first, padded on the left to whole nibbles.
    let width = layout.width();
    let pad = layout.hex_digits() * 4 - width;
    let mut bits: Vec<u8> = vec![0; pad as usize];
    for (f, &v) in layout.fields.iter().zip(values) {
        for i in (0..f.bits).rev() {
            bits.push(((v >> i.min(127)) & 1) as u8);
        }
    }
    for nib in bits.chunks(4) {
        let d = nib.iter().fold(0u8, |a, &b| (a << 1) | b);
        out.push(char::from_digit(d as u32, 16).unwrap_or('0'));
    }
    out.push('\n');
}

/// Reads one word back into its field values (sign-extended where signed).
pub fn parse_word(line: &str, layout: &Layout) -> Option<Vec<i128>> {
    let digits = layout.hex_digits() as usize;
    if line.len() != digits {
        return None;
    }
    let mut bits = Vec::with_capacity(digits * 4);
    for c in line.chars() {
        let d = c.to_digit(16)?;
        bits.extend((0..4).rev().map(|i| ((d >> i) & 1) as u8));
    }
    let mut pos = digits * 4 - layout.width() as usize;
    let mut vals = Vec::new();
    for f in &layout.fields {
        let mut v: i128 = 0;
        for &b in &bits[pos..pos + f.bits as usize] {
            v = (v << 1) | b as i128;
        }
        if f.signed && f.bits > 0 && (v >> (f.bits - 1)) & 1 == 1 {
            v -= 1i128 << f.bits;
        }
        vals.push(v);
        pos += f.bits as usize;
    }
    Some(vals)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fxp::layout::Field;

    #[test]
    fn round_trip_with_negative_fields() {
        let l = Layout {
            fields: vec![
                Field { name: "a", bits: 5, signed: true },
                Field { name: "b", bits: 16, signed: false },
                Field { name: "c", bits: 3, signed: true },
            ],
        };
        let mut s = String::new();
        push_word(&mut s, &l, &[-3, 0xBEEF, 3]);
        // −3 in 5 bits is 0b11101; 24 bits, so 6 digits and no padding.
        assert_eq!(s, format!("{:06x}\n", (0b11101u64 << 19) | (0xBEEF << 3) | 3));
        assert_eq!(parse_word(s.trim_end(), &l), Some(vec![-3, 0xBEEF, 3]));
    }
}
