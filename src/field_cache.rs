//! The values of fields already parsed, looked up by their bytes.
//!
//! A trace's voltages are ADC codes times a step: a 16-bit converter gives
//! at most 65 536 spellings a column, and a rotating magnet visits the
//! same few hundred of them cycle after cycle (6 800 distinct `vout1`
//! fields in the 10 M lines of `simulate --paper-case 5`); the true
//! parameters of a simulated trace repeat on every line. Hashing a field's
//! bytes and comparing them with the last field that hashed alike costs a
//! few nanoseconds; parsing a 17-significant-digit decimal (beyond 2^53,
//! so beyond Clinger's fast path) costs tens.
//!
//! The value cached is [`crate::csv_number::parse_number`]'s for the same
//! bytes, a pure function of them, so a hit gives the same bits a parse
//! would. Only finite values are stored: a field that is refused is
//! parsed (and refused, with its message) every time.

/// Fields up to this many bytes are cached (a key's last byte holds the
/// length).
const MAX_LEN: usize = 23;

/// log2 of the slots of a voltage column's table: 4 096 slots of 32
/// bytes, 128 KiB.
const VOLT_BITS: u32 = 12;

/// One slot: a field's [`key`] (never all zeros, the empty slot's: the
/// length is at least one) and its value.
#[derive(Clone, Copy)]
struct Slot {
    key: [u64; 3],
    value: f64,
}

/// A direct-mapped table from a field's bytes to its value.
pub struct FieldCache {
    slots: Box<[Slot]>,
    bits: u32,
}

impl FieldCache {
    /// A table of 2^`bits` slots (one: the last field only).
    pub fn new(bits: u32) -> FieldCache {
        FieldCache { slots: vec![Slot { key: [0; 3], value: 0.0 }; 1 << bits].into_boxed_slice(), bits }
    }
}

/// The last field read in a column and its value (fields up to 16
/// bytes): a column that repeats line after line (the true parameters of
/// a simulated trace, a sensor at rest) is compared, not parsed again.
#[derive(Clone, Copy)]
struct Seen {
    len: u8,
    bytes: [u8; 16],
    value: f64,
}

impl Seen {
    /// Nothing seen: no field has `len` 255.
    const NONE: Seen = Seen { len: u8::MAX, bytes: [0; 16], value: 0.0 };

    #[inline]
    fn get_or_parse(&mut self, b: &[u8], parse: impl FnOnce(&[u8]) -> Option<f64>) -> Option<f64> {
        if b.len() == usize::from(self.len) && self.bytes[..b.len()] == *b {
            return Some(self.value);
        }
        let v = parse(b);
        if let (Some(value), Some(dst)) = (v.filter(|v| v.is_finite()), self.bytes.get_mut(..b.len())) {
            dst.copy_from_slice(b);
            self.len = b.len() as u8;
            self.value = value;
        }
        v
    }
}

/// The fields of one parsing thread: a table for each voltage (a few
/// thousand codes live at a time), the last field of θ and of each true
/// parameter.
pub struct ColumnCaches {
    volts: [FieldCache; 2],
    rest: [Seen; 5],
}

impl Default for ColumnCaches {
    fn default() -> Self {
        ColumnCaches { volts: [FieldCache::new(VOLT_BITS), FieldCache::new(VOLT_BITS)], rest: [Seen::NONE; 5] }
    }
}

impl ColumnCaches {
    /// The value of field `b` of column `col` (0, 1: the voltages; 2: θ;
    /// 3..=6: the true parameters) by `parse`, or from what was kept.
    #[inline]
    pub fn get_or_parse(&mut self, col: usize, b: &[u8], parse: impl FnOnce(&[u8]) -> Option<f64>) -> Option<f64> {
        match col {
            0 | 1 => self.volts[col].get_or_parse(b, parse),
            _ => self.rest[col - 2].get_or_parse(b, parse),
        }
    }
}

/// The little-endian value of `b[i..e]` (1 to 8 bytes): one load of the
/// eight bytes that end at `e` when `e` ≥ 8, shifted down past the bytes
/// before `i`; else the bytes one by one (a field of under eight).
#[inline]
fn le(b: &[u8], i: usize, e: usize) -> u64 {
    if e >= 8 {
        let w = u64::from_le_bytes(b[e - 8..e].try_into().expect("8 bytes"));
        w >> (8 * (8 - (e - i)))
    } else {
        b[i..e].iter().rev().fold(0, |w, &c| w << 8 | u64::from(c))
    }
}

