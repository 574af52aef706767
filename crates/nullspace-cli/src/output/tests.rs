use std::fs;
use std::path::{Path, PathBuf};

use super::*;

fn files(tag: &str) -> Vec<(PathBuf, Vec<u8>)> {
    vec![
        (PathBuf::from("a/summary.json"), tag.as_bytes().to_vec()),
        (PathBuf::from("table.md"), tag.as_bytes().to_vec()),
    ]
}

fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn writes_nested_files_and_removes_only_the_earlier_runs_files() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("deep/out");
    let mut first = files("1");
    first.push((PathBuf::from("b/old.svg"), b"1".to_vec()));
    let written = write_all(&dir, &first).unwrap();
    assert_eq!(written.len(), 3);
    assert_eq!(fs::read(dir.join("a/summary.json")).unwrap(), b"1");
    write_all(&dir, &files("2")).unwrap();
    assert_eq!(fs::read(dir.join("table.md")).unwrap(), b"2");
    // The earlier run's file this run does not write is gone, with its emptied folder.
    assert!(!dir.join("b").exists());
    assert_eq!(names(&dir), [MARKER, "a", "table.md"]);
    assert_eq!(names(&root.path().join("deep")), ["out"]);
}

#[test]
fn files_the_marker_does_not_list_are_kept() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("out");
    write_all(&dir, &files("1")).unwrap();
    fs::write(dir.join("notes.txt"), b"mine").unwrap();
    fs::write(dir.join("a/remark.txt"), b"mine too").unwrap();
    fs::create_dir(dir.join("analysis")).unwrap();
    write_all(&dir, &files("2")).unwrap();
    assert_eq!(fs::read(dir.join("notes.txt")).unwrap(), b"mine");
    assert_eq!(fs::read(dir.join("a/remark.txt")).unwrap(), b"mine too");
    assert!(dir.join("analysis").is_dir());
    assert_eq!(fs::read(dir.join("a/summary.json")).unwrap(), b"2");
    // A run that writes less keeps them too, and the folder they are in.
    write_all(&dir, &[(PathBuf::from("table.md"), b"3".to_vec())]).unwrap();
    assert!(!dir.join("a/summary.json").exists());
    assert_eq!(fs::read(dir.join("a/remark.txt")).unwrap(), b"mine too");
}

#[test]
fn a_folder_without_the_marker_is_never_written() {
    for (existing, expected) in [
        ("notes.txt", "no .nullspace-output marker"),
        // A summary.json alone does not make a folder ours.
        ("summary.json", "no .nullspace-output marker"),
    ] {
        let root = tempfile::tempdir().unwrap();
        fs::write(root.path().join(existing), b"mine").unwrap();
        fs::write(root.path().join("thesis.tex"), b"mine").unwrap();
        let err = write_all(root.path(), &files("1")).unwrap_err().to_string();
        assert!(err.contains(expected), "{err}");
        assert!(err.contains("thesis.tex"), "{err}");
        assert_eq!(fs::read(root.path().join(existing)).unwrap(), b"mine");
        assert_eq!(names(root.path()).len(), 2);
    }
    let root = tempfile::tempdir().unwrap();
    let file = root.path().join("notes.txt");
    fs::write(&file, b"mine").unwrap();
    assert!(write_all(&file, &files("1")).is_err());
    assert_eq!(fs::read(&file).unwrap(), b"mine");
}

