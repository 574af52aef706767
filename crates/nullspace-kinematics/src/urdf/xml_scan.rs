//! A cheap pass over URDF text before the XML library sees it.
//!
//! urdf-rs builds a RustyXML tree and then walks it recursively, so a document nested a few
//! thousand levels deep overflows the stack and aborts the process; RustyXML also reports
//! mis-nested tags without a position and silently ignores everything after the first root
//! element. This scan follows RustyXML's own tokenizer state for state (so it sees exactly the
//! elements the parser would build, and reports the tokenizer's errors at the same line and
//! column), keeps only a stack of open element names, and stops at the first problem.

use super::XmlProblem;

/// The deepest element nesting accepted in a URDF.
///
/// Real URDFs nest fewer than 10 levels. Measured on this project's dev profile: urdf-rs 0.10
/// overflows a 2 MiB thread stack (the default for test threads and spawned threads) at about 1250
/// levels, about 1.7 KiB of stack per level. 100 levels need about 170 KiB, a tenth of that
/// stack, which leaves room for callers that are themselves deep in their own stack.
pub const MAX_XML_DEPTH: usize = 100;

/// The longest run of `]` RustyXML can count inside a CDATA section: it keeps the run in a
/// `u8`, which overflows (a panic in debug builds) at 256.
const MAX_CDATA_BRACKETS: u32 = 250;

/// A problem found by [`scan`], at a 1-based line and column (counted in characters, as
/// RustyXML counts them).
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct XmlIssue {
    pub line: u32,
    pub column: u32,
    pub problem: XmlProblem,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum State {
    Outside,
    TagOpened,
    Instruction { question_mark: bool },
    TagName,
    CloseTagName,
    InTag,
    AttrName { space: bool },
    ExpectDelimiter,
    AttrValue(char),
    ExpectClose,
    ExpectSpaceOrClose,
    Exclamation,
    CdataOpening(u8),
    Cdata(u32),
    CommentOpening,
    Comment(u8),
    CommentEnd,
    Doctype(u8),
}

#[derive(Clone, Copy)]
struct Position {
    line: u32,
    column: u32,
}

struct Open<'a> {
    name: &'a str,
    at: Position,
}

struct Scanner<'a> {
    text: &'a str,
    max_depth: usize,
    open: Vec<Open<'a>>,
    root: Option<&'a str>,
    /// Where the construct being read (tag, comment, ...) started: its `<`.
    start: Position,
    /// Byte offset where the current tag name starts.
    name_start: usize,
    /// The name of a start tag whose attributes are being read.
    pending: &'a str,
}

/// Checks nesting depth, tag balance, the single root element and the tokenizer rules of
/// `text`; the first problem found is returned with its position.
pub(crate) fn scan(text: &str, max_depth: usize) -> Result<(), XmlIssue> {
    let mut scanner = Scanner {
        text,
        max_depth,
        open: Vec::new(),
        root: None,
        start: Position { line: 1, column: 0 },
        name_start: 0,
        pending: "",
    };
    let mut state = State::Outside;
    let mut at = Position { line: 1, column: 0 };
    for (index, c) in text.char_indices() {
        if c == '\n' {
            at.line += 1;
            at.column = 0;
        } else {
            at.column += 1;
        }
        state = scanner.step(state, index, c, at)?;
    }
    scanner.finish(state, at)
}

fn is_space(c: char) -> bool {
    matches!(c, ' ' | '\t' | '\r' | '\n')
}

fn issue(at: Position, problem: XmlProblem) -> XmlIssue {
    XmlIssue {
        line: at.line,
        column: at.column,
        problem,
    }
}

