//! Typed errors of robot loading and kinematics.

use std::path::PathBuf;

/// Everything that can go wrong while loading a robot or evaluating its kinematics.
///
/// Every variant names the file, link, joint or field at fault, so that a user can fix their
/// description without reading our code.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// A file could not be read: missing, not a regular file, too large, not text.
    #[error("cannot read {0}")]
    File(#[from] crate::FileError),
    /// urdf-rs rejected the URDF (malformed XML or a missing required element).
    #[error("cannot parse URDF {}: {message}", path.display())]
    UrdfParse {
        /// The URDF file (or `<string>` when parsed from memory).
        path: PathBuf,
        /// What the parser said.
        message: String,
    },
    /// The URDF's XML is malformed or nests too deeply; found before urdf-rs parses it, so that
    /// the position is exact and no input can exhaust the parser's stack.
    #[error("cannot parse URDF {}: line {line}, column {column}: {problem}", path.display())]
    Xml {
        /// The URDF file (or `<string>` when parsed from memory).
        path: PathBuf,
        /// 1-based line of the problem.
        line: u32,
        /// 1-based column (in characters) of the problem.
        column: u32,
        /// What is wrong.
        problem: XmlProblem,
    },
    /// Two links, or two joints, of a URDF share a name.
    #[error("{}: two {kind}s are named `{name}`; {kind} names must be unique", path.display())]
    DuplicateName {
        /// The URDF file.
        path: PathBuf,
        /// `link` or `joint`.
        kind: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A joint's parent or child link is not declared with `<link>`.
    #[error("{}: joint `{joint}` has {role} link `{link}`, which is not declared{}", path.display(), did_you_mean(suggestion.as_deref()))]
    UndeclaredLink {
        /// The URDF file.
        path: PathBuf,
        /// The joint naming the link.
        joint: String,
        /// `parent` or `child`.
        role: &'static str,
        /// The link name as written.
        link: String,
        /// The closest declared link name, when one is close.
        suggestion: Option<String>,
    },
    /// A moving joint is named like a coordinate or input of the robot's base.
    #[error("{}: joint `{joint}` has the name of a {base} base {what}; rename the joint (base names: {reserved})", path.display())]
    ReservedJointName {
        /// The URDF file.
        path: PathBuf,
        /// The joint.
        joint: String,
        /// The base kind.
        base: crate::BaseKind,
        /// `coordinate` or `input`.
        what: &'static str,
        /// The base's coordinate and input names.
        reserved: String,
    },
    /// The robot manifest is not valid TOML or does not match the manifest format.
    #[error("invalid robot manifest {}: {message}", path.display())]
    Manifest {
        /// The manifest file.
        path: PathBuf,
        /// What is wrong, with the field at fault.
        message: String,
    },
    /// A bare URDF was given without the tip link that ends the chain.
    #[error("{}: a bare URDF needs the tip link that ends the chain (--tip LINK, or tip_link in a scenario)", path.display())]
    MissingTipLink {
        /// The URDF file.
        path: PathBuf,
    },
    /// A link named by the user does not exist in the URDF.
    #[error("{}: link `{link}` ({role}) does not exist in the URDF", path.display())]
    UnknownLink {
        /// The URDF file.
        path: PathBuf,
        /// The missing link.
        link: String,
        /// Which role the link was asked to play (`base link`, `tip link`).
        role: &'static str,
    },
    /// An SRDF file is not well-formed XML, is not a `<robot>` document, or has an entry
    /// without a required attribute.
    #[error("cannot parse SRDF {}: line {line}, column {column}: {message}", path.display())]
    Srdf {
        /// The SRDF file (or `<string>` when parsed from memory).
        path: PathBuf,
        /// 1-based line of the problem.
        line: u32,
        /// 1-based column of the problem.
        column: u32,
        /// What is wrong.
        message: String,
    },
    /// A self-collision exclusion (an SRDF `<disable_collisions>` or the manifest's
    /// `collision.self_exclude`) names a link the URDF does not declare.
    #[error("{}: {field} names link `{link}`, which the URDF does not declare{}", path.display(), did_you_mean(suggestion.as_deref()))]
    UnknownPairLink {
        /// The SRDF or manifest file.
        path: PathBuf,
        /// Where in it (`line 12: <disable_collisions link2>`, `collision.self_exclude[1][0]`).
        field: String,
        /// The link name as written.
        link: String,
        /// The closest declared link name, when one is close.
        suggestion: Option<String>,
    },
    /// The tip link is not a descendant of the base link.
    #[error("{}: tip link `{tip}` is not below base link `{base}` in the URDF tree", path.display())]
    TipNotBelowBase {
        /// The URDF file.
        path: PathBuf,
        /// The base link.
        base: String,
        /// The tip link.
        tip: String,
    },
    /// A joint on the chain has a kind we cannot control (planar, floating, spherical) or is a mimic joint.
    #[error("{}: joint `{joint}` on the chain from `{base}` to `{tip}` is {kind}, which is not supported (only revolute, continuous, prismatic and fixed joints)", path.display())]
    UnsupportedJoint {
        /// The URDF file.
        path: PathBuf,
        /// The joint at fault.
        joint: String,
        /// Its kind as URDF names it.
        kind: String,
        /// Base link of the chain.
        base: String,
        /// Tip link of the chain.
        tip: String,
    },
    /// The URDF tree is not a tree (several roots, a link with two parents, a cycle).
    #[error("{}: {message}", path.display())]
    MalformedTree {
        /// The URDF file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A numeric field is NaN, infinite where a finite value is needed, or out of its range.
    #[error("{context}: field `{field}` is {}, {expected}", nullspace_fmt::Number(*.value))]
    InvalidValue {
        /// Where the value comes from (file, joint).
        context: String,
        /// The field at fault.
        field: String,
        /// The value found.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
    /// An override or option names a joint that is not on the chain.
    #[error(
        "{context}: joint `{joint}` is not a moving joint of the chain (moving joints: {known})"
    )]
    UnknownJoint {
        /// Where the name comes from.
        context: String,
        /// The unknown joint.
        joint: String,
        /// The joints that exist.
        known: String,
    },
    /// A ros2_control `joint_limits.yaml` could not be parsed or holds a bad value.
    #[error("{path}: {message}", path = .path.display())]
    JointLimitsFile {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the joint and field.
        message: String,
    },
    /// A vector passed to a kinematics routine has the wrong length.
    #[error("{what} has {found} entries, but the robot `{robot}` has {expected}")]
    DimensionMismatch {
        /// The robot.
        robot: String,
        /// Which vector (`q`, `v`, `data`).
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Length found.
        found: usize,
    },
    /// A link index names no link of the model (frames, frame Jacobians).
    #[error(
        "robot `{robot}` has no link {link}: it exposes {count} links (indices 0..{count}; \
         `link_index` finds one by name)"
    )]
    NoSuchLink {
        /// The robot.
        robot: String,
        /// The index asked for.
        link: usize,
        /// How many links the model exposes.
        count: usize,
    },
    /// Wheels were given to a base that is not driven by two wheels on one axle.
    #[error(
        "{context}: wheels belong to a `unicycle` (differential-drive) base, and this one is \
         `{base}`; remove [base.wheels] or make the base kind = \"unicycle\""
    )]
    WheelsOnBase {
        /// The manifest or robot.
        context: String,
        /// The base kind.
        base: crate::BaseKind,
    },
    /// A chain built by hand is not a tree ordered parent first ([`Robot::try_new`](crate::Robot::try_new)).
    #[error("robot `{robot}`: {message}")]
    InvalidTree {
        /// The robot.
        robot: String,
        /// What is wrong, with the joint or link at fault.
        message: String,
    },
    /// A mesh collision shape cannot be used and the manifest asks for strict geometry
    /// (`collision.strict_geometry = true`); otherwise it is a
    /// [`LoadWarning`](crate::LoadWarning).
    #[error("{0}")]
    Mesh(Box<MeshIssue>),
    /// A state vector contains NaN or infinity.
    #[error("{what}[{index}] (`{name}`) is {}; kinematics needs finite values", nullspace_fmt::Number(*.value))]
    NonFinite {
        /// Which vector.
        what: &'static str,
        /// Index of the bad entry.
        index: usize,
        /// Name of the coordinate or input.
        name: String,
        /// The value.
        value: f64,
    },
}

