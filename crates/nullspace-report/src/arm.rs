//! What the figures need of an arm beyond [`KinematicModel`](nullspace_kinematics::KinematicModel):
//! the kind of each joint (units of the joint figures) and the tree (links of the stroboscopic
//! views).

use nullspace_kinematics::{JointKind, KinematicModel, Robot};

/// Joint kinds and the kinematic tree of an arm, in chain order (the coordinates after the
/// base's). The default, empty layout means a serial chain of revolute joints ending at the
/// tool, which is right for AKASHA's analytic model.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ArmLayout {
    /// Kind of each arm joint; joints past the end of the list are taken as revolute.
    pub kinds: Vec<JointKind>,
    /// Parent joint of each arm joint (`None`: on the base); empty for a serial chain.
    pub parents: Vec<Option<usize>>,
    /// Tip links as link indices of [`KinematicModel::link_pose`], each with the joint it hangs
    /// from; empty: the tool only, after the last joint.
    pub tips: Vec<(usize, Option<usize>)>,
}

impl ArmLayout {
    /// The layout of a URDF-loaded robot: its joints' kinds, its tree's parents and tip links.
    pub fn of(robot: &Robot) -> Self {
        let chain = robot.chain();
        let tips = robot
            .tip_links()
            .iter()
            .filter_map(|name| {
                let link = robot.link_index(name)?;
                Some((link, chain.links.get(link)?.joint))
            })
            .collect();
        ArmLayout {
            kinds: chain.joints.iter().map(|j| j.kind).collect(),
            parents: chain.parents.clone(),
            tips,
        }
    }

    /// The kind of arm joint `joint` (revolute when the layout does not say).
    pub fn kind(&self, joint: usize) -> JointKind {
        self.kinds
            .get(joint)
            .copied()
            .unwrap_or(JointKind::Revolute)
    }

    /// The parent of arm joint `joint`: from `parents`, else the joint before it; a parent that
    /// does not precede its child is taken as the base.
    pub fn parent(&self, joint: usize) -> Option<usize> {
        let parent = if self.parents.is_empty() {
            joint.checked_sub(1)
        } else {
            self.parents.get(joint).copied().flatten()
        };
        parent.filter(|&p| p < joint)
    }

    /// The robot's links as polylines through the joint positions `joints` (world, chain
    /// order): from `floor` (below the base) through `base` to every tip in `tips` (world
    /// positions of [`ArmLayout::tips`] in order, or the tool alone). Each branch of a tree
    /// starts at the joint where it leaves the branches drawn before it.
    pub(crate) fn polylines<P: Copy>(
        &self,
        floor: P,
        base: P,
        joints: &[P],
        tips: &[(P, Option<usize>)],
    ) -> Vec<Vec<P>> {
        let mut drawn = vec![false; joints.len()];
        let mut lines = Vec::new();
        for (n, &(tip, last)) in tips.iter().enumerate() {
            // The joints from the tip's joint up to the root or to one already drawn.
            let mut path = Vec::new();
            let mut joint = last.filter(|&j| j < joints.len());
            let mut start = None;
            while let Some(j) = joint {
                if drawn[j] {
                    start = Some(j);
                    break;
                }
                drawn[j] = true;
                path.push(j);
                joint = self.parent(j);
            }
            let mut line = match start {
                Some(j) => vec![joints[j]],
                None if n == 0 => vec![floor, base],
                None => vec![base],
            };
            line.extend(path.iter().rev().map(|&j| joints[j]));
            line.push(tip);
            lines.push(line);
        }
        lines
    }
}

/// The tip positions of `layout` for the polylines: the tip links' world positions from the
/// model, or the tool after the last joint.
pub(crate) fn tip_points(
    model: &dyn KinematicModel,
    layout: &ArmLayout,
    data: &nullspace_kinematics::KinematicsData,
    q: &[f64],
) -> Vec<((f64, f64, f64), Option<usize>)> {
    let tips: Vec<_> = layout
        .tips
        .iter()
        .filter_map(|&(link, joint)| {
            let p = model.link_pose(data, q, link)?.translation.vector;
            Some(((p.x, p.y, p.z), joint))
        })
        .collect();
    if tips.is_empty() {
        let tool = data.tool().translation.vector;
        let joints = data.joint_frames().len();
        vec![((tool.x, tool.y, tool.z), joints.checked_sub(1))]
    } else {
        tips
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_serial_chain_is_one_line_from_the_floor_to_the_tool() {
        let layout = ArmLayout::default();
        let lines = layout.polylines(0, 1, &[10, 11, 12], &[(99, Some(2))]);
        assert_eq!(lines, vec![vec![0, 1, 10, 11, 12, 99]]);
        assert_eq!(layout.kind(5), JointKind::Revolute);
    }

    #[test]
    fn a_tree_draws_each_branch_from_where_it_leaves() {
        // Torso 0, left arm 1-2, right arm 3-4 on the torso.
        let layout = ArmLayout {
            kinds: vec![JointKind::Prismatic],
            parents: vec![None, Some(0), Some(1), Some(0), Some(3)],
            tips: Vec::new(),
        };
        let lines = layout.polylines(0, 1, &[10, 11, 12, 13, 14], &[(98, Some(2)), (99, Some(4))]);
        assert_eq!(
            lines,
            vec![vec![0, 1, 10, 11, 12, 98], vec![10, 13, 14, 99]]
        );
        assert_eq!(layout.kind(0), JointKind::Prismatic);
        assert_eq!(layout.kind(1), JointKind::Revolute);
        // A bad parent list (a child before its parent) does not loop.
        let odd = ArmLayout {
            parents: vec![Some(1), Some(0)],
            ..ArmLayout::default()
        };
        assert_eq!(odd.polylines(0, 1, &[10, 11], &[(99, Some(1))]).len(), 1);
    }
}