#[test]
fn a_users_file_where_a_run_would_write_is_refused() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("out");
    write_all(&dir, &[(PathBuf::from("table.md"), b"1".to_vec())]).unwrap();
    // The earlier run wrote no a/summary.json; the user's is not ours to replace, nor is a
    // folder of theirs where a file goes, nor a file where a folder goes.
    for (path, make_dir) in [("a/summary.json", false), ("table.md", true), ("a", false)] {
        let _ = fs::remove_file(dir.join("table.md"));
        let _ = fs::remove_dir_all(dir.join("a"));
        if make_dir {
            fs::create_dir_all(dir.join(path)).unwrap();
        } else {
            if let Some(parent) = Path::new(path).parent() {
                fs::create_dir_all(dir.join(parent)).unwrap();
            }
            fs::write(dir.join(path), b"mine").unwrap();
        }
        let before = fs::read(dir.join(MARKER)).unwrap();
        let err = write_all(&dir, &files("2")).unwrap_err().to_string();
        assert!(err.contains("not a file nullspace wrote"), "{path}: {err}");
        assert_eq!(fs::read(dir.join(MARKER)).unwrap(), before, "{path}");
        if !make_dir {
            assert_eq!(fs::read(dir.join(path)).unwrap(), b"mine", "{path}");
        }
        assert!(!dir.join(STAGING).exists());
    }
}

#[test]
fn an_earlier_runs_folder_can_become_a_file() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("out");
    write_all(&dir, &[(PathBuf::from("x/y"), b"1".to_vec())]).unwrap();
    write_all(&dir, &[(PathBuf::from("x"), b"2".to_vec())]).unwrap();
    assert_eq!(fs::read(dir.join("x")).unwrap(), b"2");
}

#[test]
fn a_marker_from_before_markers_listed_files_keeps_what_the_run_does_not_write() {
    let root = tempfile::tempdir().unwrap();
    fs::write(root.path().join(MARKER), b"").unwrap();
    fs::write(root.path().join("table.md"), b"old").unwrap();
    fs::write(root.path().join("stale.svg"), b"old").unwrap();
    write_all(root.path(), &files("1")).unwrap();
    assert_eq!(fs::read(root.path().join("table.md")).unwrap(), b"1");
    assert_eq!(fs::read(root.path().join("stale.svg")).unwrap(), b"old");
}

#[test]
fn a_marker_nullspace_did_not_write_is_refused() {
    let root = tempfile::tempdir().unwrap();
    fs::write(root.path().join(MARKER), b"mine").unwrap();
    let err = write_all(root.path(), &files("1")).unwrap_err().to_string();
    assert!(err.contains("not one nullspace wrote"), "{err}");
    assert_eq!(names(root.path()), [MARKER]);
}

#[cfg(unix)]
#[test]
fn the_folder_itself_is_never_replaced_so_a_mount_point_works() {
    use std::os::unix::fs::MetadataExt;
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("out");
    fs::create_dir(&dir).unwrap();
    let inode = fs::metadata(&dir).unwrap().ino();
    write_all(&dir, &files("1")).unwrap();
    write_all(&dir, &files("2")).unwrap();
    assert_eq!(fs::metadata(&dir).unwrap().ino(), inode);
    assert_eq!(names(root.path()), ["out"]);
}

#[test]
fn a_failed_write_leaves_nothing_new_and_the_earlier_output_whole() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("new/out");
    // A file and a folder of the same name cannot both be written.
    let clash = vec![
        (PathBuf::from("x"), b"1".to_vec()),
        (PathBuf::from("x/y"), b"2".to_vec()),
    ];
    assert!(write_all(&dir, &clash).is_err());
    assert!(!root.path().join("new").exists());
    assert_eq!(fs::read_dir(root.path()).unwrap().count(), 0);
    write_all(&dir, &files("1")).unwrap();
    assert!(write_all(&dir, &clash).is_err());
    assert_eq!(fs::read(dir.join("table.md")).unwrap(), b"1");
    assert_eq!(names(&dir), [MARKER, "a", "table.md"]);
}

#[test]
fn paths_that_leave_the_folder_are_refused() {
    let root = tempfile::tempdir().unwrap();
    for bad in ["../x", "/etc/x", "a/../../x", MARKER] {
        let err = write_all(root.path(), &[(PathBuf::from(bad), b"1".to_vec())]).unwrap_err();
        assert!(err.to_string().contains("cannot hold"), "{bad}: {err}");
    }
    assert_eq!(fs::read_dir(root.path()).unwrap().count(), 0);
}

