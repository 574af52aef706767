//! URDFs that are wrong are refused through the binary: over-deep and malformed XML with line
//! and column, link graphs that are not one tree, duplicate and reserved names; and a
//! non-finite preferred velocity names its objective.

mod case;

use case::{Case, assert_mentions};
#[test]
fn over_deep_and_malformed_xml_give_line_and_column() {
    // 30,000 nested unknown elements used to overflow the stack inside the XML library.
    let case = Case::new();
    let deep = format!("{}{}", "<u>".repeat(30_000), "</u>".repeat(30_000));
    case.edit(
        "akasha.urdf",
        "<link name=\"arm_base\"/>",
        &format!("<link name=\"arm_base\">{deep}</link>"),
    );
    assert_mentions(
        &case.fails(&["check", "robot.toml"]),
        &["akasha.urdf", "line 25, column 319", "more than 100 levels"],
    );
    let case = Case::new();
    case.edit(
        "akasha.urdf",
        "</robot>",
        "</robot>\n<robot name=\"second\"/>",
    );
    assert_mentions(
        &case.run_fails(),
        &["akasha.urdf", "line 92, column 1", "second root element"],
    );
    let case = Case::new();
    case.edit("akasha.urdf", "</robot>", "</robt>");
    assert_mentions(
        &case.fails(&["inspect", "robot.toml", "--json"]),
        &[
            "line 91, column 1",
            "`</robt>` closes `<robot>`",
            "line 5, column 1",
        ],
    );
}

#[test]
fn urdf_trees_that_are_wrong_are_refused() {
    let refused = [
        // duplicate link names
        (
            "<link name=\"tool\"/>",
            "<link name=\"tool\"/><link name=\"tool\"/>",
            vec!["two links are named `tool`"],
        ),
        // duplicate joint names on the chain: q2, q2
        (
            "<joint name=\"q3\"",
            "<joint name=\"q2\"",
            vec!["two joints are named `q2`"],
        ),
        // a joint named like a coordinate of the unicycle base
        (
            "<joint name=\"q2\"",
            "<joint name=\"x\"",
            vec!["joint `x`", "unicycle base coordinate"],
        ),
        // a misspelt parent link
        (
            "<parent link=\"upper_arm\"/>",
            "<parent link=\"uper_arm\"/>",
            vec![
                "joint `q3`",
                "parent link `uper_arm`",
                "did you mean `upper_arm`",
            ],
        ),
        // an undeclared link used on the chain
        (
            "<link name=\"forearm\">",
            "<link name=\"elbow\">",
            vec!["joint `q3`", "child link `forearm`", "not declared"],
        ),
        // a loop closed through the base link named in the manifest
        (
            "</robot>",
            "<joint name=\"loop\" type=\"fixed\"><parent link=\"tool\"/><child link=\"base_link\"/></joint></robot>",
            vec!["`loop`", "`base_link`", "loop"],
        ),
        // lower = upper = inf
        (
            "<limit lower=\"-0.35\" upper=\"2.8\"",
            "<limit lower=\"inf\" upper=\"inf\"",
            vec!["joint `q2`", "limit lower", "continuous joint"],
        ),
    ];
    for (from, to, needles) in refused {
        let case = Case::new();
        case.edit("akasha.urdf", from, to);
        let mut expected = vec!["akasha.urdf"];
        expected.extend(needles);
        assert_mentions(&case.fails(&["check", "robot.toml"]), &expected);
        assert_mentions(&case.run_fails(), &expected);
    }
    // Bare URDFs through inspect: a fixed base has no base names, but the tree is still checked.
    let case = Case::new();
    case.edit("akasha.urdf", "<joint name=\"q3\"", "<joint name=\"q2\"");
    assert_mentions(
        &case.fails(&["inspect", "akasha.urdf", "--tip", "tool", "--json"]),
        &["akasha.urdf", "two joints are named `q2`"],
    );
}

#[test]
fn a_preferred_velocity_that_would_overflow_is_refused_at_its_field() {
    // A posture target of 1e308 once overflowed v0 in the first step; every scenario number is
    // now bounded when the file is read, at the field.
    let case = Case::new();
    case.edit("experiment1.toml", "weight = 1.0", "weight = 10.0");
    case.edit("experiment1.toml", "q2 = 1.22", "q2 = 1e308");
    assert_mentions(
        &case.run_fails(),
        &[
            "experiment1.toml",
            "field `objectives[0].targets.q2`",
            "is 1e308",
        ],
    );
}
