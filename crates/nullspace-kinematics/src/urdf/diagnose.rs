//! Where urdf-rs's own messages do not say: urdf-rs reports a missing attribute or a bad
//! number as `custom: missing field `type`` or `custom: invalid float literal`, naming no
//! element and no line. When it refuses a document, this pass walks the XML against the
//! attributes urdf-rs requires and the numbers it reads, and names the first element at fault
//! with its line and column, and the link or joint it belongs to.

/// What an attribute must hold.
#[derive(Clone, Copy)]
enum Kind {
    /// Any text.
    Text,
    /// One number.
    Number,
    /// `n` numbers separated by spaces.
    Numbers(usize),
    /// A joint type.
    JointType,
}

/// An attribute of an element: its name, what it holds, whether urdf-rs requires it.
type Attribute = (&'static str, Kind, bool);

const JOINT_TYPES: [&str; 7] = [
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

/// The attributes urdf-rs reads on element `name` under `parent`.
fn attributes(parent: &str, name: &str) -> &'static [Attribute] {
    use Kind::*;
    match (parent, name) {
        ("robot", "link") => &[("name", Text, true)],
        ("robot", "joint") => &[("name", Text, true), ("type", JointType, true)],
        ("robot", "material") | ("visual", "material") => &[("name", Text, true)],
        ("joint", "parent") | ("joint", "child") => &[("link", Text, true)],
        ("joint", "axis") => &[("xyz", Numbers(3), true)],
        ("joint", "limit") => &[
            ("lower", Number, false),
            ("upper", Number, false),
            ("effort", Number, false),
            ("velocity", Number, true),
            ("acceleration", Number, false),
            ("deceleration", Number, false),
            ("jerk", Number, false),
        ],
        ("joint", "dynamics") => &[("damping", Number, false), ("friction", Number, false)],
        ("joint", "calibration") => &[("rising", Number, false), ("falling", Number, false)],
        ("joint", "mimic") => &[
            ("joint", Text, true),
            ("multiplier", Number, false),
            ("offset", Number, false),
        ],
        ("joint", "safety_controller") => &[
            ("soft_lower_limit", Number, false),
            ("soft_upper_limit", Number, false),
            ("k_position", Number, false),
            ("k_velocity", Number, true),
        ],
        ("joint" | "visual" | "collision" | "inertial", "origin") => {
            &[("xyz", Numbers(3), false), ("rpy", Numbers(3), false)]
        }
        ("inertial", "mass") => &[("value", Number, true)],
        ("inertial", "inertia") => &[
            ("ixx", Number, true),
            ("ixy", Number, true),
            ("ixz", Number, true),
            ("iyy", Number, true),
            ("iyz", Number, true),
            ("izz", Number, true),
        ],
        ("geometry", "box") => &[("size", Numbers(3), true)],
        ("geometry", "cylinder") | ("geometry", "capsule") => {
            &[("radius", Number, true), ("length", Number, true)]
        }
        ("geometry", "sphere") => &[("radius", Number, true)],
        ("geometry", "mesh") => &[("filename", Text, true), ("scale", Numbers(3), false)],
        ("material", "color") => &[("rgba", Numbers(4), true)],
        _ => &[],
    }
}

/// The child elements urdf-rs requires in element `name` under `parent`.
fn required_children(parent: &str, name: &str) -> &'static [&'static str] {
    match (parent, name) {
        ("robot", "joint") => &["parent", "child"],
        ("link", "inertial") => &["mass", "inertia"],
        ("link", "visual") | ("link", "collision") => &["geometry"],
        _ => &[],
    }
}

/// What is wrong with `value` for an attribute of kind `kind`, if anything.
fn problem(kind: Kind, value: &str) -> Option<String> {
    // As urdf-rs reads a vector: the words that are numbers, which must be `n`.
    let numbers = |n: usize| {
        let count = value
            .split_whitespace()
            .filter(|p| p.parse::<f64>().is_ok())
            .count();
        (count != n).then(|| format!("`{value}` holds {count} numbers, not {n}"))
    };
    match kind {
        Kind::Text => None,
        Kind::Number => value
            .trim()
            .parse::<f64>()
            .is_err()
            .then(|| format!("`{value}` is not a number")),
        Kind::Numbers(n) => numbers(n),
        Kind::JointType => (!JOINT_TYPES.contains(&value))
            .then(|| format!("`{value}` is not a joint type ({})", JOINT_TYPES.join(", "))),
    }
}

