//! Writing a command's output folder: never a file we did not write, and one run's files
//! whole once it is done, also when several runs write to the same folder at once.
//!
//! A folder is ours only when it holds our marker [`MARKER`], which lists the files the last
//! run wrote there. A run
//!
//! 1. refuses a folder that holds anything and has no marker, and a marked folder where it
//!    would replace a file or folder the marker does not list;
//! 2. writes every file into a staging folder inside the target (the same file system, so
//!    that the target may be a mount point: the folder itself is never renamed);
//! 3. then lists old and new files in the marker (marked incomplete), removes the old files this
//!    run does not write, moves each new file into place (one rename each; `summary.json`,
//!    `comparison.json` and `sweep.csv` last) and lists only the new files, complete.
//!
//! Steps 1 to 3 hold an exclusive lock on the folder, so concurrent runs take turns and the
//! folder ends with one run's files. A file the marker does not list (a user's notes, a
//! folder of their own) is never moved, replaced or deleted, and neither is anything reached
//! through a symbolic link. A run that fails before step 3 leaves the folder as it was; a
//! reader during step 3, or after a run killed in it, sees the marker's `complete: false`, and
//! the next run replaces every file that marker lists.

use std::collections::BTreeSet;
use std::fs;
use std::io::{ErrorKind, Write};
use std::path::{Component, Path, PathBuf};

use crate::CliError;

mod marker;
#[cfg(test)]
mod tests;

/// The file every output folder carries: the list of files the last run wrote there.
pub const MARKER: &str = ".nullspace-output";

/// The folder, inside the output folder, where a run writes its files before moving them.
const STAGING: &str = ".nullspace-staging";

/// The file every staging folder holds first, so that one left by a run that died is told
/// from a folder of the same name that is not ours.
const STAGING_OWNER: &str = ".nullspace-staging-of-a-run";

/// The files whose presence says a run is done: moved into place last.
const LAST: [&str; 3] = ["summary.json", "comparison.json", "sweep.csv"];

/// How often a run looks again for the folder it locked when another run removed it.
const LOCK_ATTEMPTS: usize = 16;

/// Writes `files` (path relative to `dir`, contents) into `dir`, replacing an earlier run's.
///
/// `dir` must not exist, be empty, or carry [`MARKER`]; files there that the marker does not
/// list are kept. Returns the paths written, under `dir`.
pub fn write_all(dir: &Path, files: &[(PathBuf, Vec<u8>)]) -> Result<Vec<PathBuf>, CliError> {
    let names = relative_names(dir, files)?;
    let created = create_folder(dir)?;
    let result = install(dir, files, &names);
    if result.is_err()
        && let Some(outermost) = created
    {
        remove_empty_up_to(dir, &outermost);
    }
    result?;
    Ok(files.iter().map(|(name, _)| dir.join(name)).collect())
}

fn install(dir: &Path, files: &[(PathBuf, Vec<u8>)], names: &[String]) -> Result<(), CliError> {
    let _lock = lock(dir)?;
    let previous = marker::Previous::read(dir)?;
    let new: BTreeSet<String> = names.iter().cloned().collect();
    previous.check_clashes(dir, &new)?;
    let staging = dir.join(STAGING);
    clear_staging(dir, &staging)?;
    if let Err(e) = stage(&staging, files) {
        let _ = fs::remove_dir_all(&staging);
        return Err(e);
    }
    let stale: Vec<&String> = previous.listed().filter(|f| !new.contains(*f)).collect();
    let mut both = new.clone();
    both.extend(stale.iter().map(|f| (*f).clone()));
    marker::write(dir, &both, false)?;
    for name in stale {
        remove_file_and_empty_folders(dir, name);
    }
    let mut order: Vec<usize> = (0..files.len()).collect();
    order.sort_by_key(|&i| {
        let last = files[i]
            .0
            .file_name()
            .is_some_and(|f| LAST.iter().any(|l| f == *l));
        (last, i)
    });
    for i in order {
        let (relative, name) = (&files[i].0, &names[i]);
        let target = dir.join(relative);
        if fs::symlink_metadata(&target).is_ok_and(|m| m.is_dir()) {
            // check_clashes found only our files in it.
            fs::remove_dir_all(&target).map_err(io_error(&target))?;
        }
        if let Some(folder) = target.parent() {
            fs::create_dir_all(folder).map_err(io_error(folder))?;
        }
        fs::rename(staging.join(name), &target).map_err(io_error(&target))?;
    }
    marker::write(dir, &new, true)?;
    let _ = fs::remove_dir_all(&staging);
    Ok(())
}

/// Removes a staging folder left by a run that died (it holds [`STAGING_OWNER`]); anything
/// else by that name is not ours, and the run is refused.
fn clear_staging(dir: &Path, staging: &Path) -> Result<(), CliError> {
    match fs::symlink_metadata(staging) {
        Err(e) if e.kind() == ErrorKind::NotFound => Ok(()),
        Err(e) => Err(io_error(staging)(e)),
        Ok(m) if m.is_dir() && staging.join(STAGING_OWNER).is_file() => {
            fs::remove_dir_all(staging).map_err(io_error(staging))
        }
        Ok(_) => Err(refuse(
            dir,
            format!(
                "holds a `{STAGING}` that nullspace did not make; move it, or choose another output folder"
            ),
        )),
    }
}

