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
    const WORDS: [(&str, &str); 21] = [
        (
            "invalid type: unit variant, expected string only",
            "expected a name in quotes",
        ),
        ("expected variant identifier", "expected a name in quotes"),
        ("expected path string", "expected a path in quotes"),
        ("unknown variant", "unknown name"),
        ("expected f64", "expected a number"),
        ("expected f32", "expected a number"),
        (
            "expected u64",
            "expected a whole number from 0 to 9223372036854775807",
        ),
        (
            "expected usize",
            "expected a whole number from 0 to 9223372036854775807",
        ),
        (
            "expected u32",
            "expected a whole number from 0 to 4294967295",
        ),
        ("expected u16", "expected a whole number from 0 to 65535"),
        ("expected u8", "expected a whole number from 0 to 255"),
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
        ("(f64::MIN_POSITIVE)", "(the smallest normal number)"),
        (
            "expected fewer elements in array",
            "expected fewer elements (the array has a fixed length)",
        ),
    ];
    let mut text = message.to_string();
    for (rust, plain) in WORDS {
        text = text.replace(rust, plain);
    }
    text = replace_after(&text, "expected struct ", |_| "expected a table".into());
    text = replace_after(&text, "expected internally tagged enum ", |_| {
        "expected a table with a `kind`".into()
    });
    text = replace_quoted(&text, "floating point `", "the number ");
    suggest(&text)
}

/// Appends "(did you mean `x`?)" to an unknown field's or name's message when one of the
/// expected names is close.
fn suggest(message: &str) -> String {
    let Some(rest) = ["unknown field `", "unknown name `"]
        .iter()
        .find_map(|p| message.split_once(p).map(|(_, rest)| rest))
    else {
        return message.to_string();
    };
    let Some((given, expected)) = rest.split_once('`') else {
        return message.to_string();
    };
    let candidates: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
    match closest(given, candidates.into_iter()) {
        Some(close) if close != given => format!("{message} (did you mean `{close}`?)"),
        _ => message.to_string(),
    }
}

/// The candidate closest to `name` by edit distance, if it is close enough to be a typo (at
/// most a third of the name's length, and at least 2, edits away).
///
/// ```
/// use nullspace_fmt::closest;
/// let links = ["base_link", "upper_arm", "forearm"];
/// assert_eq!(closest("uper_arm", links.into_iter()).as_deref(), Some("upper_arm"));
/// assert_eq!(closest("gripper", links.into_iter()), None);
/// ```
pub fn closest<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> Option<String> {
    let limit = (name.chars().count() / 3).max(2);
    candidates
        .map(|c| (edit_distance(name, c), c))
        .filter(|&(d, _)| d <= limit)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c.to_string())
}

/// Levenshtein distance, two rows; names are short, so the quadratic cost is nothing.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    let mut row = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let substitution = previous[j] + usize::from(ca != cb);
            row[j + 1] = substitution.min(previous[j + 1] + 1).min(row[j] + 1);
        }
        std::mem::swap(&mut previous, &mut row);
    }
    previous[b.len()]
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

/// `text` with every line longer than [`MAX_LINE`] characters cut, saying how much was cut (a
/// message that quotes a value quotes all of it, and a value can be megabytes long), and its
/// control characters but line breaks and tabs written as `\u{1b}` (a quoted value could
/// otherwise clear the terminal).
///
/// ```
/// use nullspace_fmt::cap_lines;
/// let long = format!("unknown plant `{}`", "x".repeat(5000));
/// let capped = cap_lines(&long);
/// assert!(capped.len() < 1100 && capped.ends_with("(4016 more characters)"), "{capped}");
/// assert_eq!(cap_lines("short\nlines"), "short\nlines");
/// assert_eq!(cap_lines("a\u{1b}[2Jb"), "a\\u{1b}[2Jb");
/// ```
pub fn cap_lines(text: &str) -> String {
    let lines: Vec<String> = text
        .split('\n')
        .map(|line| {
            let count = line.chars().count();
            let visible = |c: char| {
                if c.is_control() && c != '\t' {
                    c.escape_unicode().to_string()
                } else {
                    c.to_string()
                }
            };
            let kept: String = line.chars().take(MAX_LINE).map(visible).collect();
            if count <= MAX_LINE {
                kept
            } else {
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
    fn unknown_names_get_a_suggestion() {
        assert_eq!(
            plain_message("unknown field `towrd`, expected `gains` or `toward`"),
            "unknown field `towrd`, expected `gains` or `toward` (did you mean `toward`?)"
        );
        assert_eq!(
            plain_message("unknown variant `postur`, expected one of `posture`, `manipulability`"),
            "unknown name `postur`, expected one of `posture`, `manipulability` (did you mean \
             `posture`?)"
        );
        assert!(!plain_message("unknown field `zzzz`, expected `a` or `b`").contains("mean"));
    }

    #[test]
    fn rust_words_become_toml_words() {
        assert_eq!(
            plain_message("invalid value: integer `-1`, expected u64"),
            "invalid value: integer `-1`, expected a whole number from 0 to 9223372036854775807"
        );
        assert_eq!(
            plain_message("invalid type: map, expected a sequence"),
            "invalid type: a table, expected an array"
        );
    }
}
