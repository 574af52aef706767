//! Parser messages as a TOML user reads them: serde says `expected f64`, `expected struct
//! WheelSpeedLimitConfig` or `invalid type: map`, in the words of Rust types; a TOML error
//! quotes its whole line, which for a one-line file of 50 MB is 50 MB.

/// The longest excerpt of a source line that [`parse_error_at`] shows.
pub const EXCERPT: usize = 80;

/// `message` with Rust's type names in TOML's words: a number, a whole number, an array, a
/// table, a name in quotes.
///
/// ```
/// use nullspace_fmt::plain_message;
/// assert_eq!(
///     plain_message("invalid type: floating point `0.1`, expected struct WheelsSpec"),
///     "invalid type: the number 0.1, expected a table"
/// );
/// assert_eq!(plain_message("invalid type: string \"x\", expected f64"), "invalid type: string \"x\", expected a number");
/// assert_eq!(
///     plain_message("invalid type: unit variant, expected string only"),
///     "expected a name in quotes"
/// );
/// ```
pub fn plain_message(message: &str) -> String {
    const WORDS: [(&str, &str); 16] = [
        (
            "invalid type: unit variant, expected string only",
            "expected a name in quotes",
        ),
        ("expected f64", "expected a number"),
        ("expected f32", "expected a number"),
        ("expected u64", "expected a whole number, 0 or more"),
        ("expected usize", "expected a whole number, 0 or more"),
        ("expected u32", "expected a whole number, 0 or more"),
        ("expected u16", "expected a whole number, 0 or more"),
        ("expected u8", "expected a whole number, 0 or more"),
        ("expected i64", "expected a whole number"),
        ("expected i32", "expected a whole number"),
        ("expected a sequence", "expected an array"),
        ("expected a map", "expected a table"),
        ("expected a borrowed string", "expected a string"),
        ("invalid type: sequence", "invalid type: an array"),
        ("invalid type: map", "invalid type: a table"),
        (
            "u64 value was too large",
            "a whole number too large for TOML (at most 9223372036854775807)",
        ),
    ];
    let mut text = message.to_string();
    for (rust, plain) in WORDS {
        text = text.replace(rust, plain);
    }
    text = replace_after(&text, "expected struct ", |_| "expected a table".into());
    text = replace_quoted(&text, "floating point `", "the number ");
    text
}

/// Replaces every `prefix` followed by an identifier with `with(identifier)`.
fn replace_after(text: &str, prefix: &str, with: impl Fn(&str) -> String) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find(prefix) {
        out.push_str(&rest[..at]);
        let after = &rest[at + prefix.len()..];
        let end = after
            .find(|c: char| !(c.is_alphanumeric() || c == '_'))
            .unwrap_or(after.len());
        out.push_str(&with(&after[..end]));
        rest = &after[end..];
    }
    out + rest
}

/// Replaces every `` prefix`VALUE` `` (prefix ending in a backtick) with `with` and `VALUE`.
fn replace_quoted(text: &str, prefix: &str, with: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find(prefix) {
        out.push_str(&rest[..at]);
        let after = &rest[at + prefix.len()..];
        match after.find('`') {
            Some(end) => {
                out.push_str(with);
                out.push_str(&after[..end]);
                rest = &after[end + 1..];
            }
            None => {
                out.push_str(&rest[at..at + prefix.len()]);
                rest = after;
            }
        }
    }
    out + rest
}

/// A parse error at byte `offset` of `text`: `line L, column C: message`, then the line
/// (at most [`EXCERPT`] characters of it, around the column) and a caret under the column.
///
/// ```
/// use nullspace_fmt::parse_error_at;
/// let text = format!("a = 1\nb = {}oops", "x".repeat(10_000));
/// let message = parse_error_at(&text, Some(text.len() - 4), "invalid value");
/// assert!(message.starts_with("line 2, column 10005: invalid value"));
/// assert!(message.len() < 300, "{message}");
/// ```
pub fn parse_error_at(text: &str, offset: Option<usize>, message: &str) -> String {
    let message = plain_message(message.trim_end());
    let Some(offset) = offset.filter(|&o| o <= text.len() && text.is_char_boundary(o)) else {
        return message;
    };
    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[offset..].find('\n').map_or(text.len(), |i| offset + i);
    let line_number = text[..line_start].matches('\n').count() + 1;
    let line = &text[line_start..line_end];
    let column = text[line_start..offset].chars().count() + 1;
    let chars: Vec<char> = line.chars().collect();
    let start = (column - 1).saturating_sub(EXCERPT / 2).min(chars.len());
    let end = (start + EXCERPT).min(chars.len());
    let excerpt: String = chars[start..end].iter().collect();
    let (before, after) = (
        if start > 0 { "..." } else { "" },
        if end < chars.len() { "..." } else { "" },
    );
    let caret = " ".repeat(before.len() + column - 1 - start) + "^";
    format!(
        "line {line_number}, column {column}: {message}\n    {before}{excerpt}{after}\n    {caret}"
    )
}

/// The longest line [`cap_lines`] keeps whole.
pub const MAX_LINE: usize = 1000;

/// `text` with every line longer than [`MAX_LINE`] characters cut, saying how much was cut: a
/// message that quotes a value quotes all of it, and a value can be megabytes long.
///
/// ```
/// use nullspace_fmt::cap_lines;
/// let long = format!("unknown plant `{}`", "x".repeat(5000));
/// let capped = cap_lines(&long);
/// assert!(capped.len() < 1100 && capped.ends_with("(4016 more characters)"), "{capped}");
/// assert_eq!(cap_lines("short\nlines"), "short\nlines");
/// ```
pub fn cap_lines(text: &str) -> String {
    let lines: Vec<String> = text
        .split('\n')
        .map(|line| {
            let count = line.chars().count();
            if count <= MAX_LINE {
                line.to_string()
            } else {
                let kept: String = line.chars().take(MAX_LINE).collect();
                format!("{kept}... ({} more characters)", count - MAX_LINE)
            }
        })
        .collect();
    lines.join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn excerpts_are_short_and_point_at_the_column() {
        let text = "period = 0.1\nduration = = 30\n";
        let at = text.find("= 30").unwrap();
        let message = parse_error_at(text, Some(at), "expected a value");
        assert_eq!(
            message,
            "line 2, column 12: expected a value\n    duration = = 30\n               ^"
        );
        let long = "v = [".to_string() + &"1, ".repeat(100_000) + "x]";
        let message = parse_error_at(&long, Some(long.len() - 2), "invalid number");
        assert!(message.lines().all(|l| l.len() < EXCERPT + 10), "{message}");
        assert!(
            message.contains("\n    ...") && message.contains("1, 1, x]"),
            "{message}"
        );
        assert_eq!(parse_error_at("x", None, "bad"), "bad");
    }

    #[test]
    fn rust_words_become_toml_words() {
        assert_eq!(
            plain_message("invalid value: integer `-1`, expected u64"),
            "invalid value: integer `-1`, expected a whole number, 0 or more"
        );
        assert_eq!(
            plain_message("invalid type: map, expected a sequence"),
            "invalid type: a table, expected an array"
        );
    }
}
