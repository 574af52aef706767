//! Which pairs of a robot's links may collide with each other: MoveIt's SRDF semantics.
//!
//! Links rigidly attached through fixed joints form one rigid group (they share their last
//! moving joint, [`ChainLink::joint`]) and are never paired. Two groups one moving joint apart
//! (parent and child in the tree with fixed joints collapsed) are adjacent and never paired
//! either; as in MoveIt, a group without collision bodies is transparent, so the groups on
//! either side of it are adjacent too. Further link pairs are disabled by an SRDF's
//! `<disable_collisions>` or the manifest's `collision.self_exclude`.

use crate::{Chain, ChainLink, CollisionShape};

/// Why a pair of links is not checked for self-collision.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PairExclusion {
    /// Both links are on the same rigid group (attached through fixed joints only).
    SameGroup,
    /// The links' rigid groups are parent and child through one moving joint.
    Adjacent,
    /// An SRDF `<disable_collisions>` entry.
    Srdf,
    /// The manifest's `collision.self_exclude`.
    Manifest,
}

/// The self-collision rules of a robot: its rigid groups and their tree, and the link pairs
/// disabled by name. Built once at load time; [`SelfCollision::exclusion`] answers per pair.
///
/// ```
/// use nalgebra::Isometry3;
/// use nullspace_kinematics::{
///     BaseKind, CollisionShape, KinematicModel, PairExclusion, Primitive, Robot, SelfCollision,
///     ShapeSource, UrdfDocument,
/// };
/// let urdf = r#"<robot name="r">
///   <link name="base"/><link name="a"/><link name="a_cover"/><link name="b"/><link name="c"/>
///   <joint name="ja" type="revolute"><parent link="base"/><child link="a"/>
///     <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
///   <joint name="cover" type="fixed"><parent link="a"/><child link="a_cover"/></joint>
///   <joint name="jb" type="revolute"><parent link="a_cover"/><child link="b"/>
///     <axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
///   <joint name="jc" type="revolute"><parent link="b"/><child link="c"/>
///     <axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
/// </robot>"#;
/// let doc = UrdfDocument::parse(urdf, "r.urdf").unwrap();
/// let robot = Robot::from_urdf(&doc, "base", "c", BaseKind::Fixed).unwrap();
/// let link = |name| robot.link_index(name).unwrap();
/// let ball = |link| CollisionShape {
///     link,
///     origin: Isometry3::identity(),
///     primitive: Primitive::Sphere { radius: 0.01 },
///     source: ShapeSource::Urdf,
/// };
/// let every_link: Vec<_> = ["base", "a", "b", "c"].map(|n| ball(link(n))).into();
/// let rules = SelfCollision::new(robot.chain(), &every_link);
/// assert_eq!(rules.exclusion(link("a"), link("a_cover")), Some(PairExclusion::SameGroup));
/// assert_eq!(rules.exclusion(link("a_cover"), link("b")), Some(PairExclusion::Adjacent));
/// assert_eq!(rules.exclusion(link("a"), link("c")), None);
/// // Without bodies on `b`, its neighbours `a` and `c` are adjacent through it.
/// let no_b: Vec<_> = ["base", "a", "c"].map(|n| ball(link(n))).into();
/// let rules = SelfCollision::new(robot.chain(), &no_b);
/// assert_eq!(rules.exclusion(link("a"), link("c")), Some(PairExclusion::Adjacent));
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SelfCollision {
    /// Rigid group of each link: its last moving joint (`None`: the base link's group).
    groups: Vec<Option<usize>>,
    /// Parent moving joint of each joint.
    parents: Vec<Option<usize>>,
    /// Whether the group of each joint carries no collision body (it is transparent).
    bodiless: Vec<bool>,
    /// Link pairs disabled by name (smaller index first), with why.
    disabled: Vec<(usize, usize, PairExclusion)>,
}

impl SelfCollision {
    /// The rules of `chain`'s tree with collision bodies `shapes` (groups without any are
    /// transparent to adjacency), with no pair disabled by name yet.
    pub fn new(chain: &Chain, shapes: &[CollisionShape]) -> Self {
        let groups: Vec<Option<usize>> = chain.links.iter().map(|l: &ChainLink| l.joint).collect();
        let mut bodiless = vec![true; chain.joints.len()];
        for shape in shapes {
            if let Some(Some(j)) = groups.get(shape.link)
                && let Some(flag) = bodiless.get_mut(*j)
            {
                *flag = false;
            }
        }
        SelfCollision {
            groups,
            parents: (0..chain.joints.len()).map(|j| chain.parent(j)).collect(),
            bodiless,
            disabled: Vec::new(),
        }
    }

    /// Whether group `child` hangs from group `parent` through one moving joint, or through
    /// groups without bodies.
    fn hangs_from(&self, child: Option<usize>, parent: Option<usize>) -> bool {
        let mut current = child;
        // Each step goes to a lower joint index, so the walk ends.
        while let Some(j) = current {
            let up = self.parents.get(j).copied().flatten();
            if up == parent {
                return true;
            }
            match up {
                Some(p) if self.bodiless.get(p).copied().unwrap_or(false) && p < j => {
                    current = Some(p)
                }
                _ => return false,
            }
        }
        false
    }

    /// Disables the pair of links `a` and `b` (indices of [`Chain::links`]) for `reason`
    /// ([`PairExclusion::Srdf`] or [`PairExclusion::Manifest`]); a pair disabled twice keeps
    /// its first reason.
    pub fn disable(&mut self, a: usize, b: usize, reason: PairExclusion) {
        let key = (a.min(b), a.max(b));
        if !self.disabled.iter().any(|&(x, y, _)| (x, y) == key) {
            self.disabled.push((key.0, key.1, reason));
        }
    }

    /// Why links `a` and `b` are not checked against each other, or `None` when the pair is
    /// kept. The tree comes first: a pair on one rigid group or on adjacent groups reads so
    /// even when an SRDF also disables it.
    pub fn exclusion(&self, a: usize, b: usize) -> Option<PairExclusion> {
        let (Some(&ga), Some(&gb)) = (self.groups.get(a), self.groups.get(b)) else {
            return Some(PairExclusion::SameGroup);
        };
        if ga == gb {
            return Some(PairExclusion::SameGroup);
        }
        if self.hangs_from(gb, ga) || self.hangs_from(ga, gb) {
            return Some(PairExclusion::Adjacent);
        }
        let key = (a.min(b), a.max(b));
        self.disabled
            .iter()
            .find(|&&(x, y, _)| (x, y) == key)
            .map(|&(_, _, reason)| reason)
    }

    /// The link pairs disabled by name, with why (smaller index first).
    pub fn disabled(&self) -> &[(usize, usize, PairExclusion)] {
        &self.disabled
    }
}
