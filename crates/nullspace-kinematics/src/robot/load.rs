//! Loading a [`Robot`] from a URDF or a `robot.toml` manifest (feature `urdf`).

use std::path::Path;

use nalgebra::{Isometry3, Point3, Vector3};

use super::Robot;
use crate::JointLimitsFile;
use crate::manifest::{CollisionSpec, RobotManifest};
use crate::urdf::validate::closest;
use crate::urdf::{MeshOptions, SrdfDocument, UrdfDocument};
use crate::{
    BaseKind, Chain, CollisionShape, DifferentialDrive, KinematicsError, PairExclusion, Primitive,
    SelfCollision, ShapeSource, UnusedCollision, UnusedReason,
};

impl Robot {
    /// The chain from `base_link` to `tip_link` of a URDF, on a base of the given kind.
    ///
    /// ```
    /// use nullspace_kinematics::{BaseKind, KinematicModel, Robot, UrdfDocument};
    /// let urdf = r#"<robot name="one">
    ///   <link name="base"/><link name="tool"/>
    ///   <joint name="j1" type="revolute"><parent link="base"/><child link="tool"/>
    ///     <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/>
    ///     <limit lower="-1" upper="1" velocity="2" effort="1"/></joint>
    /// </robot>"#;
    /// let doc = UrdfDocument::parse(urdf, "one.urdf").unwrap();
    /// let robot = Robot::from_urdf(&doc, "base", "tool", BaseKind::Unicycle).unwrap();
    /// assert_eq!(robot.coordinate_names(), ["x", "y", "psi", "j1"]);
    /// assert_eq!(robot.input_names(), ["u", "w", "j1"]);
    /// ```
    pub fn from_urdf(
        doc: &UrdfDocument,
        base_link: &str,
        tip_link: &str,
        base: BaseKind,
    ) -> Result<Self, KinematicsError> {
        Robot::from_urdf_tips(doc, base_link, &[tip_link], base)
    }

    /// The tree of a URDF from `base_link` to each of `tips` ([`UrdfDocument::tree`]), on a base
    /// of the given kind: the first tip is the tool, and every link on the way is a frame
    /// ([`KinematicModel::link_names`](crate::KinematicModel::link_names)). Coordinates follow
    /// the joints: the first tip's chain, then the joints each further tip adds.
    ///
    /// ```
    /// use nullspace_kinematics::{BaseKind, KinematicModel, Robot, UrdfDocument};
    /// let urdf = r#"<robot name="two">
    ///   <link name="base"/><link name="torso"/><link name="left"/><link name="right"/>
    ///   <joint name="t" type="prismatic"><parent link="base"/><child link="torso"/>
    ///     <axis xyz="0 0 1"/><limit lower="0" upper="0.3" velocity="1" effort="1"/></joint>
    ///   <joint name="l" type="revolute"><parent link="torso"/><child link="left"/>
    ///     <origin xyz="0 0.2 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    ///   <joint name="r" type="revolute"><parent link="torso"/><child link="right"/>
    ///     <origin xyz="0 -0.2 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    /// </robot>"#;
    /// let doc = UrdfDocument::parse(urdf, "two.urdf").unwrap();
    /// let robot = Robot::from_urdf_tips(&doc, "base", &["left", "right"], BaseKind::Fixed).unwrap();
    /// assert_eq!(robot.coordinate_names(), ["t", "l", "r"]);
    /// assert_eq!(robot.link_names(), ["base", "torso", "left", "right"]);
    /// assert_eq!(robot.tip_links(), ["left", "right"]);
    /// ```
    ///
    /// Mesh collision shapes are found as [`MeshOptions::from_environment`] says (the URDF's
    /// folder and `ROS_PACKAGE_PATH`); one that cannot be used is skipped with a
    /// [`warning`](Robot::warnings). [`Robot::from_urdf_tips_with`] takes the options.
    pub fn from_urdf_tips(
        doc: &UrdfDocument,
        base_link: &str,
        tips: &[&str],
        base: BaseKind,
    ) -> Result<Self, KinematicsError> {
        Robot::from_urdf_tips_with(doc, base_link, tips, base, &MeshOptions::from_environment())
    }

    /// [`Robot::from_urdf_tips`] with mesh files found and checked as `options` say.
    pub fn from_urdf_tips_with(
        doc: &UrdfDocument,
        base_link: &str,
        tips: &[&str],
        base: BaseKind,
        options: &MeshOptions,
    ) -> Result<Self, KinematicsError> {
        let Some(&tool) = tips.first() else {
            return Err(KinematicsError::MissingTipLink {
                path: doc.path.clone(),
            });
        };
        Robot::from_urdf_tree_with(doc, base_link, tool, tips, base, options)
    }

