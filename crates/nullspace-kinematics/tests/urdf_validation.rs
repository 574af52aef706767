//! URDFs that parse as XML but are wrong (or are not XML at all) are refused with an error that
//! names the file and the position, link or joint at fault.

use nullspace_kinematics::{
    BaseKind, KinematicsError, MAX_XML_DEPTH, Robot, RobotManifest, UrdfDocument, XmlProblem,
};

const AKASHA: &str = include_str!("../../../robots/akasha/akasha.urdf");

fn parse(text: &str) -> Result<UrdfDocument, KinematicsError> {
    UrdfDocument::parse(text, "r.urdf")
}

/// AKASHA's URDF with `from` replaced by `to` (which must occur).
fn akasha_with(from: &str, to: &str) -> String {
    assert!(AKASHA.contains(from), "akasha.urdf has no {from:?}");
    AKASHA.replacen(from, to, 1)
}

fn akasha_robot(text: &str, base: BaseKind) -> Result<Robot, KinematicsError> {
    Robot::from_urdf(&parse(text)?, "base_link", "tool", base)
}

fn xml_issue(result: Result<UrdfDocument, KinematicsError>) -> (u32, u32, XmlProblem) {
    match result {
        Err(KinematicsError::Xml {
            line,
            column,
            problem,
            ..
        }) => (line, column, problem),
        other => panic!("expected an XML error, got {other:?}"),
    }
}

/// `depth` nested unknown elements inside AKASHA's base link.
fn nested(depth: usize) -> String {
    let inner = format!("{}{}", "<u>".repeat(depth), "</u>".repeat(depth));
    akasha_with(
        "<link name=\"arm_base\"/>",
        &format!("<link name=\"arm_base\">{inner}</link>"),
    )
}

#[test]
fn over_deep_documents_are_refused_before_the_parser_recurses() {
    // 30,000 levels used to overflow the stack inside urdf-rs and abort the process.
    let (line, column, problem) = xml_issue(parse(&nested(30_000)));
    assert_eq!(problem, XmlProblem::TooDeep { max: MAX_XML_DEPTH });
    let line_text = AKASHA.lines().nth(line as usize - 1).unwrap();
    assert!(line_text.contains("arm_base"), "line {line}: {line_text}");
    // <robot> and <link> are two levels; the limit is crossed at the (MAX - 1)th <u>.
    let expected = line_text.find("<link").unwrap() + "<link name=\"arm_base\">".len();
    assert_eq!(column as usize, expected + 1 + 3 * (MAX_XML_DEPTH - 2));
    let message = KinematicsError::Xml {
        path: "r.urdf".into(),
        line,
        column,
        problem,
    }
    .to_string();
    assert!(
        message.contains("r.urdf") && message.contains("line"),
        "{message}"
    );

    // Exactly the limit parses, on a thread with the default 2 MiB stack, in a debug build.
    let text = nested(MAX_XML_DEPTH - 2);
    let parsed = std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(move || parse(&text).map(|doc| doc.robot.links.len()))
        .unwrap()
        .join()
        .unwrap();
    assert_eq!(parsed.unwrap(), 6);
}

#[test]
fn markup_inside_comments_cdata_instructions_and_attributes_does_not_nest() {
    let deep = "<u>".repeat(2 * MAX_XML_DEPTH);
    let text = akasha_with(
        "<link name=\"arm_base\"/>",
        &format!(
            "<!-- {deep} --><?pi {deep} ?><link name=\"arm_base\"><![CDATA[{deep}]]><u a=\"{deep}\" b='>'/></link>"
        ),
    );
    assert_eq!(parse(&text).unwrap().robot.links.len(), 6);
    let text = format!(
        "<!DOCTYPE robot>\n{}",
        AKASHA.replace("<?xml version=\"1.0\"?>", "")
    );
    assert!(parse(&text).is_ok());
}

#[test]
fn a_second_root_element_is_refused_with_its_position() {
    let text = format!("{AKASHA}\n<robot name=\"other\"/>\n");
    let (line, column, problem) = xml_issue(parse(&text));
    assert_eq!(
        problem,
        XmlProblem::SecondRoot {
            name: "robot".into(),
            root: "robot".into()
        }
    );
    // akasha.urdf ends with a newline, then one blank line.
    assert_eq!((line as usize, column), (AKASHA.lines().count() + 2, 1));
    // Comments and white space after the root stay allowed.
    assert!(parse(&format!("{AKASHA}\n<!-- end -->\n\n")).is_ok());
}

