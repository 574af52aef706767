//! Writing results all-or-nothing, also when several runs write to the same folder at once.
//!
//! A run's files are written into a staging folder of its own beside the target (its name is
//! unique to the process and the call), and the staging folder is then renamed onto the target
//! in one step. A previous output folder is first moved aside under a unique name and deleted
//! once the new one is in place. So the target always holds one run's complete output (the
//! last to finish wins), a failing run removes only its own staging folder, and nothing a run
//! wrote is ever mixed with another run's files.

use std::fs;
use std::io::{ErrorKind, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::CliError;

/// The file every output folder carries, so that a later run knows it may replace the folder.
pub const MARKER: &str = ".nullspace-output";

/// Files that mark a folder written by an earlier version (before the marker existed).
const LEGACY_MARKERS: [&str; 2] = ["summary.json", "comparison.json"];

/// How often installing may lose a race against other runs before giving up.
const INSTALL_ATTEMPTS: usize = 64;

/// Writes `files` (path relative to `dir`, contents) as the whole content of `dir`.
///
/// `dir` must not exist, be empty, or be an earlier output folder (it carries [`MARKER`], or
/// `summary.json` / `comparison.json`): anything else is refused, so that `--out .` cannot
/// replace a user's folder. Returns the paths written, under `dir`.
pub fn write_all(dir: &Path, files: &[(PathBuf, Vec<u8>)]) -> Result<Vec<PathBuf>, CliError> {
    check_replaceable(dir)?;
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| CliError::Output {
            path: dir.to_path_buf(),
            message: "names no folder (it ends in `..` or is a root)".into(),
        })?;
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let created_parent = create_parents(&parent)?;
    let staging = unique_sibling(&parent, &name, "staging");
    let result = stage(&staging, files).and_then(|()| install(&staging, dir, &parent, &name));
    if result.is_err() {
        let _ = fs::remove_dir_all(&staging);
        if let Some(folder) = created_parent {
            remove_empty_up_to(&parent, &folder);
        }
    }
    result?;
    Ok(files.iter().map(|(name, _)| dir.join(name)).collect())
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> CliError + '_ {
    move |source| CliError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Refuses to replace anything that is not an earlier output folder.
///
/// Other runs may be swapping the folder while we look (moved aside, then replaced by a
/// complete one), so a folder that looks foreign is looked at again a few times: a user's
/// folder looks foreign every time, a folder between two runs does not.
fn check_replaceable(dir: &Path) -> Result<(), CliError> {
    for _ in 0..8 {
        match fs::symlink_metadata(dir) {
            Ok(m) if m.is_dir() => {}
            Ok(_) => {
                return Err(CliError::Output {
                    path: dir.to_path_buf(),
                    message: "exists and is not a folder; choose another output folder".into(),
                });
            }
            Err(e) if e.kind() == ErrorKind::NotFound => return Ok(()),
            Err(e) => return Err(io_error(dir)(e)),
        }
        if std::iter::once(MARKER)
            .chain(LEGACY_MARKERS)
            .any(|f| dir.join(f).is_file())
        {
            return Ok(());
        }
        match fs::read_dir(dir) {
            Ok(entries) => {
                if entries.count() == 0 {
                    return Ok(());
                }
            }
            Err(e) if e.kind() == ErrorKind::NotFound => return Ok(()),
            Err(e) => return Err(io_error(dir)(e)),
        }
    }
    Err(CliError::Output {
        path: dir.to_path_buf(),
        message: format!(
            "exists and is not an output folder of nullspace (it has no {MARKER}, summary.json or \
             comparison.json), so it is not replaced; choose another output folder"
        ),
    })
}

/// Creates `parent` if needed; returns the outermost folder this call created.
fn create_parents(parent: &Path) -> Result<Option<PathBuf>, CliError> {
    if parent.exists() {
        return Ok(None);
    }
    let mut outermost = parent.to_path_buf();
    while let Some(up) = outermost
        .parent()
        .filter(|p| !p.as_os_str().is_empty() && !p.exists())
    {
        outermost = up.to_path_buf();
    }
    fs::create_dir_all(parent).map_err(io_error(parent))?;
    Ok(Some(outermost))
}

/// Removes the folders from `inner` up to `outermost` that are empty (never another run's files).
fn remove_empty_up_to(inner: &Path, outermost: &Path) {
    let mut folder = inner.to_path_buf();
    loop {
        if fs::remove_dir(&folder).is_err() || folder == outermost {
            return;
        }
        match folder.parent() {
            Some(up) => folder = up.to_path_buf(),
            None => return,
        }
    }
}

/// `parent/.name.role-PID-N`: unique to this process and this call.
fn unique_sibling(parent: &Path, name: &str, role: &str) -> PathBuf {
    static CALLS: AtomicUsize = AtomicUsize::new(0);
    let n = CALLS.fetch_add(1, Ordering::Relaxed);
    parent.join(format!(".{name}.{role}-{}-{n}", std::process::id()))
}

/// Writes every file (and the marker) into the fresh folder `staging`.
fn stage(staging: &Path, files: &[(PathBuf, Vec<u8>)]) -> Result<(), CliError> {
    fs::create_dir(staging).map_err(io_error(staging))?;
    let marker = (PathBuf::from(MARKER), Vec::new());
    for (name, contents) in files.iter().chain(std::iter::once(&marker)) {
        let target = staging.join(name);
        if let Some(folder) = target.parent() {
            fs::create_dir_all(folder).map_err(io_error(folder))?;
        }
        let mut file = fs::File::create(&target).map_err(io_error(&target))?;
        file.write_all(contents).map_err(io_error(&target))?;
        file.sync_all().map_err(io_error(&target))?;
    }
    Ok(())
}

/// Renames `staging` onto `dir`, moving an existing `dir` aside first (and deleting it after).
fn install(staging: &Path, dir: &Path, parent: &Path, name: &str) -> Result<(), CliError> {
    let mut displaced = Vec::new();
    let mut result = Err(CliError::Output {
        path: dir.to_path_buf(),
        message: format!("other runs replaced it {INSTALL_ATTEMPTS} times in a row; try again"),
    });
    for _ in 0..INSTALL_ATTEMPTS {
        match fs::rename(staging, dir) {
            Ok(()) => {
                result = Ok(());
                break;
            }
            Err(e) if occupied(&e) => {
                // Another output folder is there: move it aside, then try again.
                let aside = unique_sibling(parent, name, "old");
                match fs::rename(dir, &aside) {
                    Ok(()) => displaced.push(aside),
                    Err(e) if e.kind() == ErrorKind::NotFound => {}
                    Err(e) => {
                        result = Err(io_error(dir)(e));
                        break;
                    }
                }
            }
            Err(e) => {
                result = Err(io_error(dir)(e));
                break;
            }
        }
    }
    for folder in displaced {
        let _ = fs::remove_dir_all(folder);
    }
    result
}

/// Whether a rename failed because the target folder exists and is not empty.
fn occupied(error: &std::io::Error) -> bool {
    matches!(
        error.kind(),
        ErrorKind::AlreadyExists | ErrorKind::DirectoryNotEmpty
    ) || error.raw_os_error() == Some(39) // ENOTEMPTY on Linux, should the kind be missing
}

#[cfg(test)]
mod tests {
    use super::*;

    fn files(tag: &str) -> Vec<(PathBuf, Vec<u8>)> {
        vec![
            (PathBuf::from("a/summary.json"), tag.as_bytes().to_vec()),
            (PathBuf::from("table.md"), tag.as_bytes().to_vec()),
        ]
    }

    #[test]
    fn writes_nested_files_and_replaces_an_earlier_output_whole() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("deep/out");
        let written = write_all(&dir, &files("1")).unwrap();
        assert_eq!(written.len(), 2);
        assert_eq!(fs::read(dir.join("a/summary.json")).unwrap(), b"1");
        // An earlier output with a file the new one does not write, and a folder where the
        // new one writes a file: both go, the new files are all there.
        fs::write(dir.join("stale.svg"), b"old").unwrap();
        fs::remove_file(dir.join("table.md")).unwrap();
        fs::create_dir(dir.join("table.md")).unwrap();
        write_all(&dir, &files("2")).unwrap();
        assert_eq!(fs::read(dir.join("table.md")).unwrap(), b"2");
        assert!(!dir.join("stale.svg").exists());
        let names: Vec<_> = fs::read_dir(root.path().join("deep")).unwrap().collect();
        assert_eq!(names.len(), 1, "staging or displaced folders left behind");
    }

    #[test]
    fn a_folder_that_is_not_an_output_is_never_replaced() {
        let root = tempfile::tempdir().unwrap();
        fs::write(root.path().join("notes.txt"), b"mine").unwrap();
        let err = write_all(root.path(), &files("1")).unwrap_err().to_string();
        assert!(err.contains("not an output folder"), "{err}");
        assert_eq!(fs::read(root.path().join("notes.txt")).unwrap(), b"mine");
        assert_eq!(fs::read_dir(root.path()).unwrap().count(), 1);
        let file = root.path().join("notes.txt");
        assert!(write_all(&file, &files("1")).is_err());
    }

    #[test]
    fn a_failed_write_leaves_nothing_new() {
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
        assert_eq!(fs::read_dir(root.path()).unwrap().count(), 1);
    }
}
