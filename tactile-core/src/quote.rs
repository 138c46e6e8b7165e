//! Quoting input in error messages: a short, one-line prefix, never the whole value.
//!
//! An error message that echoes the offending input must stay one line a user can read: a
//! 200 kB CSV cell, a line of binary garbage from a serial port or a JSON string of a
//! million characters is quoted as its first [`MAX_QUOTED_CHARS`] characters, an ellipsis
//! and its length. Every crate of the workspace quotes input through [`quote`], and passes
//! the messages of upstream parsers (serde_json, csv), which quote input whole, through
//! [`shorten_quotes`].
//!
//! ```
//! use tactile_core::quote::{quote, MAX_QUOTED_CHARS};
//! let cell = "1".repeat(200_000);
//! let q = quote(&cell);
//! assert!(q.chars().count() < MAX_QUOTED_CHARS + 30);
//! assert!(q.ends_with("… (200000 bytes)"));
//! assert_eq!(quote("a\nb"), "a\\nb");
//! ```

use std::fmt::Write;

/// The most characters of an input value an error message quotes.
pub const MAX_QUOTED_CHARS: usize = 60;

/// The most characters [`shorten_quotes`] leaves of a message (after shortening its quoted
/// runs), so even an upstream message that quotes input without quote marks stays short.
pub const MAX_MESSAGE_CHARS: usize = 400;

/// `value` as an error message quotes it: control characters escaped (`\n`, `\t`, `\u{1b}`,
/// so the message stays one line), at most [`MAX_QUOTED_CHARS`] characters, and when cut an
/// ellipsis and the value's full length in bytes.
///
/// ```
/// use tactile_core::quote::quote;
/// assert_eq!(quote("12.5"), "12.5");
/// assert_eq!(quote(&"x".repeat(61)), format!("{}… (61 bytes)", "x".repeat(60)));
/// ```
pub fn quote(value: &str) -> String {
    quote_with(value, MAX_QUOTED_CHARS)
}

/// [`quote`] of the lossy UTF-8 decoding of `bytes` (a line from a device, a binary header).
///
/// ```
/// use tactile_core::quote::quote_bytes;
/// assert_eq!(quote_bytes(b"OK\xff"), "OK\u{fffd}");
/// ```
pub fn quote_bytes(bytes: &[u8]) -> String {
    quote(&String::from_utf8_lossy(bytes))
}

fn quote_with(value: &str, max_chars: usize) -> String {
    let mut out = String::with_capacity(value.len().min(max_chars + 24));
    for (shown, c) in value.chars().enumerate() {
        if shown == max_chars {
            let _ = write!(out, "… ({} bytes)", value.len());
            return out;
        }
        if c.is_control() {
            out.extend(c.escape_debug());
        } else {
            out.push(c);
        }
    }
    out
}

/// An upstream parser's message with every quoted run (between `"…"` or `` `…` ``) longer than
/// [`MAX_QUOTED_CHARS`] cut as [`quote`] cuts it, control characters escaped, and the whole
/// capped at [`MAX_MESSAGE_CHARS`] characters.
///
/// serde_json says ``invalid type: string "<the whole string>", expected f64 at line 1 column
/// 200010``; this keeps the position and cuts the string.
///
/// ```
/// use tactile_core::quote::shorten_quotes;
/// let long = "9".repeat(1000);
/// let msg = format!("invalid type: string \"{long}\", expected f64 at line 1 column 1010");
/// let short = shorten_quotes(&msg);
/// assert!(short.len() < 150, "{short}");
/// assert!(short.ends_with("expected f64 at line 1 column 1010"));
/// assert_eq!(shorten_quotes("unknown field `kind`"), "unknown field `kind`");
/// ```
pub fn shorten_quotes(message: &str) -> String {
    let chars: Vec<char> = message.chars().collect();
    let mut out = String::with_capacity(message.len().min(MAX_MESSAGE_CHARS + 32));
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c == '"' || c == '`' {
            // the closing mark: for `"`, skip backslash-escaped characters (Debug quoting)
            let mut j = i + 1;
            while j < chars.len() && chars[j] != c {
                if c == '"' && chars[j] == '\\' {
                    j += 1;
                }
                j += 1;
            }
            if j < chars.len() {
                let inner: String = chars[i + 1..j].iter().collect();
                out.push(c);
                if is_quoted(&inner) {
                    out.push_str(&inner);
                } else {
                    out.push_str(&quote(&inner));
                }
                out.push(c);
                i = j + 1;
                continue;
            }
        }
        if c.is_control() {
            out.extend(c.escape_debug());
        } else {
            out.push(c);
        }
        i += 1;
    }
    if out.chars().count() > MAX_MESSAGE_CHARS {
        let cut: String = out.chars().take(MAX_MESSAGE_CHARS).collect();
        format!("{cut}… ({} bytes)", out.len())
    } else {
        out
    }
}

/// True for a value [`quote`] already cut (so quoting it again keeps its true length).
fn is_quoted(s: &str) -> bool {
    s.chars().count() <= MAX_QUOTED_CHARS + 32 && s.ends_with(" bytes)") && s.contains("… (")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_and_short_values_are_unchanged() {
        assert_eq!(quote(""), "");
        assert_eq!(quote("abc"), "abc");
        assert_eq!(quote(&"é".repeat(60)), "é".repeat(60));
    }

    #[test]
    fn a_long_value_is_cut_at_a_char_boundary_with_its_length() {
        let v = "é".repeat(100);
        let q = quote(&v);
        assert_eq!(q, format!("{}… (200 bytes)", "é".repeat(60)));
    }

    #[test]
    fn control_characters_are_escaped_so_the_message_is_one_line() {
        let q = quote("a\r\nb\tc\u{1b}[31m");
        assert!(!q.contains(['\n', '\r', '\t', '\u{1b}']), "{q}");
        assert_eq!(q, "a\\r\\nb\\tc\\u{1b}[31m");
    }

    #[test]
    fn shorten_quotes_cuts_each_long_run_and_keeps_the_rest() {
        let a = "a".repeat(500);
        let msg = format!("x `{a}` y \"b\\\"{a}\" z");
        let s = shorten_quotes(&msg);
        assert!(s.starts_with("x `aaaa"), "{s}");
        assert!(s.ends_with("\" z"), "{s}");
        assert!(s.len() < 200, "{s}");
        // an unclosed mark is left as it is (and the whole is capped)
        let open = format!("unclosed `{}", "q".repeat(5000));
        let s = shorten_quotes(&open);
        assert!(s.chars().count() < MAX_MESSAGE_CHARS + 30, "{}", s.len());
        assert!(shorten_quotes("line\nbreak").contains("\\n"));
        // a value quote() already cut keeps its length
        let q = quote(&"7".repeat(1000));
        assert_eq!(shorten_quotes(&format!("`{q}` bad")), format!("`{q}` bad"));
    }
}