#[test]
fn unbalanced_tags_and_syntax_errors_give_line_and_column() {
    let last_line = AKASHA.lines().count() as u32;
    let (line, column, problem) = xml_issue(parse(&akasha_with("</robot>", "</robt>")));
    assert_eq!((line, column), (last_line, 1));
    assert!(
        matches!(&problem, XmlProblem::MismatchedEnd { found, expected, line: 5, .. } if found == "robt" && expected == "robot"),
        "{problem:?}"
    );

    let truncated = &AKASHA[..AKASHA.find("<joint name=\"q2\"").unwrap() + 30];
    let (line, _, problem) = xml_issue(parse(truncated));
    assert!(
        matches!(problem, XmlProblem::Unterminated { .. }),
        "{problem:?}"
    );
    assert!(
        AKASHA
            .lines()
            .nth(line as usize - 1)
            .unwrap()
            .contains("q2")
    );

    let unclosed = AKASHA.replace("</robot>", "");
    let (line, column, problem) = xml_issue(parse(&unclosed));
    assert_eq!(
        (line, column, problem),
        (
            5,
            1,
            XmlProblem::Unclosed {
                name: "robot".into()
            }
        )
    );

    let (line, column, problem) =
        xml_issue(parse("<robot name=\"r\">\n  <link name=a/>\n</robot>"));
    assert_eq!((line, column), (2, 14));
    assert!(
        matches!(problem, XmlProblem::Syntax(m) if m.contains("quote") || m.contains("enclosed"))
    );

    assert_eq!(xml_issue(parse("   ")).2, XmlProblem::NoRoot);
    assert!(matches!(
        xml_issue(parse("<robot></robot></link>")).2,
        XmlProblem::UnexpectedEnd { .. }
    ));
}

#[test]
fn long_bracket_runs_in_cdata_are_refused_instead_of_panicking_the_xml_library() {
    // RustyXML counts `]` in a u8: 256 in a row overflowed it (a panic in debug builds).
    let text = akasha_with(
        "<link name=\"arm_base\"/>",
        &format!(
            "<link name=\"arm_base\"><![CDATA[{}]]></link>",
            "]".repeat(300)
        ),
    );
    let (_, _, problem) = xml_issue(parse(&text));
    assert!(matches!(problem, XmlProblem::Syntax(m) if m.contains("CDATA")));
}

#[test]
fn duplicate_link_and_joint_names_are_refused() {
    let text = akasha_with(
        "<link name=\"tool\"/>",
        "<link name=\"tool\"/><link name=\"tool\"/>",
    );
    let err = parse(&text).unwrap_err();
    assert!(
        matches!(&err, KinematicsError::DuplicateName { kind: "link", name, .. } if name == "tool"),
        "{err}"
    );
    assert!(err.to_string().contains("r.urdf"), "{err}");
    // Two joints named q2 on the chain: two coordinates with one name.
    let text = akasha_with("<joint name=\"q3\"", "<joint name=\"q2\"");
    let err = parse(&text).unwrap_err();
    assert!(
        matches!(&err, KinematicsError::DuplicateName { kind: "joint", name, .. } if name == "q2"),
        "{err}"
    );
    // Anywhere in the tree, not only on the chain.
    let text = akasha_with(
        "</robot>",
        "<link name=\"aux\"/><joint name=\"q1\" type=\"fixed\"><parent link=\"tool\"/><child link=\"aux\"/></joint></robot>",
    );
    assert!(matches!(
        parse(&text),
        Err(KinematicsError::DuplicateName { kind: "joint", .. })
    ));
}

#[test]
fn joints_named_like_base_coordinates_or_inputs_are_refused() {
    for (joint, base, what) in [
        ("x", BaseKind::Unicycle, "coordinate"),
        ("psi", BaseKind::Omnidirectional, "coordinate"),
        ("u", BaseKind::Unicycle, "input"),
        ("w", BaseKind::Omnidirectional, "input"),
        ("vy", BaseKind::Omnidirectional, "input"),
    ] {
        let text = akasha_with("<joint name=\"q2\"", &format!("<joint name=\"{joint}\""));
        let err = akasha_robot(&text, base).unwrap_err();
        assert!(
            matches!(&err, KinematicsError::ReservedJointName { joint: j, what: w, .. } if j == joint && *w == what),
            "{joint} on {base}: {err}"
        );
        assert!(err.to_string().contains("r.urdf"), "{err}");
        // On a fixed base there are no base names to collide with.
        assert!(akasha_robot(&text, BaseKind::Fixed).is_ok());
    }
    // `vx` is no unicycle name.
    let text = akasha_with("<joint name=\"q2\"", "<joint name=\"vx\"");
    assert!(akasha_robot(&text, BaseKind::Unicycle).is_ok());
}

#[test]
fn undeclared_links_are_named_with_a_suggestion() {
    let text = akasha_with(
        "<parent link=\"upper_arm\"/>",
        "<parent link=\"uper_arm\"/>",
    );
    let err = parse(&text).unwrap_err();
    match &err {
        KinematicsError::UndeclaredLink {
            joint,
            role,
            link,
            suggestion,
            ..
        } => {
            assert_eq!(
                (joint.as_str(), *role, link.as_str()),
                ("q3", "parent", "uper_arm")
            );
            assert_eq!(suggestion.as_deref(), Some("upper_arm"));
        }
        other => panic!("{other:?}"),
    }
    assert!(
        err.to_string().contains("did you mean `upper_arm`"),
        "{err}"
    );
    // A child link used on the chain but never declared.
    let text = akasha_with("<link name=\"forearm\">", "<link name=\"elbow_cover\">");
    let err = parse(&text).unwrap_err();
    assert!(
        matches!(&err, KinematicsError::UndeclaredLink { role: "child", link, .. } if link == "forearm"),
        "{err}"
    );
}