/// The key of `b` (1..=[`MAX_LEN`] bytes): its bytes in three words, the
/// length in the top byte of the last (bytes 16..23 are at most seven),
/// so the key is the field exactly; and its hash.
#[inline]
fn key(b: &[u8]) -> Option<([u64; 3], u64)> {
    let n = b.len();
    if n == 0 || n > MAX_LEN {
        return None;
    }
    let w0 = le(b, 0, n.min(8));
    let w1 = if n > 8 { le(b, 8, n.min(16)) } else { 0 };
    let w2 = if n > 16 { le(b, 16, n) } else { 0 } | (n as u64) << 56;
    let k = [w0, w1, w2];
    let h = (w0 ^ w1.rotate_left(21) ^ w2.rotate_left(42)).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    Some((k, h))
}

impl FieldCache {
    /// The value of `b` by `parse`, from the table when `b` was the last
    /// field of its slot; a finite value is stored.
    #[inline]
    pub fn get_or_parse(&mut self, b: &[u8], parse: impl FnOnce(&[u8]) -> Option<f64>) -> Option<f64> {
        let Some((k, h)) = key(b) else { return parse(b) };
        let slot = &mut self.slots[h.checked_shr(64 - self.bits).unwrap_or(0) as usize];
        // Word by word, in scalar registers: a 16-byte compare of a key
        // just built from its words stalls on the store forwarding.
        if (slot.key[0] ^ k[0]) | (slot.key[1] ^ k[1]) | (slot.key[2] ^ k[2]) == 0 {
            return Some(slot.value);
        }
        let v = parse(b);
        if let Some(value) = v.filter(|v| v.is_finite()) {
            *slot = Slot { key: k, value };
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::{key, FieldCache};
    use crate::csv_number::parse_number;

    /// Every field, hit or miss, gives what a parse gives; refused and
    /// non-finite fields are never stored; fields that share a slot
    /// replace each other.
    #[test]
    fn gives_what_a_parse_gives() {
        let mut cache = FieldCache::new(12);
        let parses = std::cell::Cell::new(0);
        let count = |b: &[u8]| {
            parses.set(parses.get() + 1);
            parse_number(b)
        };
        // Two spellings of one value, an empty field, a NUL (whose bytes
        // are the empty slot's: only the length tells them apart), a
        // 24-byte field, refused ones.
        let fields: [&[u8]; 10] = [
            b"1.5",
            b"1.50",
            b"",
            b"\0",
            b"0",
            b"1e400",
            b"x",
            b"-0",
            b"0.07370605468750001",
            b"123456789012345678901234",
        ];
        for _ in 0..3 {
            for f in fields {
                let want = parse_number(f).map(f64::to_bits);
                assert_eq!(cache.get_or_parse(f, count).map(f64::to_bits), want, "{:?}", std::str::from_utf8(f));
            }
        }
        // Stored once each: "1.5", "1.50", "0", "-0", the 17-digit field;
        // parsed every time: "", NUL, "1e400", "x", the 24-byte one.
        assert_eq!(parses.get(), 5 + 3 * 5);
    }

    /// Two fields have the same key exactly when they are the same bytes:
    /// every pair of the fields of 1 to 23 bytes over a two-letter
    /// alphabet with NULs, up to a few thousand of each length.
    #[test]
    fn keys_are_the_fields_exactly() {
        let mut fields: Vec<Vec<u8>> = Vec::new();
        let mut x = 0x853c_49e6_748f_ea9bu64;
        for n in 1..=23 {
            for _ in 0..150 {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                fields.push((0..n).map(|i| [b'0', b'1', 0][((x >> (2 * i)) % 3) as usize]).collect());
            }
        }
        for a in &fields {
            for b in &fields {
                let (ka, kb) = (key(a).expect("a key").0, key(b).expect("a key").0);
                assert_eq!(ka == kb, a == b, "{a:?} {b:?}");
            }
        }
    }

    /// Many distinct fields through a small table: every answer right.
    #[test]
    fn collisions_give_the_right_value() {
        let mut cache = FieldCache::new(12);
        for round in 0..2 {
            for k in 0..20_000u32 {
                let s = format!("{}", f64::from(k) * 7.62939453125e-5);
                let got = cache.get_or_parse(s.as_bytes(), parse_number);
                assert_eq!(got, s.parse().ok(), "round {round}: {s}");
            }
        }
    }
}
