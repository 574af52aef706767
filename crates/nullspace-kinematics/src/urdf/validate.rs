//! What a parsed URDF must be before any chain is taken from it: uniquely named links and
//! joints, joints between declared links, and one tree of links (one root, no cycle).
//!
//! urdf-rs checks none of this, and a chain walk only sees the joints above its tip, so a
//! duplicate name or a loop elsewhere (even one closed through the base link) would otherwise
//! load and silently pick one of two meanings.

use std::collections::{HashMap, HashSet};

use super::UrdfDocument;
use crate::KinematicsError;

/// Checks names, link references and the tree shape of `doc`.
pub(super) fn validate(doc: &UrdfDocument) -> Result<(), KinematicsError> {
    let robot = &doc.robot;
    let duplicate = |kind, name: &str| KinematicsError::DuplicateName {
        path: doc.path.clone(),
        kind,
        name: name.to_string(),
    };
    let mut links = HashSet::new();
    for link in &robot.links {
        if !links.insert(link.name.as_str()) {
            return Err(duplicate("link", &link.name));
        }
    }
    let mut joints = HashSet::new();
    for joint in &robot.joints {
        if !joints.insert(joint.name.as_str()) {
            return Err(duplicate("joint", &joint.name));
        }
    }
    if links.is_empty() {
        return Err(doc.malformed("the URDF declares no <link>".into()));
    }

    let mut parent_of: HashMap<&str, (&str, &str)> = HashMap::new();
    for joint in &robot.joints {
        for (role, link) in [("parent", &joint.parent.link), ("child", &joint.child.link)] {
            if !links.contains(link.as_str()) {
                return Err(KinematicsError::UndeclaredLink {
                    path: doc.path.clone(),
                    joint: joint.name.clone(),
                    role,
                    link: link.clone(),
                    suggestion: closest(link, robot.links.iter().map(|l| l.name.as_str())),
                });
            }
        }
        let entry = (joint.name.as_str(), joint.parent.link.as_str());
        if let Some((other, _)) = parent_of.insert(&joint.child.link, entry) {
            return Err(doc.malformed(format!(
                "link `{}` is the child of two joints, `{other}` and `{}`; a URDF is a tree",
                joint.child.link, joint.name
            )));
        }
    }

    check_acyclic(doc, &parent_of)?;
    let roots: Vec<&str> = robot
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|name| !parent_of.contains_key(name))
        .collect();
    if roots.len() > 1 {
        return Err(doc.malformed(format!(
            "several root links ({}): the links form separate trees; a URDF is one tree, so connect them with joints",
            roots.join(", ")
        )));
    }
    Ok(())
}

/// Walks up from every link; each link is visited once, so this is linear in the links.
fn check_acyclic(
    doc: &UrdfDocument,
    parent_of: &HashMap<&str, (&str, &str)>,
) -> Result<(), KinematicsError> {
    // Links known to lead to a root.
    let mut rooted: HashSet<&str> = HashSet::new();
    let mut walk: Vec<&str> = Vec::new();
    for link in &doc.robot.links {
        walk.clear();
        let mut current = link.name.as_str();
        while !rooted.contains(current) {
            if let Some(start) = walk.iter().position(|&l| l == current) {
                let joints: Vec<&str> = walk[start..].iter().map(|l| parent_of[l].0).collect();
                return Err(doc.malformed(format!(
                    "joints {} form a loop through links {}; a URDF is a tree",
                    quoted(&joints),
                    quoted(&walk[start..])
                )));
            }
            walk.push(current);
            match parent_of.get(current) {
                Some(&(_, parent)) => current = parent,
                None => break,
            }
        }
        rooted.extend(walk.iter().copied());
    }
    Ok(())
}

fn quoted(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

pub(crate) use nullspace_fmt::closest;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions() {
        let links = ["base_link", "upper_arm", "forearm"];
        assert_eq!(
            closest("uper_arm", links.into_iter()).as_deref(),
            Some("upper_arm")
        );
        assert_eq!(closest("gripper", links.into_iter()), None);
    }
}
