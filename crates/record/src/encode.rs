//! JSON numbers written straight into a message buffer: integers, and floats rounded to a fixed
//! number of decimals (the resolution a channel documents), which is both shorter to store and
//! much cheaper to write than the shortest round-trip form.

/// Appends `v`.
pub(crate) fn uint(b: &mut Vec<u8>, v: u64) {
    let mut buf = itoa::Buffer::new();
    b.extend_from_slice(buf.format(v).as_bytes());
}

/// Appends `v`.
pub(crate) fn int(b: &mut Vec<u8>, v: i64) {
    let mut buf = itoa::Buffer::new();
    b.extend_from_slice(buf.format(v).as_bytes());
}

const POW10: [u64; 10] = [
    1,
    10,
    100,
    1_000,
    10_000,
    100_000,
    1_000_000,
    10_000_000,
    100_000_000,
    1_000_000_000,
];

/// Appends `v` rounded to `decimals` (at most 9) decimals, without trailing zeros (`0.25`,
/// `-1`, `0`); non-finite values as JSON `null`, as serde_json writes them.
pub(crate) fn fixed(b: &mut Vec<u8>, v: f64, decimals: usize) {
    let scale = POW10[decimals];
    let n = v * scale as f64;
    if !n.is_finite() {
        b.extend_from_slice(b"null");
        return;
    }
    if n.abs() >= 9.0e15 {
        // Beyond exact integers: the shortest form (never for this project's values).
        float(b, v);
        return;
    }
    // Half away from zero, as `f64::round` (a libm call without SSE4.1; this is one
    // truncating conversion).
    let n = if n < 0.0 {
        (n - 0.5) as i64
    } else {
        (n + 0.5) as i64
    };
    if n < 0 {
        b.push(b'-');
    }
    let a = n.unsigned_abs();
    uint(b, a / scale);
    let mut frac = a % scale;
    if frac != 0 {
        let mut digits = decimals;
        while frac.is_multiple_of(10) {
            frac /= 10;
            digits -= 1;
        }
        b.push(b'.');
        let mut buf = itoa::Buffer::new();
        let s = buf.format(frac);
        b.extend(std::iter::repeat_n(b'0', digits - s.len()));
        b.extend_from_slice(s.as_bytes());
    }
}

/// Appends `v` in its shortest round-trip form (as serde_json writes it; `null` if not finite).
pub(crate) fn float(b: &mut Vec<u8>, v: f64) {
    serde_json::to_writer(b, &v).expect("a number serialises");
}

/// Appends `v` in its shortest round-trip form as an `f32` (as serde_json writes it).
pub(crate) fn float32(b: &mut Vec<u8>, v: f32) {
    serde_json::to_writer(b, &v).expect("a number serialises");
}

/// Appends `{"sec":S,"nsec":N}` for `ns`.
pub(crate) fn time(b: &mut Vec<u8>, ns: u64) {
    b.extend_from_slice(b"{\"sec\":");
    uint(b, ns / 1_000_000_000);
    b.extend_from_slice(b",\"nsec\":");
    uint(b, ns % 1_000_000_000);
    b.push(b'}');
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(v: f64, d: usize) -> String {
        let mut b = Vec::new();
        fixed(&mut b, v, d);
        String::from_utf8(b).unwrap()
    }

    #[test]
    fn fixed_decimals() {
        assert_eq!(s(0.0, 4), "0");
        assert_eq!(s(-0.0, 4), "0");
        assert_eq!(s(-0.00001, 4), "0");
        assert_eq!(s(1.0, 4), "1");
        assert_eq!(s(0.25, 4), "0.25");
        assert_eq!(s(-1.5, 6), "-1.5");
        assert_eq!(s(0.000_977_517_1, 4), "0.001");
        assert_eq!(s(0.123_456_7, 6), "0.123457");
        assert_eq!(s(0.01, 6), "0.01");
        assert_eq!(s(-0.000_001, 6), "-0.000001");
        assert_eq!(s(12.000_05, 4), "12.0001");
        assert_eq!(s(f64::NAN, 4), "null");
        for k in 0..=1023u32 {
            let r = k as f32 / 1023.0;
            let text = s(f64::from(r), 4);
            let back: f64 = text.parse().unwrap();
            assert_eq!((back * 1023.0).round() as u32, k, "{text}");
        }
    }
}