/// A `<collision><geometry><mesh>` of a URDF that could not be used: where it is and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "{}: link `{link}` <collision><geometry><mesh {field}>: `{filename}`: {problem}",
    urdf.display()
)]
pub struct MeshIssue {
    /// The URDF file.
    pub urdf: PathBuf,
    /// The link whose collision shape it is.
    pub link: String,
    /// The attribute at fault: `filename` or `scale`.
    pub field: &'static str,
    /// The `filename` attribute as written.
    pub filename: String,
    /// What is wrong.
    pub problem: MeshProblem,
}

/// Why a mesh file gave no collision shape (see [`MeshIssue`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MeshProblem {
    /// No file at any place the name can mean.
    #[error("no such file (looked for {})", paths(tried))]
    NotFound {
        /// Every path tried, in order.
        tried: Vec<PathBuf>,
    },
    /// A `package://` name with no search path to look in.
    #[error(
        "package `{package}` not found: no search path (set `mesh_paths` in robot.toml or \
         ROS_PACKAGE_PATH to a folder holding `{package}`)"
    )]
    NoSearchPath {
        /// The package named.
        package: String,
    },
    /// A `package://` or `model://` name without a package, or with `..`, `.` or a root in it,
    /// which would reach outside the package's folder.
    #[error(
        "`{scheme}://PACKAGE/FILE` must name a package and a file inside it (no `..`, `.` or \
         leading `/`)"
    )]
    OutsidePackage {
        /// The scheme.
        scheme: String,
    },
    /// A URI scheme other than `package://`, `model://` and `file://`.
    #[error(
        "unsupported URI scheme `{scheme}://` (package://, model://, file:// and paths are read)"
    )]
    UnsupportedUri {
        /// The scheme.
        scheme: String,
    },
    /// The file exists but could not be read.
    #[error("cannot read {}: {message}", path.display())]
    Unreadable {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        message: String,
    },
    /// The file's extension is not a mesh format we read.
    #[error("{}: unsupported mesh format `{extension}` (STL, OBJ and COLLADA .dae are read)", path.display())]
    UnsupportedFormat {
        /// The file.
        path: PathBuf,
        /// Its extension.
        extension: String,
    },
    /// The file could not be parsed.
    #[error("{} is not a valid {format} file: {message}", path.display())]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// The format its extension names.
        format: &'static str,
        /// What the parser said.
        message: String,
    },
    /// The file parsed but holds no vertex, or a vertex that is not finite.
    #[error("{} has {what}", path.display())]
    NoGeometry {
        /// The file.
        path: PathBuf,
        /// `no vertices` or `a non-finite vertex`.
        what: &'static str,
    },
    /// A scaled vertex lies farther than [`MAX_GEOMETRY_EXTENT`](crate::MAX_GEOMETRY_EXTENT)
    /// from the mesh's frame.
    #[error(
        "{}: at scale [{}], a vertex lies {} m from the mesh's frame, beyond the {} m a collision \
         shape may reach; check the scale (a mesh in millimetres takes 0.001)",
        path.display(), scale.map(nullspace_fmt::Number).map(|n| n.to_string()).join(" "),
        nullspace_fmt::Number(*coordinate), nullspace_fmt::Number(crate::MAX_GEOMETRY_EXTENT)
    )]
    OutOfRange {
        /// The file.
        path: PathBuf,
        /// The scale applied.
        scale: [f64; 3],
        /// The coordinate out of range.
        coordinate: f64,
    },
    /// The `scale` attribute is not three non-zero, finite numbers (a negative one mirrors
    /// the mesh; a zero one flattens it).
    #[error(
        "scale [{} {} {}] must be three non-zero, finite numbers (a negative one mirrors the \
         mesh; a zero one would flatten it)",
        nullspace_fmt::Number(scale[0]), nullspace_fmt::Number(scale[1]), nullspace_fmt::Number(scale[2])
    )]
    InvalidScale {
        /// The scale as read.
        scale: [f64; 3],
    },
}