    /// [`Robot::from_urdf_tips_with`] with the tool link `tool` and the coordinates in the order
    /// of the tips `order` ([`UrdfDocument::tree_with_tool`]).
    pub fn from_urdf_tree_with(
        doc: &UrdfDocument,
        base_link: &str,
        tool: &str,
        order: &[&str],
        base: BaseKind,
        options: &MeshOptions,
    ) -> Result<Self, KinematicsError> {
        let chain = doc.tree_with_tool(base_link, tool, order)?;
        let tips: Vec<&str> = std::iter::once(tool)
            .chain(order.iter().copied().filter(|t| *t != tool))
            .collect();
        let tips = tips.as_slice();
        check_joint_names(doc, &chain, base)?;
        let geometry = doc.collision_shapes(&chain, options)?;
        let mut robot = Robot::new(doc.robot.name.clone(), base, chain);
        robot.collision = geometry.shapes;
        robot.warnings = geometry.warnings;
        robot.unused_collisions = geometry.unused;
        robot.tips = Vec::new();
        for tip in tips {
            if !robot.tips.iter().any(|t| t == tip) {
                robot.tips.push(tip.to_string());
            }
        }
        Ok(robot)
    }

    /// Loads a robot from its manifest (`robot.toml`) and the URDF it names.
    pub fn from_manifest(path: impl AsRef<Path>) -> Result<Self, KinematicsError> {
        Robot::from_manifest_with(path, None, None)
    }

    /// Loads a robot from its manifest, with the base and tip links optionally replaced (to
    /// control another chain of the same robot, e.g. the other arm).
    ///
    /// The tips are the tool link first, then the manifest's `tips` (without the tool link):
    /// see [`RobotManifest::tip_list`].
    pub fn from_manifest_with(
        path: impl AsRef<Path>,
        base_link: Option<&str>,
        tip_link: Option<&str>,
    ) -> Result<Self, KinematicsError> {
        let path = path.as_ref();
        let mut manifest = RobotManifest::read(path)?;
        // The coordinates keep the manifest's order whichever tip is the tool.
        let order = manifest.tip_list();
        if let Some(tip) = tip_link {
            manifest.tip_link = tip.to_string();
        }
        if let Some(base) = base_link {
            manifest.base.link = Some(base.to_string());
        }
        let doc = UrdfDocument::read(&manifest.urdf)?;
        let base_link = match &manifest.base.link {
            Some(link) => link.clone(),
            None => doc.root_link()?.to_string(),
        };
        let order: Vec<&str> = order.iter().map(String::as_str).collect();
        let options = MeshOptions {
            search_paths: manifest
                .mesh_paths
                .iter()
                .cloned()
                .chain(MeshOptions::ros_package_path())
                .collect(),
            strict: manifest.collision.strict_geometry,
            // 0 asks for exact hulls; none given, the default cap.
            max_hull_vertices: match manifest.collision.max_hull_vertices {
                Some(0) => None,
                Some(max) => Some(max),
                None => Some(crate::DEFAULT_MAX_HULL_VERTICES),
            },
        };
        let mut robot = Robot::from_urdf_tree_with(
            &doc,
            &base_link,
            &manifest.tip_link,
            &order,
            manifest.base.kind,
            &options,
        )?;
        if let Some(name) = &manifest.name {
            robot.name = name.clone();
        }
        robot.set_base_limits(
            manifest.base.max_linear_velocity.unwrap_or(f64::INFINITY),
            manifest.base.max_angular_velocity.unwrap_or(f64::INFINITY),
        );
        robot.set_base_acceleration_limits(
            manifest
                .base
                .max_linear_acceleration
                .unwrap_or(f64::INFINITY),
            manifest
                .base
                .max_angular_acceleration
                .unwrap_or(f64::INFINITY),
        );
        if let Some(wheels) = &manifest.base.wheels {
            let context = format!("{}: [base.wheels]", path.display());
            let drive = DifferentialDrive::from_spec(&context, wheels)?;
            robot
                .set_differential_drive(drive)
                .map_err(|_| KinematicsError::WheelsOnBase {
                    context,
                    base: manifest.base.kind,
                })?;
        }
        robot.apply_collision_spec(path, &manifest.collision)?;
        if manifest.collision.self_collision_enabled() {
            let rules = self_collision_rules(path, &doc, &robot, &manifest.collision)?;
            robot.set_self_collision(Some(rules));
        }
        robot.set_base_jerk_limits(
            manifest.base.max_linear_jerk.unwrap_or(f64::INFINITY),
            manifest.base.max_angular_jerk.unwrap_or(f64::INFINITY),
        );
        if let Some(file) = &manifest.joint_limits_file {
            robot.apply_joint_limits_file(&doc, &JointLimitsFile::read(file)?)?;
        }
        for (joint, limits) in &manifest.joint_limits {
            let context = format!("{}: joint_limits", path.display());
            robot.override_joint_limits(&context, joint, &limits.update())?;
        }
        Ok(robot)
    }