#[test]
fn concurrent_writers_each_leave_one_complete_output() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("out");
    std::thread::scope(|scope| {
        for t in 0..8 {
            let dir = &dir;
            scope.spawn(move || {
                for round in 0..20 {
                    write_all(dir, &files(&format!("{t}-{round}"))).unwrap();
                }
            });
        }
    });
    let summary = fs::read(dir.join("a/summary.json")).unwrap();
    assert_eq!(summary, fs::read(dir.join("table.md")).unwrap());
    assert_eq!(names(&dir), [MARKER, "a", "table.md"]);
    assert_eq!(fs::read_dir(root.path()).unwrap().count(), 1);
}

#[test]
fn a_marker_listing_paths_outside_the_folder_is_refused() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("out");
    let outside = root.path().join("thesis.tex");
    fs::write(&outside, b"mine").unwrap();
    for listed in [
        "../thesis.tex",
        outside.to_str().unwrap(),
        "a/../../thesis.tex",
        ".nullspace-staging",
    ] {
        fs::create_dir_all(&dir).unwrap();
        let marker = format!("{{\"nullspace\": \"0.1.0\", \"files\": [{listed:?}]}}");
        fs::write(dir.join(MARKER), marker).unwrap();
        let err = write_all(&dir, &files("1")).unwrap_err().to_string();
        assert!(
            err.contains("not a file inside the folder"),
            "{listed}: {err}"
        );
        assert_eq!(fs::read(&outside).unwrap(), b"mine");
    }
}

#[cfg(unix)]
#[test]
fn nothing_is_reached_through_a_symbolic_link() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("out");
    let archive = root.path().join("archive");
    write_all(&dir, &[(PathBuf::from("qp/summary.json"), b"1".to_vec())]).unwrap();
    // The user archives the run's folder and leaves a link in its place.
    fs::rename(dir.join("qp"), &archive).unwrap();
    std::os::unix::fs::symlink(&archive, dir.join("qp")).unwrap();
    write_all(&dir, &[(PathBuf::from("table.md"), b"2".to_vec())]).unwrap();
    assert_eq!(fs::read(archive.join("summary.json")).unwrap(), b"1");
    // A link planted where the marker is written is replaced, not written through.
    let victim = root.path().join("victim.txt");
    fs::write(&victim, b"mine").unwrap();
    std::os::unix::fs::symlink(&victim, dir.join(format!("{MARKER}.new"))).unwrap();
    write_all(&dir, &[(PathBuf::from("table.md"), b"3".to_vec())]).unwrap();
    assert_eq!(fs::read(&victim).unwrap(), b"mine");
    assert_eq!(fs::read(dir.join("table.md")).unwrap(), b"3");
}

#[test]
fn a_staging_folder_that_is_not_ours_is_kept() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("out");
    write_all(&dir, &files("1")).unwrap();
    fs::create_dir(dir.join(STAGING)).unwrap();
    fs::write(dir.join(STAGING).join("mine.txt"), b"mine").unwrap();
    let err = write_all(&dir, &files("2")).unwrap_err().to_string();
    assert!(err.contains("did not make"), "{err}");
    assert_eq!(
        fs::read(dir.join(STAGING).join("mine.txt")).unwrap(),
        b"mine"
    );
    // One left by a run that died is ours, and cleared.
    fs::remove_dir_all(dir.join(STAGING)).unwrap();
    fs::create_dir(dir.join(STAGING)).unwrap();
    fs::write(dir.join(STAGING).join(STAGING_OWNER), b"").unwrap();
    write_all(&dir, &files("3")).unwrap();
    assert!(!dir.join(STAGING).exists());
    let marker = fs::read_to_string(dir.join(MARKER)).unwrap();
    assert!(marker.contains("\"complete\": true"), "{marker}");
}
