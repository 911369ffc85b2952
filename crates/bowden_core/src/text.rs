//! User text inside messages.

use core::fmt;

/// User text in a message: control and line-breaking characters escaped and
/// long text cut, so a message stays one short line.
pub(crate) struct Shown<'a>(pub(crate) &'a str);

impl fmt::Display for Shown<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const MAX_CHARS: usize = 40;
        for (i, c) in self.0.chars().enumerate() {
            if i == MAX_CHARS {
                return write!(f, "…");
            }
            // Line and paragraph separators and bidirectional overrides are
            // not control characters, but they break or reorder a line.
            let unsafe_char = c.is_control()
                || matches!(c, '\u{2028}' | '\u{2029}' | '\u{200e}' | '\u{200f}')
                || ('\u{202a}'..='\u{202e}').contains(&c)
                || ('\u{2066}'..='\u{2069}').contains(&c);
            if unsafe_char {
                write!(f, "{}", c.escape_unicode())?;
            } else {
                write!(f, "{c}")?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shown_text_is_escaped_and_cut() {
        let text = "a\nb\u{2028}c\u{202e}".repeat(20);
        let shown = alloc::format!("{}", Shown(&text));
        assert!(shown.starts_with("a\\u{a}b\\u{2028}c\\u{202e}a"));
        assert!(shown.ends_with('…'));
        assert!(!shown.contains('\n') && !shown.contains('\u{2028}'));
    }
}