    /// A fixed-base robot from a bare URDF: the chain from `base_link` (default: the root link) to `tip_link`.
    pub fn from_urdf_file(
        path: impl AsRef<Path>,
        base_link: Option<&str>,
        tip_link: &str,
    ) -> Result<Self, KinematicsError> {
        let doc = UrdfDocument::read(path)?;
        let base = match base_link {
            Some(link) => link.to_string(),
            None => doc.root_link()?.to_string(),
        };
        Robot::from_urdf(&doc, &base, tip_link, BaseKind::Fixed)
    }

    fn apply_collision_spec(
        &mut self,
        path: &Path,
        spec: &CollisionSpec,
    ) -> Result<(), KinematicsError> {
        if let Some(footprint) = &spec.footprint {
            // The footprint replaces the URDF shapes of the platform it covers: on links that
            // move with the base link (the base mesh is often on `base_link` under
            // `base_footprint`), a shape whose centre lies inside its cylinder. Shapes above it
            // (a torso column on the platform) stay.
            let covered = |shape: &CollisionShape| {
                let link = &self.chain.links[shape.link];
                if shape.source != ShapeSource::Urdf || (shape.link != 0 && link.joint.is_some()) {
                    return false;
                }
                let offset = if shape.link == 0 {
                    Isometry3::identity()
                } else {
                    link.offset
                };
                let c = offset * shape.origin * Point3::from(shape_centre(shape));
                let radial = ((c.x - footprint.offset[0]).powi(2)
                    + (c.y - footprint.offset[1]).powi(2))
                .sqrt();
                radial <= footprint.radius && c.z >= -1e-9 && c.z <= footprint.height
            };
            let mut replaced: Vec<(String, usize)> = Vec::new();
            for shape in self.collision.iter().filter(|s| covered(s)) {
                let name = self.chain.links[shape.link].name.clone();
                match replaced.iter_mut().find(|(n, _)| *n == name) {
                    Some((_, count)) => *count += 1,
                    None => replaced.push((name, 1)),
                }
            }
            self.collision.retain(|s| !covered(s));
            self.unused_collisions
                .extend(replaced.into_iter().map(|(link, shapes)| UnusedCollision {
                    link,
                    shapes,
                    reason: UnusedReason::ReplacedByFootprint,
                }));
            self.collision.push(CollisionShape {
                link: 0,
                origin: Isometry3::translation(
                    footprint.offset[0],
                    footprint.offset[1],
                    footprint.height / 2.0,
                ),
                primitive: Primitive::Cylinder {
                    radius: footprint.radius,
                    length: footprint.height,
                },
                source: ShapeSource::Footprint,
            });
        }
        for capsule in &spec.capsules {
            let link = self
                .chain
                .links
                .iter()
                .position(|l| l.name == capsule.link)
                .ok_or_else(|| KinematicsError::UnknownLink {
                    path: path.to_path_buf(),
                    link: capsule.link.clone(),
                    role: "capsule link (collision.capsules)",
                })?;
            self.collision.push(CollisionShape::capsule_between(
                link,
                Vector3::from(capsule.from),
                Vector3::from(capsule.to),
                capsule.radius,
            ));
        }
        Ok(())
    }
}