#[test]
fn the_links_must_form_one_tree() {
    // A loop closed through the base link: it has a parent, yet the chain walk from the tip
    // reaches it and used to accept the robot.
    let text = akasha_with(
        "</robot>",
        "<joint name=\"loop\" type=\"fixed\"><parent link=\"tool\"/><child link=\"base_link\"/></joint></robot>",
    );
    let err = parse(&text).unwrap_err();
    assert!(
        matches!(err, KinematicsError::MalformedTree { .. }),
        "{err}"
    );
    let message = err.to_string();
    assert!(
        message.contains("loop") && message.contains("`base_link`"),
        "{message}"
    );
    // A link that is its own parent.
    let text = akasha_with(
        "</robot>",
        "<link name=\"spin\"/><joint name=\"self\" type=\"fixed\"><parent link=\"spin\"/><child link=\"spin\"/></joint></robot>",
    );
    assert!(parse(&text).unwrap_err().to_string().contains("`self`"));
    // Two separate trees.
    let text = akasha_with("</robot>", "<link name=\"stray\"/></robot>");
    let message = parse(&text).unwrap_err().to_string();
    assert!(
        message.contains("several root links") && message.contains("stray"),
        "{message}"
    );
    // Two parents.
    let text = akasha_with(
        "</robot>",
        "<joint name=\"again\" type=\"fixed\"><parent link=\"base_link\"/><child link=\"tool\"/></joint></robot>",
    );
    assert!(
        parse(&text)
            .unwrap_err()
            .to_string()
            .contains("child of two joints")
    );
    assert!(parse("<robot name=\"empty\"/>").is_err());
}

#[test]
fn infinite_joint_limits_are_refused_unless_they_mean_an_omitted_bound() {
    let limit = "<limit lower=\"-0.35\" upper=\"2.8\" velocity=\"1.5\" effort=\"10\"/>";
    for (replacement, field) in [
        (
            "<limit lower=\"inf\" upper=\"inf\" velocity=\"1.5\" effort=\"10\"/>",
            "limit lower",
        ),
        (
            "<limit lower=\"-inf\" upper=\"1\" velocity=\"1.5\" effort=\"10\"/>",
            "limit lower",
        ),
        (
            "<limit lower=\"-1\" upper=\"1e999\" velocity=\"1.5\" effort=\"10\"/>",
            "limit upper",
        ),
    ] {
        let err = akasha_robot(&akasha_with(limit, replacement), BaseKind::Unicycle).unwrap_err();
        let message = err.to_string();
        assert!(
            matches!(err, KinematicsError::InvalidValue { .. })
                && message.contains("joint `q2`")
                && message.contains(field)
                && message.contains("continuous"),
            "{replacement}: {message}"
        );
    }
    // URDF 1.2 reads omitted bounds as infinite: that is "unlimited", not an error...
    let v12 = |text: String| {
        text.replace(
            "<robot name=\"akasha\">",
            "<robot name=\"akasha\" version=\"1.2\">",
        )
    };
    let robot = akasha_robot(
        &v12(akasha_with(
            limit,
            "<limit upper=\"2.8\" velocity=\"1.5\" effort=\"10\"/>",
        )),
        BaseKind::Unicycle,
    )
    .unwrap();
    let q2 = &robot.chain().joints[1];
    assert_eq!((q2.lower, q2.upper), (f64::NEG_INFINITY, 2.8));
    // ...but a range at infinity still is.
    let both = "<limit lower=\"inf\" upper=\"inf\" velocity=\"1.5\" effort=\"10\"/>";
    assert!(akasha_robot(&v12(akasha_with(limit, both)), BaseKind::Unicycle).is_err());
    // Continuous joints ignore their range.
    let text = akasha_with(
        "<joint name=\"q2\" type=\"revolute\">",
        "<joint name=\"q2\" type=\"continuous\">",
    );
    let text = text.replacen(limit, both, 1);
    assert!(akasha_robot(&text, BaseKind::Unicycle).is_ok());
}

#[test]
fn manifests_load_the_validated_urdf() {
    // The manifest path goes through the same checks (a loop through the manifest's base link).
    let dir = tempfile_dir("loop");
    let text = akasha_with(
        "</robot>",
        "<joint name=\"loop\" type=\"fixed\"><parent link=\"forearm\"/><child link=\"base_link\"/></joint></robot>",
    );
    std::fs::write(dir.join("akasha.urdf"), text).unwrap();
    std::fs::write(
        dir.join("robot.toml"),
        "urdf = \"akasha.urdf\"\ntip_link = \"tool\"\n[base]\nkind = \"unicycle\"\nlink = \"base_link\"\n",
    )
    .unwrap();
    assert!(RobotManifest::read(dir.join("robot.toml")).is_ok());
    let err = Robot::from_manifest(dir.join("robot.toml")).unwrap_err();
    assert!(err.to_string().contains("loop"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

fn tempfile_dir(tag: &str) -> std::path::PathBuf {
    let dir =
        std::env::temp_dir().join(format!("nullspace-validation-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