impl MeshProblem {
    /// A mesh file that could not be read.
    #[cfg(feature = "urdf")]
    pub(crate) fn unreadable(err: &crate::FileError) -> Self {
        let path = err.path().to_path_buf();
        let text = err.to_string();
        let message = text
            .strip_prefix(&format!("{}: ", path.display()))
            .unwrap_or(&text)
            .to_string();
        MeshProblem::Unreadable { path, message }
    }
}

fn paths(tried: &[PathBuf]) -> String {
    let list: Vec<String> = tried.iter().map(|p| p.display().to_string()).collect();
    list.join(", ")
}

/// What the pre-scan of a URDF's XML found wrong (see [`KinematicsError::Xml`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum XmlProblem {
    /// Elements nest deeper than the limit.
    #[error("elements nest more than {max} levels deep (real URDFs nest fewer than 10)")]
    TooDeep {
        /// The deepest nesting accepted.
        max: usize,
    },
    /// An element follows the root element.
    #[error(
        "a second root element `<{name}>` after `</{root}>`; a URDF has exactly one root element"
    )]
    SecondRoot {
        /// The element found after the root.
        name: String,
        /// The root element.
        root: String,
    },
    /// An end tag does not match the innermost open element.
    #[error("`</{found}>` closes `<{expected}>`, opened at line {line}, column {column}")]
    MismatchedEnd {
        /// The end tag found.
        found: String,
        /// The element it should have closed.
        expected: String,
        /// Line of the open tag.
        line: u32,
        /// Column of the open tag.
        column: u32,
    },
    /// An end tag with no element open.
    #[error("`</{name}>` closes no open element")]
    UnexpectedEnd {
        /// The end tag found.
        name: String,
    },
    /// The document ends while an element is open (reported at its start tag).
    #[error("`<{name}>` is never closed")]
    Unclosed {
        /// The open element.
        name: String,
    },
    /// The document ends inside a tag, comment, CDATA section or processing instruction.
    #[error("the document ends inside {what} started here")]
    Unterminated {
        /// What was being read.
        what: &'static str,
    },
    /// The document has no element at all.
    #[error("no root element (expected `<robot>`)")]
    NoRoot,
    /// The text breaks an XML tokenizer rule.
    #[error("{0}")]
    Syntax(&'static str),
}

fn did_you_mean(suggestion: Option<&str>) -> String {
    suggestion.map_or_else(String::new, |s| format!(" (did you mean `{s}`?)"))
}
