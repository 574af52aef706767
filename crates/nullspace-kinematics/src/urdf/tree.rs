//! Chains and trees of moving joints taken from a URDF: the union of the paths from a base link
//! to one or more tip links, with fixed joints folded into the next origin or link offset.

use std::collections::HashMap;

use nalgebra::Isometry3;

use super::UrdfDocument;
use crate::{Chain, ChainLink, Joint, JointKind, KinematicsError};

impl UrdfDocument {
    /// The chain of joints from `base_link` down to `tip_link`.
    ///
    /// Fixed joints are folded into the next moving joint's origin (or the tip offset).
    /// Joints elsewhere in the tree, of any kind, are ignored.
    pub fn chain(&self, base_link: &str, tip_link: &str) -> Result<Chain, KinematicsError> {
        self.tree(base_link, &[tip_link])
    }

    /// The tree of joints from `base_link` down to each of `tips`: the union of the chains,
    /// each shared link and joint once.
    ///
    /// Joints are ordered parent first: the first tip's chain, then the joints the second tip
    /// adds, and so on; [`Chain::parents`] names each joint's parent. The first tip is the
    /// primary tool ([`Chain::tip_link`], [`Chain::tip`]); [`Chain::links`] holds the base link
    /// and every link on the paths, fixed-joint links included. With one tip this is exactly
    /// [`UrdfDocument::chain`].
    ///
    /// ```
    /// use nullspace_kinematics::UrdfDocument;
    /// let urdf = r#"<robot name="two">
    ///   <link name="base"/><link name="left"/><link name="right"/>
    ///   <joint name="l1" type="revolute"><parent link="base"/><child link="left"/>
    ///     <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    ///   <joint name="r1" type="revolute"><parent link="base"/><child link="right"/>
    ///     <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    /// </robot>"#;
    /// let doc = UrdfDocument::parse(urdf, "two.urdf").unwrap();
    /// let tree = doc.tree("base", &["left", "right"]).unwrap();
    /// assert_eq!(tree.joints.len(), 2);
    /// assert_eq!(tree.parents, [None, None]);
    /// assert_eq!(tree.tip_link, "left");
    /// ```
    pub fn tree(&self, base_link: &str, tips: &[&str]) -> Result<Chain, KinematicsError> {
        let Some(&primary) = tips.first() else {
            return Err(KinematicsError::MissingTipLink {
                path: self.path.clone(),
            });
        };
        self.tree_with_tool(base_link, primary, tips)
    }

