//! Every mesh input is bounded: nesting, size against the triangle count, scale, and the file
//! itself (a regular file under the cap, inside its package).

use std::path::Path;

use nullspace_kinematics::{
    FileError, MAX_GEOMETRY_EXTENT, MAX_XML_DEPTH, MeshOptions, MeshPoints, MeshProblem,
    SrdfDocument, check_regular_file, read_bytes,
};

use super::files::{binary_stl, cuboid, dae};

/// `dae` with `depth` nested `<node>` elements in its visual scene.
fn nested_dae(depth: usize) -> String {
    let text = dae(&cuboid([0.1, 0.2, 0.3]), 1.0);
    let at = text.find("</COLLADA>").unwrap();
    let nodes = "<node>".repeat(depth) + &"</node>".repeat(depth);
    format!(
        "{}<library_nodes>{nodes}</library_nodes>{}",
        &text[..at],
        &text[at..]
    )
}

/// Runs `f` on a thread with the default 2 MiB stack of spawned (and sweep) threads.
fn on_a_small_stack(f: impl FnOnce() + Send + 'static) {
    std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(f)
        .unwrap()
        .join()
        .expect("no overflow, no panic");
}

#[test]
fn deep_xml_is_refused_before_a_parser_recurses_into_it() {
    on_a_small_stack(|| {
        for depth in [5_000, 20_000] {
            let err =
                MeshPoints::parse(nested_dae(depth).as_bytes(), "deep.dae".as_ref(), [1.0; 3])
                    .unwrap_err();
            assert!(
                err.to_string()
                    .contains(&format!("nest more than {MAX_XML_DEPTH} levels")),
                "{err}"
            );
            let srdf = format!(
                "<robot name=\"r\">\n{}{}</robot>",
                "<a>".repeat(depth),
                "</a>".repeat(depth)
            );
            let err = SrdfDocument::parse(&srdf, "deep.srdf")
                .unwrap_err()
                .to_string();
            assert!(err.contains("deep.srdf: line 2, column"), "{err}");
            assert!(err.contains("levels deep"), "{err}");
        }
        // Nesting up to the limit still reads (the deepest element is one of COLLADA's own).
        let shallow = nested_dae(MAX_XML_DEPTH - 3);
        assert!(MeshPoints::parse(shallow.as_bytes(), "ok.dae".as_ref(), [1.0; 3]).is_ok());
    });
}

#[test]
fn a_binary_stl_must_be_as_long_as_its_triangle_count_says() {
    let mut stl = binary_stl(&cuboid([0.1, 0.2, 0.3]));
    assert!(MeshPoints::parse(&stl, "box.stl".as_ref(), [1.0; 3]).is_ok());
    for claimed in [u32::MAX, 13, 11] {
        stl[80..84].copy_from_slice(&claimed.to_le_bytes());
        let err = MeshPoints::parse(&stl, "box.stl".as_ref(), [1.0; 3]).unwrap_err();
        let text = err.to_string();
        assert!(matches!(err, MeshProblem::Corrupt { .. }), "{text}");
        assert!(
            text.contains(&format!("counts {claimed} triangles")),
            "{text}"
        );
        assert!(
            text.contains(&format!("the file has {} bytes", stl.len())),
            "{text}"
        );
    }
    assert!(MeshPoints::parse(&stl[..40], "short.stl".as_ref(), [1.0; 3]).is_err());
}

#[test]
fn a_binary_stl_whose_header_starts_with_solid_is_binary() {
    // Exporters write `solid` into binary headers; the size decides, as in coal and assimp.
    let mut stl = binary_stl(&cuboid([0.1, 0.2, 0.3]));
    stl[..11].copy_from_slice(b"solid part\n");
    let mesh = MeshPoints::parse(&stl, "part.stl".as_ref(), [1.0; 3]).unwrap();
    assert_eq!(mesh.points().len(), 8);
}

#[test]
fn a_scale_that_places_vertices_out_of_range_is_named() {
    let stl = binary_stl(&cuboid([0.1, 0.2, 0.3]));
    let err = MeshPoints::parse(&stl, "box.stl".as_ref(), [1e155; 3]).unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, MeshProblem::OutOfRange { .. }), "{text}");
    assert!(
        text.contains("box.stl") && text.contains("scale [1e155 1e155 1e155]"),
        "{text}"
    );
    assert!(text.contains(&format!("{MAX_GEOMETRY_EXTENT} m")), "{text}");
    // Millimetres and metres at ordinary scales pass.
    assert!(MeshPoints::parse(&stl, "box.stl".as_ref(), [1e-3; 3]).is_ok());
}

#[test]
fn package_names_stay_inside_their_package() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("pkg/meshes")).unwrap();
    std::fs::write(dir.path().join("secret.stl"), b"x").unwrap();
    let options = MeshOptions {
        search_paths: vec![dir.path().join("pkg")],
        ..MeshOptions::default()
    };
    for name in [
        "package://pkg/../secret.stl",
        "package://pkg/meshes/../../secret.stl",
        "package://../secret.stl",
        "package:///secret.stl",
        "model://pkg//etc/passwd",
    ] {
        let err = options.resolve(name, dir.path()).unwrap_err();
        assert!(
            matches!(err, MeshProblem::OutsidePackage { .. }),
            "{name}: {err}"
        );
    }
}

#[cfg(unix)]
#[test]
fn what_is_not_a_regular_file_says_what_it_is() {
    let dir = tempfile::tempdir().unwrap();
    let link = |name: &str, to: &Path| {
        let path = dir.path().join(name);
        std::os::unix::fs::symlink(to, &path).unwrap();
        path
    };
    let zero = link("zero.stl", Path::new("/dev/zero"));
    let loop_a = link("a.stl", &dir.path().join("b.stl"));
    link("b.stl", &loop_a);
    std::fs::create_dir(dir.path().join("folder.stl")).unwrap();
    let options = MeshOptions::default();
    for (name, expected) in [
        ("zero.stl", "is a device"),
        ("a.stl", "loop of symbolic links"),
        ("folder.stl", "is a folder"),
    ] {
        let err = options.resolve(name, dir.path()).unwrap_err().to_string();
        assert!(err.contains(expected), "{name}: {err}");
        let err = MeshPoints::read(&dir.path().join(name), [1.0; 3]).unwrap_err();
        assert!(err.to_string().contains(expected), "{name}: {err}");
    }
    assert!(matches!(
        check_regular_file(&zero),
        Err(FileError::NotRegular { kind: "device", .. })
    ));
    let big = dir.path().join("big.stl");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(5 << 20)
        .unwrap();
    let err = read_bytes(&big, 4 << 20, "a mesh").unwrap_err().to_string();
    assert!(
        err.contains("is 5 MiB, more than the 4 MiB a mesh may have"),
        "{err}"
    );
}

#[test]
fn a_collada_count_larger_than_its_file_is_refused_before_the_reader_allocates() {
    let text = dae(&cuboid([0.1, 0.2, 0.3]), 1.0);
    for (from, to) in [
        ("count=\"36\"", "count=\"2800000000\""),
        ("stride=\"3\"", "stride=\"4000000000\""),
    ] {
        assert!(text.contains(from), "{from}");
        let lying = text.replacen(from, to, 1);
        let err = MeshPoints::parse(lying.as_bytes(), "lie.dae".as_ref(), [1.0; 3]).unwrap_err();
        assert!(
            err.to_string()
                .contains("counts more elements than the file's"),
            "{err}"
        );
    }
}
