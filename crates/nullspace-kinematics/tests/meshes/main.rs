//! Mesh collision shapes of URDFs: every format real URDFs ship (binary and ASCII STL, OBJ,
//! COLLADA) read with their scale, `package://` and relative names resolved through explicit
//! search paths (no environment), a missing or corrupt mesh a warning or, strict, an error,
//! and no bytes whatever making the loader panic.

use std::path::{Path, PathBuf};

use nalgebra::{Point3, Vector3};
use nullspace_kinematics::{
    BaseKind, KinematicsError, LoadWarning, MeshOptions, MeshPoints, MeshProblem, Primitive, Robot,
    UrdfDocument,
};
use proptest::prelude::*;

mod bounds;
mod files;

use files::{ascii_stl, binary_stl, cuboid, dae, obj};

fn extents(mesh: &MeshPoints) -> Vector3<f64> {
    mesh.extents()
}

fn close(a: Vector3<f64>, b: Vector3<f64>) -> bool {
    (a - b).amax() < 1e-6
}

#[test]
fn every_format_loads_with_its_scale() {
    let dir = tempfile::tempdir().unwrap();
    let cube = cuboid([0.1, 0.2, 0.3]);
    let files: [(&str, Vec<u8>); 5] = [
        ("binary.stl", binary_stl(&cube)),
        ("ascii.STL", ascii_stl(&cube).into_bytes()),
        ("mesh.obj", obj(&cube).into_bytes()),
        ("metres.dae", dae(&cube, 1.0).into_bytes()),
        // The same box in millimetres, through COLLADA's <unit>.
        (
            "millimetres.dae",
            dae(&cuboid([100.0, 200.0, 300.0]), 0.001).into_bytes(),
        ),
    ];
    for (name, bytes) in &files {
        let path = dir.path().join(name);
        std::fs::write(&path, bytes).unwrap();
        let mesh = MeshPoints::read(&path, [1.0; 3]).unwrap();
        assert_eq!(mesh.points().len(), 8, "{name}: duplicates merged");
        assert!(
            close(extents(&mesh), Vector3::new(0.1, 0.2, 0.3)),
            "{name}: {:?}",
            extents(&mesh)
        );
        let scaled = MeshPoints::read(&path, [2.0, 1.0, 0.5]).unwrap();
        assert!(
            close(extents(&scaled), Vector3::new(0.2, 0.2, 0.15)),
            "{name}: {:?}",
            extents(&scaled)
        );
        assert_eq!(scaled.path(), path);
    }
}

/// A one-link URDF in `dir` whose link carries `<mesh {attributes}/>`.
fn urdf_with_mesh(dir: &Path, attributes: &str) -> PathBuf {
    let path = dir.join("robot.urdf");
    std::fs::write(
        &path,
        format!(
            r#"<robot name="m"><link name="base"/><link name="arm">
            <collision><origin xyz="0 0 0.5"/><geometry><mesh {attributes}/></geometry></collision>
            <collision><geometry><sphere radius="0.1"/></geometry></collision></link>
            <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
            <limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>"#
        ),
    )
    .unwrap();
    path
}

fn load(urdf: &Path, options: &MeshOptions) -> Result<Robot, KinematicsError> {
    let doc = UrdfDocument::read(urdf)?;
    Robot::from_urdf_tips_with(&doc, "base", &["arm"], BaseKind::Fixed, options)
}