    /// [`UrdfDocument::tree`] with the tool link `tool` (the chain's tip) and the joints
    /// ordered by the tips of `order` (the tool's place in it is kept; a tool not in it comes
    /// last): choosing another tip as the tool does not re-order the coordinates.
    pub fn tree_with_tool(
        &self,
        base_link: &str,
        tool: &str,
        order: &[&str],
    ) -> Result<Chain, KinematicsError> {
        let primary = tool;
        let mut ordered: Vec<&str> = order.to_vec();
        if !order.contains(&tool) {
            ordered.push(tool);
        }
        let tips: Vec<&str> = std::iter::once(tool)
            .chain(order.iter().copied().filter(|t| *t != tool))
            .collect();
        let tips = tips.as_slice();
        let roles = std::iter::once((base_link, "base link"))
            .chain(std::iter::once((primary, "tip link")))
            .chain(tips[1..].iter().map(|&tip| (tip, "tip link (tips)")));
        for (link, role) in roles {
            if !self.robot.links.iter().any(|l| l.name == link) {
                return Err(KinematicsError::UnknownLink {
                    path: self.path.clone(),
                    link: link.to_string(),
                    role,
                });
            }
        }
        let mut parent_joint: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
        for joint in &self.robot.joints {
            if parent_joint.insert(&joint.child.link, joint).is_some() {
                return Err(self.malformed(format!(
                    "link `{}` is the child of more than one joint",
                    joint.child.link
                )));
            }
        }

        let mut joints = Vec::new();
        let mut parents = Vec::new();
        let mut links = vec![ChainLink {
            name: base_link.to_string(),
            joint: None,
            offset: Isometry3::identity(),
        }];
        // Index into `links` of every link already placed.
        let mut placed: HashMap<&str, usize> = HashMap::from([(base_link, 0)]);
        for &tip in &ordered {
            for joint in self.path_down(base_link, tip, &parent_joint)? {
                if placed.contains_key(joint.child.link.as_str()) {
                    continue;
                }
                let parent = placed
                    .get(joint.parent.link.as_str())
                    .and_then(|&i| links.get(i))
                    .ok_or_else(|| {
                        self.malformed(format!(
                            "joint `{}` hangs from a link not reached from `{base_link}`",
                            joint.name
                        ))
                    })?;
                let (parent_index, pending) = (parent.joint, parent.offset);
                let origin = pending * self.origin(joint)?;
                let kind = match joint.joint_type {
                    urdf_rs::JointType::Fixed => {
                        links.push(ChainLink {
                            name: joint.child.link.clone(),
                            joint: parent_index,
                            offset: origin,
                        });
                        placed.insert(&joint.child.link, links.len() - 1);
                        continue;
                    }
                    urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                        JointKind::Revolute
                    }
                    urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                    ref other => {
                        return Err(self.unsupported(
                            joint,
                            &format!("{other:?}").to_lowercase(),
                            base_link,
                            tip,
                        ));
                    }
                };
                if joint.mimic.is_some() {
                    return Err(self.unsupported(joint, "a mimic joint", base_link, tip));
                }
                let (lower, upper, max_velocity) = self.limits(joint)?;
                joints.push(Joint {
                    name: joint.name.clone(),
                    kind,
                    origin,
                    axis: self.axis(joint)?,
                    lower,
                    upper,
                    max_velocity,
                });
                parents.push(parent_index);
                links.push(ChainLink {
                    name: joint.child.link.clone(),
                    joint: Some(joints.len() - 1),
                    offset: Isometry3::identity(),
                });
                placed.insert(&joint.child.link, links.len() - 1);
            }
        }
        // Links fixed to the tree off the tips' paths (a torso column, a palm, sensors) move
        // with their parent: their pose is known, so their frames and collision shapes are
        // the tree's too. Links below a joint the model does not have (fingers, wheels) stay
        // out ([`Robot::unused_collisions`](crate::Robot::unused_collisions) lists them).
        loop {
            let before = links.len();
            for joint in &self.robot.joints {
                if joint.joint_type != urdf_rs::JointType::Fixed
                    || placed.contains_key(joint.child.link.as_str())
                {
                    continue;
                }
                let Some(parent) = placed
                    .get(joint.parent.link.as_str())
                    .and_then(|&i| links.get(i))
                else {
                    continue;
                };
                let link = ChainLink {
                    name: joint.child.link.clone(),
                    joint: parent.joint,
                    offset: parent.offset * self.origin(joint)?,
                };
                links.push(link);
                placed.insert(&joint.child.link, links.len() - 1);
            }
            if links.len() == before {
                break;
            }
        }
        let tip = placed
            .get(primary)
            .and_then(|&i| links.get(i))
            .map_or_else(Isometry3::identity, |link| link.offset);
        Ok(Chain {
            joints,
            links,
            tip,
            base_link: base_link.to_string(),
            tip_link: primary.to_string(),
            parents,
        })
    }

    /// The joints from `base_link` down to `tip`, base first; the path must reach the base
    /// before the root.
    fn path_down<'a>(
        &self,
        base_link: &str,
        tip: &'a str,
        parent_joint: &HashMap<&str, &'a urdf_rs::Joint>,
    ) -> Result<Vec<&'a urdf_rs::Joint>, KinematicsError> {
        let mut path = Vec::new();
        let mut link = tip;
        while link != base_link {
            let joint = parent_joint
                .get(link)
                .ok_or_else(|| KinematicsError::TipNotBelowBase {
                    path: self.path.clone(),
                    base: base_link.to_string(),
                    tip: tip.to_string(),
                })?;
            if path.len() > self.robot.joints.len() {
                return Err(self.malformed(format!("the joints above `{tip}` form a cycle")));
            }
            path.push(*joint);
            link = &joint.parent.link;
        }
        path.reverse();
        Ok(path)
    }
}
