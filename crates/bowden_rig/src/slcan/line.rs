//! Splits a byte stream into CR-terminated lines, with a bound on memory.

use alloc::vec::Vec;

use super::{SlcanError, CR};
use crate::error::Garbage;

/// The longest line either decoder holds, in bytes without the CR. The
/// longest valid line is an extended frame with eight bytes and a timestamp:
/// `T` + 8 + 1 + 16 + 4 = 30 characters.
pub const MAX_LINE: usize = 64;

/// How many bytes of an over-long line are counted before they are reported,
/// so that a stream with no CR at all is still reported as it goes.
const MAX_DISCARD: usize = 1024;

const LF: u8 = 0x0A;

/// What one byte completed.
#[derive(Debug, PartialEq, Eq)]
pub(super) enum Push {
    /// Nothing yet.
    Pending,
    /// A line is complete: read it with [`LineBuffer::line`], then
    /// [`LineBuffer::clear`].
    Line,
    /// This many bytes of an over-long line were dropped.
    Overflow(usize),
}

/// A bounded line buffer.
#[derive(Clone, Debug, Default)]
pub(super) struct LineBuffer {
    buf: Vec<u8>,
    discarding: bool,
    skipped: usize,
}

impl LineBuffer {
    pub(super) fn push(&mut self, b: u8) -> Push {
        if self.discarding {
            self.skipped += 1;
            if b == CR {
                self.discarding = false;
                return Push::Overflow(core::mem::take(&mut self.skipped));
            }
            if self.skipped >= MAX_DISCARD {
                return Push::Overflow(core::mem::take(&mut self.skipped));
            }
            return Push::Pending;
        }
        if b == CR {
            return Push::Line;
        }
        // A LF after a CR (a "\r\n" line end) is no part of the next line.
        if b == LF && self.buf.is_empty() {
            return Push::Pending;
        }
        if self.buf.len() >= MAX_LINE {
            self.discarding = true;
            self.skipped = self.buf.len() + 1;
            self.buf.clear();
            return Push::Pending;
        }
        self.buf.push(b);
        Push::Pending
    }

    /// Pushes `b`, and when it completes a line (or overflows one), parses
    /// it with `parse` into `out`: the one loop step both decoders share.
    pub(super) fn feed<T>(
        &mut self,
        b: u8,
        parse: impl Fn(&[u8]) -> Result<T, SlcanError>,
        out: &mut Vec<Result<T, Garbage<SlcanError>>>,
    ) {
        match self.push(b) {
            Push::Pending => {}
            Push::Line => {
                let line = self.line();
                out.push(parse(line).map_err(|error| Garbage {
                    bytes: line.len() + 1,
                    error,
                }));
                self.clear();
            }
            Push::Overflow(bytes) => out.push(Err(Garbage {
                bytes,
                error: SlcanError::LineTooLong,
            })),
        }
    }

    /// The completed line, without its CR.
    pub(super) fn line(&self) -> &[u8] {
        &self.buf
    }

    pub(super) fn clear(&mut self) {
        self.buf.clear();
    }

    /// Drops whatever is held (a partial or an over-long line) and returns
    /// how many bytes that was.
    pub(super) fn take_partial(&mut self) -> usize {
        let n = self.buf.len() + self.skipped;
        self.buf.clear();
        self.discarding = false;
        self.skipped = 0;
        n
    }
}