/// The files' paths as the marker lists them; each must be a plain relative path.
fn relative_names(dir: &Path, files: &[(PathBuf, Vec<u8>)]) -> Result<Vec<String>, CliError> {
    files
        .iter()
        .map(|(path, _)| {
            let parts: Option<Vec<String>> = path
                .components()
                .map(|c| match c {
                    Component::Normal(part) => part.to_str().map(str::to_string),
                    _ => None,
                })
                .collect();
            match parts {
                Some(parts) if !parts.is_empty() && !parts[0].starts_with(MARKER) => {
                    Ok(parts.join("/"))
                }
                _ => Err(refuse(
                    dir,
                    format!("cannot hold a file named `{}`", path.display()),
                )),
            }
        })
        .collect()
}

pub(super) fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> CliError + '_ {
    move |source| CliError::Io {
        path: path.to_path_buf(),
        source,
    }
}

pub(super) fn refuse(dir: &Path, message: String) -> CliError {
    CliError::Output {
        path: dir.to_path_buf(),
        message,
    }
}

/// Creates `dir` and its parents if needed; returns the outermost folder this call created.
fn create_folder(dir: &Path) -> Result<Option<PathBuf>, CliError> {
    match fs::metadata(dir) {
        Ok(m) if m.is_dir() => return Ok(None),
        Ok(_) => {
            return Err(refuse(
                dir,
                "exists and is not a folder; choose another output folder".into(),
            ));
        }
        Err(e) if e.kind() == ErrorKind::NotFound => {}
        Err(e) => return Err(io_error(dir)(e)),
    }
    let mut outermost = dir.to_path_buf();
    while let Some(up) = outermost
        .parent()
        .filter(|p| !p.as_os_str().is_empty() && !p.exists())
    {
        outermost = up.to_path_buf();
    }
    fs::create_dir_all(dir).map_err(io_error(dir))?;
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

/// Removes `dir/name` (a file of ours) and then each folder on its way that is left empty;
/// nothing when a folder on the way is a symbolic link (what it points to is not ours).
fn remove_file_and_empty_folders(dir: &Path, name: &str) {
    let path = dir.join(name);
    let mut folder = path.parent();
    while let Some(f) = folder.filter(|f| *f != dir) {
        if !fs::symlink_metadata(f).is_ok_and(|m| m.file_type().is_dir()) {
            return;
        }
        folder = f.parent();
    }
    if fs::symlink_metadata(&path).is_ok_and(|m| !m.is_dir()) && fs::remove_file(&path).is_ok() {
        let mut folder = path.parent();
        while let Some(f) = folder.filter(|f| *f != dir && fs::remove_dir(f).is_ok()) {
            folder = f.parent();
        }
    }
}

/// Writes every file into the fresh folder `staging`.
fn stage(staging: &Path, files: &[(PathBuf, Vec<u8>)]) -> Result<(), CliError> {
    fs::create_dir(staging).map_err(io_error(staging))?;
    write_synced(&staging.join(STAGING_OWNER), b"")?;
    for (name, contents) in files {
        let target = staging.join(name);
        if let Some(folder) = target.parent() {
            fs::create_dir_all(folder).map_err(io_error(folder))?;
        }
        write_synced(&target, contents)?;
    }
    Ok(())
}

/// Creates `path` (which must not exist: a symbolic link planted there is never followed)
/// with `contents`, on disk before it returns.
pub(super) fn write_synced(path: &Path, contents: &[u8]) -> Result<(), CliError> {
    let mut file = fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)
        .map_err(io_error(path))?;
    file.write_all(contents).map_err(io_error(path))?;
    file.sync_all().map_err(io_error(path))
}

/// An exclusive lock on the folder itself (released when dropped): nothing is added to it.
/// A run that waited may find the folder it locked removed meanwhile (a run that created it
/// and failed): it makes the folder again and locks that one.
#[cfg(unix)]
fn lock(dir: &Path) -> Result<fs::File, CliError> {
    use std::os::unix::fs::MetadataExt;
    for _ in 0..LOCK_ATTEMPTS {
        let handle = fs::File::open(dir).map_err(io_error(dir))?;
        handle.lock().map_err(io_error(dir))?;
        let locked = handle.metadata().map_err(io_error(dir))?;
        match fs::metadata(dir) {
            Ok(now) if (now.dev(), now.ino()) == (locked.dev(), locked.ino()) => return Ok(handle),
            Ok(_) => {}
            Err(e) if e.kind() == ErrorKind::NotFound => {
                fs::create_dir_all(dir).map_err(io_error(dir))?;
            }
            Err(e) => return Err(io_error(dir)(e)),
        }
    }
    Err(refuse(dir, "other runs kept removing it; try again".into()))
}

/// Where a folder cannot be opened as a file, the lock is a file in it, named like the marker.
#[cfg(not(unix))]
fn lock(dir: &Path) -> Result<fs::File, CliError> {
    let path = dir.join(format!("{MARKER}.lock"));
    let handle = fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(io_error(&path))?;
    handle.lock().map_err(io_error(&path))?;
    Ok(handle)
}