impl Robot {
    /// Applies a ros2_control `joint_limits.yaml` read for the URDF `doc`: a joint of the
    /// robot takes the file's limits; a joint of the URDF outside the robot (a gripper's, a
    /// fixed one) is skipped, as a file for the whole robot names them; any other name is an
    /// error naming the file and the joint, with the nearest joint of the URDF.
    pub(crate) fn apply_joint_limits_file(
        &mut self,
        doc: &UrdfDocument,
        file: &JointLimitsFile,
    ) -> Result<(), KinematicsError> {
        let context = file.path.display().to_string();
        for (joint, update) in &file.joints {
            if self.chain.joints.iter().any(|j| &j.name == joint) {
                self.override_joint_limits(&context, joint, update)?;
                continue;
            }
            if doc.robot.joints.iter().any(|j| &j.name == joint) {
                continue;
            }
            let suggestion = closest(joint, doc.robot.joints.iter().map(|j| j.name.as_str()))
                .map_or(String::new(), |name| format!("; did you mean `{name}`?"));
            return Err(KinematicsError::JointLimitsFile {
                path: file.path.clone(),
                message: format!(
                    "joint `{joint}` is not a joint of {}{suggestion}",
                    doc.path.display()
                ),
            });
        }
        Ok(())
    }
}

/// Coordinates and inputs are addressed by name (scenario targets, limits, logs), so a moving
/// joint must not take a base name; joint names are already unique within the URDF.
fn check_joint_names(
    doc: &UrdfDocument,
    chain: &Chain,
    base: BaseKind,
) -> Result<(), KinematicsError> {
    for joint in &chain.joints {
        let what = if base.coordinate_names().contains(&joint.name.as_str()) {
            "coordinate"
        } else if base.input_names().contains(&joint.name.as_str()) {
            "input"
        } else {
            continue;
        };
        return Err(KinematicsError::ReservedJointName {
            path: doc.path.clone(),
            joint: joint.name.clone(),
            base,
            what,
            reserved: base
                .coordinate_names()
                .iter()
                .chain(base.input_names())
                .copied()
                .collect::<Vec<_>>()
                .join(", "),
        });
    }
    Ok(())
}

/// The self-collision rules of `robot`: its tree, less the SRDF's `<disable_collisions>` and
/// the manifest's `self_exclude` pairs. A name the URDF does not declare is an error naming the
/// file, the entry and the link; a URDF link outside the robot's tree has no bodies and its
/// pairs are skipped (an SRDF covers the whole URDF).
fn self_collision_rules(
    manifest: &Path,
    doc: &UrdfDocument,
    robot: &Robot,
    spec: &CollisionSpec,
) -> Result<SelfCollision, KinematicsError> {
    let mut rules = SelfCollision::new(robot.chain(), robot.collision_shapes());
    let lookup = |path: &Path, field: String, link: &str| {
        if let Some(i) = robot.chain().links.iter().position(|l| l.name == link) {
            return Ok(Some(i));
        }
        let declared = doc.robot.links.iter().map(|l| l.name.as_str());
        if doc.robot.links.iter().any(|l| l.name == link) {
            return Ok(None);
        }
        Err(KinematicsError::UnknownPairLink {
            path: path.to_path_buf(),
            field,
            link: link.to_string(),
            suggestion: closest(link, declared),
        })
    };
    if let Some(srdf_path) = &spec.srdf {
        let srdf = SrdfDocument::read(srdf_path)?;
        for pair in &srdf.disabled {
            let field =
                |attribute: &str| format!("line {}: <disable_collisions {attribute}>", pair.line);
            let a = lookup(srdf_path, field("link1"), &pair.link1)?;
            let b = lookup(srdf_path, field("link2"), &pair.link2)?;
            if let (Some(a), Some(b)) = (a, b) {
                rules.disable(a, b, PairExclusion::Srdf);
            }
        }
    }
    for (i, [link1, link2]) in spec.self_exclude.iter().enumerate() {
        let field = |j: usize| format!("collision.self_exclude[{i}][{j}]");
        let a = lookup(manifest, field(0), link1)?;
        let b = lookup(manifest, field(1), link2)?;
        if let (Some(a), Some(b)) = (a, b) {
            rules.disable(a, b, PairExclusion::Manifest);
        }
    }
    Ok(rules)
}

/// The centre of a shape in its own frame: the middle of a mesh's points' box, the origin of
/// a primitive.
fn shape_centre(shape: &CollisionShape) -> Vector3<f64> {
    match &shape.primitive {
        Primitive::Mesh(mesh) => {
            let points = mesh.points();
            let Some(first) = points.first() else {
                return Vector3::zeros();
            };
            let (lo, hi) = points
                .iter()
                .fold((first.coords, first.coords), |(lo, hi), p| {
                    (lo.inf(&p.coords), hi.sup(&p.coords))
                });
            (lo + hi) / 2.0
        }
        _ => Vector3::zeros(),
    }
}
