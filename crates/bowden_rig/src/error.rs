//! What the decoders report when bytes do not make sense: the skipped byte
//! count and a typed reason with a broad [`ErrorKind`], in the style of
//! `embedded-can`'s `Error::kind()`.

use core::fmt;

/// The broad class of a decoding problem, so that a UI can group messages
/// ("garbage on the wire", "checksum errors") without matching every reason.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ErrorKind {
    /// The bytes do not have the protocol's shape: an unknown command letter,
    /// a non-hex character, a missing start or end byte.
    Syntax,
    /// A length or DLC is out of range for what was announced.
    Length,
    /// A line or a run of bytes exceeded the decoder's bound.
    Overflow,
    /// A checksum did not match.
    Checksum,
    /// A field is well formed but its value is not allowed (an identifier
    /// beyond 11 bits, an unknown bitrate code, an iq beyond ±2048).
    Value,
    /// The frame is valid but not addressed to us, or not a kind we handle.
    Unsupported,
}

impl fmt::Display for ErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Syntax => "syntax",
            Self::Length => "length",
            Self::Overflow => "overflow",
            Self::Checksum => "checksum",
            Self::Value => "value",
            Self::Unsupported => "unsupported",
        })
    }
}

/// Bytes a decoder skipped, and why. The decoder has already resynchronised
/// when it reports this.
///
/// ```
/// use bowden_rig::slcan::SlcanAdapterDecoder;
/// let mut d = SlcanAdapterDecoder::new();
/// let events = d.decode(b"hello\r");
/// let garbage = events[0].as_ref().unwrap_err();
/// assert_eq!(garbage.bytes, 6);
/// assert_eq!(garbage.to_string(), "6 bytes of garbage: unknown command 'h'");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Garbage<E> {
    /// How many bytes were skipped, terminators included.
    pub bytes: usize,
    /// Why they were skipped (for a run of several reasons, the first).
    pub error: E,
}

impl<E: fmt::Display> fmt::Display for Garbage<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let plural = if self.bytes == 1 { "" } else { "s" };
        write!(f, "{} byte{plural} of garbage: {}", self.bytes, self.error)
    }
}