impl<'a> Scanner<'a> {
    /// One character: the next state. Tokenizer errors are reported at this character, as
    /// RustyXML reports them; element errors at the `<` of their tag.
    fn step(
        &mut self,
        state: State,
        index: usize,
        c: char,
        at: Position,
    ) -> Result<State, XmlIssue> {
        let after = index + c.len_utf8();
        let syntax = |message: &'static str| issue(at, XmlProblem::Syntax(message));
        Ok(match state {
            State::Outside if c == '<' => {
                self.start = at;
                State::TagOpened
            }
            State::Outside => State::Outside,
            State::TagOpened => match c {
                '?' => State::Instruction {
                    question_mark: false,
                },
                '!' => State::Exclamation,
                '/' => {
                    self.name_start = after;
                    State::CloseTagName
                }
                // RustyXML takes any other character, even `>`, as the first of the name.
                _ => {
                    self.name_start = index;
                    State::TagName
                }
            },
            State::Instruction { question_mark } => match c {
                '>' if question_mark => State::Outside,
                _ => State::Instruction {
                    question_mark: question_mark || c == '?',
                },
            },
            State::TagName => match c {
                '/' | '>' => {
                    self.pending = &self.text[self.name_start..index];
                    self.start_element()?;
                    if c == '/' {
                        State::ExpectClose
                    } else {
                        State::Outside
                    }
                }
                _ if is_space(c) => {
                    self.pending = &self.text[self.name_start..index];
                    State::InTag
                }
                _ => State::TagName,
            },
            State::InTag => match c {
                '/' | '>' => {
                    self.start_element()?;
                    if c == '/' {
                        State::ExpectClose
                    } else {
                        State::Outside
                    }
                }
                _ if is_space(c) => State::InTag,
                _ => State::AttrName { space: false },
            },
            State::AttrName { space } => match c {
                '=' => State::ExpectDelimiter,
                _ if is_space(c) => State::AttrName { space: true },
                _ if space => {
                    return Err(syntax(
                        "a space inside an attribute name, or an attribute without `=\"value\"`",
                    ));
                }
                _ => State::AttrName { space },
            },
            State::ExpectDelimiter => match c {
                '"' | '\'' => State::AttrValue(c),
                _ if is_space(c) => State::ExpectDelimiter,
                _ => return Err(syntax("attribute value not enclosed in ' or \"")),
            },
            State::AttrValue(quote) if c == quote => State::InTag,
            State::AttrValue(quote) => State::AttrValue(quote),
            State::ExpectClose => match c {
                '>' => {
                    self.end_element(self.pending)?;
                    State::Outside
                }
                _ => return Err(syntax("expected `>` after `/` to close the tag")),
            },
            State::CloseTagName => match c {
                '>' => {
                    self.end_element(&self.text[self.name_start..index])?;
                    State::Outside
                }
                _ if is_space(c) => {
                    self.end_element(&self.text[self.name_start..index])?;
                    State::ExpectSpaceOrClose
                }
                _ => State::CloseTagName,
            },
            State::ExpectSpaceOrClose => match c {
                '>' => State::Outside,
                _ if is_space(c) => State::ExpectSpaceOrClose,
                _ => return Err(syntax("expected `>` to close the end tag")),
            },
            State::Exclamation => match c {
                '-' => State::CommentOpening,
                '[' => State::CdataOpening(0),
                'D' => State::Doctype(0),
                _ => {
                    return Err(syntax(
                        "`<!` must open a comment `<!--`, a `<![CDATA[` section or a `<!DOCTYPE`",
                    ));
                }
            },
            State::CdataOpening(matched) => {
                if Some(c) != "CDATA[".chars().nth(matched as usize) {
                    return Err(syntax("invalid CDATA opening (expected `<![CDATA[`)"));
                }
                if matched == 5 {
                    State::Cdata(0)
                } else {
                    State::CdataOpening(matched + 1)
                }
            }
            State::Cdata(brackets) => match c {
                ']' if brackets >= MAX_CDATA_BRACKETS => {
                    return Err(syntax(
                        "more than 250 `]` in a row inside a CDATA section (the XML library cannot count them)",
                    ));
                }
                ']' => State::Cdata(brackets + 1),
                '>' if brackets >= 2 => State::Outside,
                _ => State::Cdata(0),
            },
            State::CommentOpening => match c {
                '-' => State::Comment(0),
                _ => return Err(syntax("expected `<!--` to open a comment")),
            },
            State::Comment(dashes) => match c {
                '-' if dashes == 1 => State::CommentEnd,
                '-' => State::Comment(1),
                _ => State::Comment(0),
            },
            State::CommentEnd => match c {
                '>' => State::Outside,
                _ => return Err(syntax("`--` inside a comment (only `-->` may contain it)")),
            },
            State::Doctype(matched @ 0..=5) => {
                if Some(c) != "OCTYPE".chars().nth(matched as usize) {
                    return Err(syntax("invalid DOCTYPE"));
                }
                State::Doctype(matched + 1)
            }
            State::Doctype(6) if is_space(c) => State::Doctype(7),
            State::Doctype(6) => return Err(syntax("invalid DOCTYPE")),
            // RustyXML ends a DOCTYPE at its first `>` (it has no internal subset).
            State::Doctype(_) if c == '>' => State::Outside,
            State::Doctype(matched) => State::Doctype(matched),
        })
    }

    fn start_element(&mut self) -> Result<(), XmlIssue> {
        if self.open.is_empty()
            && let Some(root) = self.root
        {
            return Err(issue(
                self.start,
                XmlProblem::SecondRoot {
                    name: self.pending.to_string(),
                    root: root.to_string(),
                },
            ));
        }
        self.open.push(Open {
            name: self.pending,
            at: self.start,
        });
        if self.open.len() > self.max_depth {
            return Err(issue(
                self.start,
                XmlProblem::TooDeep {
                    max: self.max_depth,
                },
            ));
        }
        Ok(())
    }

    fn end_element(&mut self, name: &'a str) -> Result<(), XmlIssue> {
        let Some(open) = self.open.pop() else {
            return Err(issue(
                self.start,
                XmlProblem::UnexpectedEnd {
                    name: name.to_string(),
                },
            ));
        };
        if open.name != name {
            return Err(issue(
                self.start,
                XmlProblem::MismatchedEnd {
                    found: name.to_string(),
                    expected: open.name.to_string(),
                    line: open.at.line,
                    column: open.at.column,
                },
            ));
        }
        if self.open.is_empty() {
            self.root = Some(open.name);
        }
        Ok(())
    }

    fn finish(&self, state: State, end: Position) -> Result<(), XmlIssue> {
        let what = match state {
            State::Outside => None,
            State::Instruction { .. } => Some("a processing instruction `<?`"),
            State::Exclamation | State::CommentOpening | State::Comment(_) | State::CommentEnd => {
                Some("a comment")
            }
            State::CdataOpening(_) | State::Cdata(_) => Some("a CDATA section"),
            State::Doctype(_) => Some("a DOCTYPE"),
            _ => Some("a tag"),
        };
        if let Some(what) = what {
            return Err(issue(self.start, XmlProblem::Unterminated { what }));
        }
        if let Some(open) = self.open.last() {
            let name = open.name.to_string();
            return Err(issue(open.at, XmlProblem::Unclosed { name }));
        }
        if self.root.is_none() {
            return Err(issue(end, XmlProblem::NoRoot));
        }
        Ok(())
    }
}