/// The first element at fault in `text`: its 1-based line and column and what is wrong.
pub(crate) fn diagnose(text: &str) -> Option<(u32, u32, String)> {
    let doc = roxmltree::Document::parse(text).ok()?;
    for node in doc.descendants().filter(|n| n.is_element()) {
        let name = node.tag_name().name();
        let parent = node.parent_element().map_or("", |p| p.tag_name().name());
        let at = || {
            let pos = doc.text_pos_at(node.range().start);
            (pos.row, pos.col)
        };
        let owner = owner(node);
        let element = if matches!(name, "link" | "joint") && parent == "robot" {
            owner.clone()
        } else {
            format!("{owner} <{name}>")
        };
        for &(attribute, kind, required) in attributes(parent, name) {
            match node.attribute(attribute) {
                None if required => {
                    let (line, column) = at();
                    let what = match kind {
                        Kind::JointType => format!(" (one of {})", JOINT_TYPES.join(", ")),
                        Kind::Numbers(n) => format!(" ({n} numbers)"),
                        Kind::Number => " (a number)".into(),
                        Kind::Text => String::new(),
                    };
                    return Some((
                        line,
                        column,
                        format!("{element} has no `{attribute}` attribute{what}"),
                    ));
                }
                None => {}
                Some(value) => {
                    if let Some(wrong) = problem(kind, value) {
                        let (line, column) = at();
                        return Some((line, column, format!("{element} `{attribute}`: {wrong}")));
                    }
                }
            }
        }
        for child in required_children(parent, name) {
            if !node.children().any(|c| c.has_tag_name(*child)) {
                let (line, column) = at();
                return Some((line, column, format!("{element} has no <{child}> element")));
            }
        }
    }
    None
}

/// `link `base`` or `joint `q1`` for the link or joint element `node` is in.
fn owner(node: roxmltree::Node<'_, '_>) -> String {
    node.ancestors()
        .find(|n| n.has_tag_name("link") || n.has_tag_name("joint"))
        .map(|n| {
            let kind = n.tag_name().name();
            match n.attribute("name") {
                Some(name) => format!("{kind} `{name}`"),
                None => format!("a {kind}"),
            }
        })
        .unwrap_or_else(|| "the robot".into())
}

#[cfg(test)]
mod tests {
    use super::diagnose;

    fn urdf(joint: &str) -> String {
        format!(
            "<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n  {joint}\n</robot>"
        )
    }

    #[test]
    fn names_the_element_the_line_and_what_is_wrong() {
        let cases = [
            (
                "<joint name=\"j\"><parent link=\"a\"/><child link=\"b\"/></joint>",
                "joint `j` has no `type` attribute (one of revolute",
            ),
            (
                "<joint name=\"j\" type=\"hinge\"><parent link=\"a\"/><child link=\"b\"/></joint>",
                "joint `j` `type`: `hinge` is not a joint type",
            ),
            (
                "<joint name=\"j\" type=\"fixed\">\n<origin xyz=\"0.2 zero 0\"/><parent link=\"a\"/><child link=\"b\"/></joint>",
                "joint `j` <origin> `xyz`: `0.2 zero 0` holds 2 numbers, not 3",
            ),
            (
                "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><limit lower=\"x\" velocity=\"1\"/></joint>",
                "joint `j` <limit> `lower`: `x` is not a number",
            ),
            (
                "<joint name=\"j\" type=\"fixed\"><child link=\"b\"/></joint>",
                "joint `j` has no <parent> element",
            ),
        ];
        for (joint, expected) in cases {
            let (line, _, message) = diagnose(&urdf(joint)).expect(joint);
            assert!(message.starts_with(expected), "{message}");
            assert!(line >= 4, "{line}");
        }
        let link = "<robot name=\"r\"><link name=\"a\"><collision><geometry><box size=\"1 1\"/></geometry></collision></link></robot>";
        let (_, _, message) = diagnose(link).unwrap();
        assert_eq!(
            message,
            "link `a` <box> `size`: `1 1` holds 2 numbers, not 3"
        );
        assert_eq!(diagnose(&urdf("")), None);
    }
}
