//! The part of an SRDF (MoveIt's Semantic Robot Description Format) that self-collision needs:
//! its `<disable_collisions link1=".." link2=".." reason=".."/>` entries.
//!
//! Groups, end effectors, virtual and passive joints, `<disable_default_collisions>` and
//! `<enable_collisions>` play no part here and are skipped.

use std::path::{Path, PathBuf};

use super::xml_depth::first_too_deep;
use crate::{KinematicsError, MAX_XML_DEPTH};

/// One `<disable_collisions>` entry of an SRDF.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DisabledPair {
    /// The `link1` attribute.
    pub link1: String,
    /// The `link2` attribute.
    pub link2: String,
    /// The `reason` attribute (`Adjacent`, `Never`, `Default`, ...; empty when absent).
    pub reason: String,
    /// 1-based line of the entry, for messages.
    pub line: u32,
}

/// The `<disable_collisions>` entries of an SRDF file.
///
/// ```
/// use nullspace_kinematics::SrdfDocument;
/// let srdf = r#"<robot name="r">
///   <group name="arm"><chain base_link="base" tip_link="tool"/></group>
///   <disable_collisions link1="base" link2="shoulder" reason="Adjacent"/>
/// </robot>"#;
/// let doc = SrdfDocument::parse(srdf, "r.srdf").unwrap();
/// assert_eq!(doc.disabled.len(), 1);
/// assert_eq!((doc.disabled[0].link2.as_str(), doc.disabled[0].line), ("shoulder", 3));
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SrdfDocument {
    /// The entries, in file order.
    pub disabled: Vec<DisabledPair>,
    /// Where it was read from (`<string>` for in-memory documents).
    pub path: PathBuf,
}

impl SrdfDocument {
    /// Reads and parses an SRDF file.
    pub fn read(path: impl AsRef<Path>) -> Result<Self, KinematicsError> {
        let path = path.as_ref();
        let text = crate::read_text(path, crate::MAX_TEXT_BYTES, "an SRDF")?;
        Self::parse(&text, path)
    }

    /// Parses SRDF text; `path` only names the source in errors. Malformed XML, a root other
    /// than `<robot>` and an entry without `link1` or `link2` are [`KinematicsError::Srdf`]
    /// errors with their line and column.
    pub fn parse(text: &str, path: impl AsRef<Path>) -> Result<Self, KinematicsError> {
        let path = path.as_ref().to_path_buf();
        let error = |pos: roxmltree::TextPos, message: String| KinematicsError::Srdf {
            path: path.clone(),
            line: pos.row,
            column: pos.col,
            message,
        };
        if let Some((line, column)) = first_too_deep(text.as_bytes(), MAX_XML_DEPTH) {
            return Err(KinematicsError::Srdf {
                path,
                line,
                column,
                message: format!(
                    "elements nest more than {MAX_XML_DEPTH} levels deep (the XML reader recurses \
                     once per level; real SRDFs nest fewer than 5)"
                ),
            });
        }
        let doc = roxmltree::Document::parse(text).map_err(|e| error(e.pos(), e.to_string()))?;
        let root = doc.root_element();
        if root.tag_name().name() != "robot" {
            return Err(error(
                doc.text_pos_at(root.range().start),
                format!(
                    "the root element is `<{}>`; an SRDF's is `<robot>`",
                    root.tag_name().name()
                ),
            ));
        }
        let mut disabled = Vec::new();
        for node in root
            .children()
            .filter(|n| n.is_element() && n.tag_name().name() == "disable_collisions")
        {
            let pos = doc.text_pos_at(node.range().start);
            let attribute = |name: &str| {
                node.attribute(name).map(str::to_string).ok_or_else(|| {
                    error(
                        pos,
                        format!("<disable_collisions> has no `{name}` attribute"),
                    )
                })
            };
            disabled.push(DisabledPair {
                link1: attribute("link1")?,
                link2: attribute("link2")?,
                reason: node.attribute("reason").unwrap_or_default().to_string(),
                line: pos.row,
            });
        }
        Ok(SrdfDocument { disabled, path })
    }
}