#[test]
fn package_and_relative_names_resolve_through_the_search_paths() {
    let dir = tempfile::tempdir().unwrap();
    let share = dir.path().join("share");
    let package = share.join("my_robot_description");
    std::fs::create_dir_all(package.join("meshes")).unwrap();
    std::fs::write(
        package.join("meshes/arm.stl"),
        binary_stl(&cuboid([0.1; 3])),
    )
    .unwrap();
    let urdf_dir = dir.path().join("urdf");
    std::fs::create_dir_all(urdf_dir.join("meshes")).unwrap();
    std::fs::write(urdf_dir.join("meshes/local.obj"), obj(&cuboid([0.2; 3]))).unwrap();

    let name = "package://my_robot_description/meshes/arm.stl";
    let in_share = MeshOptions {
        search_paths: vec![dir.path().join("elsewhere"), share.clone()],
        ..MeshOptions::default()
    };
    assert_eq!(
        in_share.resolve(name, &urdf_dir).unwrap(),
        package.join("meshes/arm.stl")
    );
    // A search path may be the package folder itself.
    let the_package = MeshOptions {
        search_paths: vec![package.clone()],
        ..MeshOptions::default()
    };
    assert_eq!(
        the_package.resolve(name, &urdf_dir).unwrap(),
        package.join("meshes/arm.stl")
    );
    assert_eq!(
        in_share
            .resolve("model://my_robot_description/meshes/arm.stl", &urdf_dir)
            .unwrap(),
        package.join("meshes/arm.stl")
    );
    // Relative names: the URDF's folder first, then the search paths.
    assert_eq!(
        in_share.resolve("meshes/local.obj", &urdf_dir).unwrap(),
        urdf_dir.join("meshes/local.obj")
    );
    assert_eq!(
        in_share
            .resolve("my_robot_description/meshes/arm.stl", &urdf_dir)
            .unwrap(),
        package.join("meshes/arm.stl")
    );
    let absolute = package.join("meshes/arm.stl");
    let uri = format!("file://{}", absolute.display());
    assert_eq!(in_share.resolve(&uri, &urdf_dir).unwrap(), absolute);

    // Not found: every candidate is named.
    match in_share.resolve("package://other/meshes/x.stl", &urdf_dir) {
        Err(MeshProblem::NotFound { tried }) => assert_eq!(
            tried,
            [
                dir.path().join("elsewhere/other/meshes/x.stl"),
                share.join("other/meshes/x.stl")
            ]
        ),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        MeshOptions::default().resolve(name, &urdf_dir),
        Err(MeshProblem::NoSearchPath { package }) if package == "my_robot_description"
    ));
    assert!(matches!(
        in_share.resolve("https://example.org/arm.stl", &urdf_dir),
        Err(MeshProblem::UnsupportedUri { scheme }) if scheme == "https"
    ));

    // Through a URDF: the mesh is a shape of its link, at its origin, scaled.
    std::fs::copy(package.join("meshes/arm.stl"), urdf_dir.join("arm.stl")).unwrap();
    let urdf = urdf_with_mesh(&urdf_dir, &format!(r#"filename="{name}" scale="1 2 3""#));
    let robot = load(&urdf, &in_share).unwrap();
    assert!(robot.warnings().is_empty(), "{:?}", robot.warnings());
    let shapes = robot.collision_shapes();
    assert_eq!(shapes.len(), 2);
    let Primitive::Mesh(mesh) = &shapes[0].primitive else {
        panic!("{:?}", shapes[0]);
    };
    assert_eq!(robot.chain().links[shapes[0].link].name, "arm");
    assert_eq!(shapes[0].origin.translation.z, 0.5);
    assert!(close(mesh.extents(), Vector3::new(0.1, 0.2, 0.3)));
    assert_eq!(
        mesh.max_hull_vertices(),
        Some(nullspace_kinematics::DEFAULT_MAX_HULL_VERTICES)
    );
}

#[test]
fn a_missing_mesh_is_a_warning_naming_link_and_file_or_strict_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = urdf_with_mesh(dir.path(), r#"filename="meshes/gone.stl""#);
    let robot = load(&urdf, &MeshOptions::default()).unwrap();
    assert_eq!(robot.collision_shapes().len(), 1, "the sphere stays");
    let [LoadWarning::MeshSkipped(issue)] = robot.warnings() else {
        panic!("{:?}", robot.warnings());
    };
    assert_eq!(issue.link, "arm");
    assert_eq!(issue.field, "filename");
    assert_eq!(issue.urdf, urdf);
    assert!(
        matches!(&issue.problem, MeshProblem::NotFound { tried } if tried == &[dir.path().join("meshes/gone.stl")])
    );
    let text = robot.warnings()[0].to_string();
    for needle in [
        "link `arm`",
        "meshes/gone.stl",
        "robot.urdf",
        "strict_geometry",
    ] {
        assert!(text.contains(needle), "{needle}: {text}");
    }

    let strict = MeshOptions {
        strict: true,
        ..MeshOptions::default()
    };
    let err = load(&urdf, &strict).unwrap_err();
    let KinematicsError::Mesh(issue) = &err else {
        panic!("{err}");
    };
    assert_eq!(issue.link, "arm");
    assert!(err.to_string().contains("no such file"), "{err}");

    // A bad scale names the `scale` field.
    std::fs::create_dir_all(dir.path().join("meshes")).unwrap();
    std::fs::write(
        dir.path().join("meshes/ok.stl"),
        ascii_stl(&cuboid([0.1; 3])),
    )
    .unwrap();
    let urdf = urdf_with_mesh(dir.path(), r#"filename="meshes/ok.stl" scale="1 0 1""#);
    let err = load(&urdf, &strict).unwrap_err();
    assert!(
        matches!(&err, KinematicsError::Mesh(issue) if issue.field == "scale"),
        "{err}"
    );
    assert!(err.to_string().contains("<mesh scale>"), "{err}");
    // A cap on hull vertices travels with the points.
    let urdf = urdf_with_mesh(dir.path(), r#"filename="meshes/ok.stl""#);
    let capped = MeshOptions {
        max_hull_vertices: Some(6),
        ..strict
    };
    let robot = load(&urdf, &capped).unwrap();
    let Primitive::Mesh(mesh) = &robot.collision_shapes()[0].primitive else {
        panic!();
    };
    assert_eq!(mesh.max_hull_vertices(), Some(6));
}

#[test]
fn a_corrupt_mesh_is_a_warning_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("meshes")).unwrap();
    for (name, bytes) in [
        ("meshes/bad.dae", &b"<COLLADA><library_geometries>"[..]),
        ("meshes/bad.stl", &b"\x01\x02\x03"[..]),
        ("meshes/bad.ply", &b"ply\nformat ascii 1.0\n"[..]),
        ("meshes/empty.obj", &b""[..]),
    ] {
        std::fs::write(dir.path().join(name), bytes).unwrap();
        let urdf = urdf_with_mesh(dir.path(), &format!(r#"filename="{name}""#));
        let robot = load(&urdf, &MeshOptions::default()).unwrap();
        assert_eq!(robot.warnings().len(), 1, "{name}");
        let text = robot.warnings()[0].to_string();
        assert!(text.contains(name), "{text}");
    }
}

#[test]
fn the_pr2s_missing_package_meshes_are_warnings() {
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/urdf/pr2.urdf"
    );
    let doc = UrdfDocument::read(urdf).unwrap();
    let robot = Robot::from_urdf_tips_with(
        &doc,
        "base_footprint",
        &["r_gripper_tool_frame"],
        BaseKind::Omnidirectional,
        &MeshOptions::default(),
    )
    .unwrap();
    assert!(!robot.warnings().is_empty());
    for warning in robot.warnings() {
        let LoadWarning::MeshSkipped(issue) = warning else {
            panic!("{warning}");
        };
        assert!(issue.filename.starts_with("package://example-robot-data/"));
        assert!(matches!(issue.problem, MeshProblem::NoSearchPath { .. }));
    }
}

#[test]
fn the_shipped_tiago_like_robot_has_mesh_collisions_in_every_format() {
    let robot = Robot::from_manifest(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../robots/tiago-like/robot.toml"
    ))
    .unwrap();
    assert!(robot.warnings().is_empty());
    let meshes: Vec<&MeshPoints> = robot
        .collision_shapes()
        .iter()
        .filter_map(|s| match &s.primitive {
            Primitive::Mesh(mesh) => Some(mesh),
            _ => None,
        })
        .collect();
    assert_eq!(meshes.len(), 7);
    for extension in ["stl", "obj", "dae"] {
        assert!(
            meshes
                .iter()
                .any(|m| m.path().extension().unwrap() == extension)
        );
    }
    // forearm.dae is in millimetres, upper_arm.obj a unit tube scaled by the URDF.
    let by_name = |name: &str| {
        meshes
            .iter()
            .find(|m| m.path().file_name().unwrap() == name)
            .unwrap()
            .extents()
    };
    assert!((by_name("forearm.dae").z - 0.28).abs() < 1e-6);
    assert!((by_name("upper_arm.obj") - Vector3::new(0.1, 0.1, 0.26)).amax() < 1e-6);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Any bytes, or a valid file cut short or with bytes flipped, give points or an error.
    #[test]
    fn no_bytes_make_the_mesh_reader_panic(
        garbage in prop::collection::vec(any::<u8>(), 0..600),
        cut in 0usize..2000,
        flips in prop::collection::vec((0usize..2000, any::<u8>()), 0..8),
    ) {
        let cube = cuboid([0.1, 0.2, 0.3]);
        let valid: [(&str, Vec<u8>); 4] = [
            ("a.stl", binary_stl(&cube)),
            ("a.stl", ascii_stl(&cube).into_bytes()),
            ("a.obj", obj(&cube).into_bytes()),
            ("a.dae", dae(&cube, 1.0).into_bytes()),
        ];
        for (name, bytes) in valid {
            let mut bytes = bytes[..cut.min(bytes.len())].to_vec();
            for (at, value) in &flips {
                if !bytes.is_empty() {
                    let i = at % bytes.len();
                    bytes[i] = *value;
                }
            }
            let _ = MeshPoints::parse(&bytes, name.as_ref(), [1.0; 3]);
            let _ = MeshPoints::parse(&garbage, name.as_ref(), [1.0; 3]);
        }
        if let Ok(mesh) = MeshPoints::parse(&garbage, "g.stl".as_ref(), [1.0; 3]) {
            prop_assert!(mesh.points().iter().all(|p: &Point3<f64>| p.iter().all(|x| x.is_finite())));
        }
    }
}

/// A box from the origin to `size`, not centred, so that a mirror moves its points.
fn offset_box(size: [f64; 3]) -> Vec<[[f64; 3]; 3]> {
    cuboid(size)
        .into_iter()
        .map(|t| {
            t.map(|v| {
                [
                    v[0] + size[0] / 2.0,
                    v[1] + size[1] / 2.0,
                    v[2] + size[2] / 2.0,
                ]
            })
        })
        .collect()
}

/// TIAGo Pro's gripper (`base_link_tc.stl`): a binary STL whose free-text header starts with
/// `solid` and whose triangle count, 3372 = 0x0D2C, holds a carriage return. Its size, 84 + 50 x
/// 3372, says binary, as coal, assimp and MuJoCo read it.
#[test]
fn a_binary_stl_whose_header_starts_with_solid_is_read_as_binary() {
    let one = offset_box([0.1, 0.2, 0.3]);
    let triangles: Vec<_> = one.iter().cycle().take(3372).copied().collect();
    let mut bytes = binary_stl(&triangles);
    let header = b"solid gripper exported by a CAD tool\n";
    bytes[..header.len()].copy_from_slice(header);
    assert_eq!(&bytes[80..84], &[0x2C, 0x0D, 0, 0]);
    let mesh = MeshPoints::parse(&bytes, "base_link_tc.stl".as_ref(), [1.0; 3]).unwrap();
    assert_eq!(mesh.points().len(), 8);
    assert!(close(extents(&mesh), Vector3::new(0.1, 0.2, 0.3)));
    // The same header on a file whose size disagrees with its count, and not text, is refused
    // naming both sizes.
    let err = MeshPoints::parse(&bytes[..bytes.len() - 7], "cut.stl".as_ref(), [1.0; 3]);
    let text = err.unwrap_err().to_string();
    assert!(
        text.contains("3372") && text.contains("truncated"),
        "{text}"
    );
}

/// TIAGo dual's left arm uses the right arm's meshes with `scale="1 -1 1"`: the points are
/// mirrored (and their hull is the mirrored hull), not refused.
#[test]
fn a_negative_scale_mirrors_the_mesh() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("meshes")).unwrap();
    let path = dir.path().join("meshes/arm.stl");
    std::fs::write(&path, binary_stl(&offset_box([0.1, 0.2, 0.3]))).unwrap();
    let plain = MeshPoints::read(&path, [1.0; 3]).unwrap();
    let mirrored = MeshPoints::read(&path, [1.0, -1.0, 1.0]).unwrap();
    assert!(close(extents(&plain), extents(&mirrored)));
    assert!(plain.points().iter().all(|p| p.y >= 0.0));
    assert!(mirrored.points().iter().all(|p| p.y <= 0.0));
    for p in plain.points() {
        let image = Point3::new(p.x, -p.y, p.z);
        assert!(
            mirrored.points().iter().any(|m| (m - image).norm() < 1e-7),
            "{p}"
        );
    }
    // In a URDF the mirrored link keeps its collision shape, with no warning.
    let urdf = urdf_with_mesh(dir.path(), r#"filename="meshes/arm.stl" scale="1 -1 1""#);
    let strict = MeshOptions {
        strict: true,
        ..MeshOptions::default()
    };
    let robot = load(&urdf, &strict).unwrap();
    assert!(robot.warnings().is_empty(), "{:?}", robot.warnings());
    let Primitive::Mesh(mesh) = &robot.collision_shapes()[0].primitive else {
        panic!("the mesh was dropped");
    };
    assert!(mesh.points().iter().all(|p| p.y <= 0.0));
    // A zero factor still flattens the mesh, and is refused naming the scale.
    let err = MeshPoints::read(&path, [1.0, 0.0, 1.0])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("scale [1 0 1]") && err.contains("non-zero"),
        "{err}"
    );
}
