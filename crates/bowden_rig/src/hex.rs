//! Hex digits for the ASCII codec: uppercase out, either case in.

use alloc::vec::Vec;

const DIGITS: &[u8; 16] = b"0123456789ABCDEF";

/// The value of one hex digit of either case.
pub(crate) fn nibble(c: u8) -> Option<u8> {
    match c {
        b'0'..=b'9' => Some(c - b'0'),
        b'a'..=b'f' => Some(c - b'a' + 10),
        b'A'..=b'F' => Some(c - b'A' + 10),
        _ => None,
    }
}

/// The value of up to eight hex digits, most significant first.
pub(crate) fn parse(digits: &[u8]) -> Option<u32> {
    if digits.is_empty() || digits.len() > 8 {
        return None;
    }
    digits
        .iter()
        .try_fold(0u32, |acc, &c| Some((acc << 4) | u32::from(nibble(c)?)))
}

/// Appends the low `digits` nibbles of `value`, uppercase, most significant
/// first.
pub(crate) fn push(out: &mut Vec<u8>, value: u32, digits: u32) {
    for i in (0..digits).rev() {
        let n = (value >> (4 * i)) & 0xF;
        // `n` is a nibble, so the index is in range.
        out.push(DIGITS.get(n as usize).copied().unwrap_or(b'0'));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn either_case_in_uppercase_out() {
        assert_eq!(parse(b"aBc"), Some(0xABC));
        assert_eq!(parse(b"g"), None);
        assert_eq!(parse(b""), None);
        assert_eq!(parse(b"123456789"), None);
        let mut out = Vec::new();
        push(&mut out, 0xabc, 3);
        assert_eq!(out, b"ABC");
    }
}
