//! The depth guard of every XML reader besides the URDF's own scan (SRDF through roxmltree,
//! COLLADA through mesh-loader): both recurse once per nested element, so a document nested a
//! few hundred levels deep overflows a thread's stack and aborts the process.
//!
//! This pass only counts: it skips comments, CDATA sections, processing instructions,
//! declarations (with a DTD's internal subset) and quoted attribute values, and leaves every
//! other judgement of the text to the parser that follows.

/// Where the first element deeper than `max` levels starts: 1-based line and column (in bytes).
pub(crate) fn first_too_deep(text: &[u8], max: usize) -> Option<(u32, u32)> {
    let mut depth = 0usize;
    let mut line = 1u32;
    let mut line_start = 0usize;
    let mut i = 0usize;
    // Advances past the first occurrence of `end` at or after `from`, counting lines.
    let skip_to = |from: usize, end: &[u8], line: &mut u32, line_start: &mut usize| {
        let mut j = from;
        while j < text.len() {
            if text[j..].starts_with(end) {
                return j + end.len();
            }
            if text[j] == b'\n' {
                *line += 1;
                *line_start = j + 1;
            }
            j += 1;
        }
        text.len()
    };
    while i < text.len() {
        match text[i] {
            b'\n' => {
                line += 1;
                line_start = i + 1;
                i += 1;
            }
            b'<' => {
                let rest = &text[i..];
                if rest.starts_with(b"<!--") {
                    i = skip_to(i + 4, b"-->", &mut line, &mut line_start);
                } else if rest.starts_with(b"<![CDATA[") {
                    i = skip_to(i + 9, b"]]>", &mut line, &mut line_start);
                } else if rest.starts_with(b"<?") {
                    i = skip_to(i + 2, b"?>", &mut line, &mut line_start);
                } else if rest.starts_with(b"<!") {
                    i = skip_declaration(text, i + 2, &mut line, &mut line_start);
                } else {
                    let at = (line, (i - line_start + 1) as u32);
                    let closing = rest.get(1) == Some(&b'/');
                    let (end, self_closing) = skip_tag(text, i + 1, &mut line, &mut line_start);
                    if closing {
                        depth = depth.saturating_sub(1);
                    } else if !self_closing {
                        depth += 1;
                        if depth > max {
                            return Some(at);
                        }
                    }
                    i = end;
                }
            }
            _ => i += 1,
        }
    }
    None
}

/// Past the `>` that ends a tag begun before `from`; whether it was `/>`.
fn skip_tag(text: &[u8], from: usize, line: &mut u32, line_start: &mut usize) -> (usize, bool) {
    let mut quote = None;
    let mut j = from;
    while j < text.len() {
        let c = text[j];
        if c == b'\n' {
            *line += 1;
            *line_start = j + 1;
        }
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None if c == b'"' || c == b'\'' => quote = Some(c),
            None if c == b'>' => return (j + 1, j > from && text[j - 1] == b'/'),
            None => {}
        }
        j += 1;
    }
    (text.len(), false)
}

/// Past a `<!DOCTYPE ...>` or other declaration begun before `from`, with its `[...]` subset.
fn skip_declaration(text: &[u8], from: usize, line: &mut u32, line_start: &mut usize) -> usize {
    let mut brackets = 0usize;
    let mut quote = None;
    let mut j = from;
    while j < text.len() {
        let c = text[j];
        if c == b'\n' {
            *line += 1;
            *line_start = j + 1;
        }
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None if c == b'"' || c == b'\'' => quote = Some(c),
            None if c == b'[' => brackets += 1,
            None if c == b']' => brackets = brackets.saturating_sub(1),
            None if c == b'>' && brackets == 0 => return j + 1,
            None => {}
        }
        j += 1;
    }
    text.len()
}

#[cfg(test)]
mod tests {
    use super::first_too_deep;

    #[test]
    fn counts_elements_only() {
        let nested = |n: usize| format!("{}{}", "<a>".repeat(n), "</a>".repeat(n));
        assert_eq!(first_too_deep(nested(3).as_bytes(), 3), None);
        assert_eq!(first_too_deep(nested(4).as_bytes(), 3), Some((1, 10)));
        // Self-closing tags, comments, CDATA, instructions, a DTD subset and quoted `>` and
        // `<` do not nest.
        let flat = "<?xml version=\"1.0\"?>\n<!DOCTYPE r [ <!ENTITY e \"<a>\"> ]>\n\
                    <r><b x=\"<c>\" y='>'/><!-- <d><d><d> --><![CDATA[<e><e>]]><f/></r>";
        assert_eq!(first_too_deep(flat.as_bytes(), 1), None);
        assert_eq!(
            first_too_deep(b"<r>\n  <s>\n    <t/></s></r>", 1),
            Some((2, 3))
        );
        // Unbalanced or truncated text is the parser's to judge.
        assert_eq!(first_too_deep(b"</a></a><b", 1), None);
    }
}
