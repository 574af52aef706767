//! The marker that makes a folder ours: `.nullspace-output`, the list of files the last run
//! wrote there.

use std::collections::BTreeSet;
use std::fs;
use std::io::ErrorKind;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{MARKER, STAGING, io_error, refuse};
use crate::CliError;

/// The marker's contents.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MarkerFile {
    /// The version of nullspace that wrote the folder.
    nullspace: String,
    /// Whether the run finished moving its files (false while it moves them, and after a run
    /// killed meanwhile: then `files` lists the old and the new files).
    #[serde(default = "finished")]
    complete: bool,
    /// Every file it wrote, relative to the folder, with `/` between components.
    files: BTreeSet<String>,
}

fn finished() -> bool {
    true
}

/// Whether `name` is a plain path inside the folder (no `..`, `.`, root or prefix) that is
/// none of ours.
fn inside(name: &str) -> bool {
    let path = Path::new(name);
    !name.is_empty()
        && path
            .components()
            .all(|c| matches!(c, std::path::Component::Normal(_)))
        && !is_ours_by_name(name.split('/').next().unwrap_or_default())
}

/// The names nullspace gives its own entries of an output folder.
pub(super) fn is_ours_by_name(name: &str) -> bool {
    name == STAGING
        || name == MARKER
        || name == format!("{MARKER}.new")
        || name == format!("{MARKER}.lock")
}

/// The largest marker read (a marker lists file names: a few kilobytes).
const MARKER_BYTES: u64 = 16 << 20;

/// What a folder holds of ours before a run replaces it.
#[derive(Debug)]
pub(super) enum Previous {
    /// No marker and nothing else: a new or empty folder.
    Empty,
    /// A marker written before markers listed files (an empty `.nullspace-output`): every file
    /// whose name the new run writes is ours, nothing else is known to be.
    Unlisted,
    /// The files the marker lists.
    Listed(BTreeSet<String>),
}

impl Previous {
    /// Reads the marker of `dir`; a folder that holds anything but has no marker is refused.
    pub(super) fn read(dir: &Path) -> Result<Self, CliError> {
        let marker = dir.join(MARKER);
        let read = nullspace_kinematics::read_bytes(&marker, MARKER_BYTES, "an output marker");
        match read {
            Ok(bytes) if bytes.iter().all(u8::is_ascii_whitespace) => Ok(Previous::Unlisted),
            Ok(bytes) => match serde_json::from_slice::<MarkerFile>(&bytes) {
                Ok(file) => match file.files.iter().find(|f| !inside(f)) {
                    None => Ok(Previous::Listed(file.files)),
                    Some(bad) => Err(refuse(
                        dir,
                        format!(
                            "its {MARKER} lists `{bad}`, which is not a file inside the \
                             folder, so nothing in it is replaced; choose another output folder"
                        ),
                    )),
                },
                Err(_) => Err(refuse(
                    dir,
                    format!(
                        "its {MARKER} is not one nullspace wrote, so nothing in it is replaced; \
                         choose another output folder"
                    ),
                )),
            },
            Err(nullspace_kinematics::FileError::NotFound { .. }) => {
                let foreign = entries(dir)?;
                if foreign.is_empty() {
                    Ok(Previous::Empty)
                } else {
                    Err(refuse(
                        dir,
                        format!(
                            "holds files nullspace did not write ({}) and no {MARKER} marker, so \
                             nothing in it is replaced; choose another output folder, or an empty one",
                            sample(&foreign)
                        ),
                    ))
                }
            }
            Err(e) => Err(refuse(dir, format!("its {MARKER} cannot be read: {e}"))),
        }
    }

    /// Whether `name` (relative, `/`-separated) is a file an earlier run wrote.
    fn owns(&self, name: &str, new: &BTreeSet<String>) -> bool {
        match self {
            Previous::Empty => false,
            Previous::Unlisted => new.contains(name),
            Previous::Listed(files) => files.contains(name),
        }
    }

    /// The files an earlier run listed.
    pub(super) fn listed(&self) -> impl Iterator<Item = &String> {
        match self {
            Previous::Listed(files) => Some(files.iter()),
            _ => None,
        }
        .into_iter()
        .flatten()
    }

    /// Refuses a run that would replace a file or folder nobody listed: at every path the run
    /// writes, and at each folder on the way to it, there is nothing, a folder, or a file of ours.
    pub(super) fn check_clashes(&self, dir: &Path, new: &BTreeSet<String>) -> Result<(), CliError> {
        for name in new {
            let parts: Vec<&str> = name.split('/').collect();
            for depth in 1..=parts.len() {
                let prefix = parts[..depth].join("/");
                let path = dir.join(&prefix);
                let Ok(meta) = fs::symlink_metadata(&path) else {
                    break;
                };
                let last = depth == parts.len();
                let clash = if meta.is_dir() {
                    // Where the run writes a file, a folder goes only if all of it is ours.
                    last && !only_ours(self, &path, &prefix, new)?
                } else {
                    // A file (or link) where the run needs a folder or writes a file.
                    !self.owns(&prefix, new)
                };
                if clash {
                    let legacy = match self {
                        Previous::Unlisted => {
                            " (the folder's marker is from an earlier version of nullspace, \
                             which did not list the files it wrote)"
                        }
                        _ => "",
                    };
                    return Err(refuse(
                        dir,
                        format!(
                            "`{prefix}` is not a file nullspace wrote{legacy}, and this run would \
                             replace it with its `{name}`; move it, or choose another output folder"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// Whether the folder `path` (`prefix` of the output) holds files of ours and nothing else (we
/// leave no empty folders, so an empty one is somebody else's).
fn only_ours(
    previous: &Previous,
    path: &Path,
    prefix: &str,
    new: &BTreeSet<String>,
) -> Result<bool, CliError> {
    let mut empty = true;
    for entry in fs::read_dir(path).map_err(io_error(path))? {
        empty = false;
        let entry = entry.map_err(io_error(path))?;
        let name = format!("{prefix}/{}", entry.file_name().to_string_lossy());
        let ours = if entry.file_type().map_err(io_error(path))?.is_dir() {
            only_ours(previous, &entry.path(), &name, new)?
        } else {
            previous.owns(&name, new)
        };
        if !ours {
            return Ok(false);
        }
    }
    Ok(!empty)
}

/// The names in `dir`, aside from ours (the staging folder, a marker being written).
fn entries(dir: &Path) -> Result<Vec<String>, CliError> {
    let mut names = Vec::new();
    for entry in fs::read_dir(dir).map_err(io_error(dir))? {
        let name = entry.map_err(io_error(dir))?.file_name();
        let name = name.to_string_lossy().into_owned();
        if !is_ours_by_name(&name) {
            names.push(name);
        }
    }
    names.sort();
    Ok(names)
}

/// At most three names, and how many more.
fn sample(names: &[String]) -> String {
    let shown: Vec<&str> = names.iter().take(3).map(String::as_str).collect();
    match names.len() {
        n if n > 3 => format!("{} and {} more", shown.join(", "), n - 3),
        _ => shown.join(", "),
    }
}

/// Writes the marker listing `files`, replacing the old one in one rename.
pub(super) fn write(dir: &Path, files: &BTreeSet<String>, complete: bool) -> Result<(), CliError> {
    let contents = MarkerFile {
        nullspace: env!("CARGO_PKG_VERSION").into(),
        complete,
        files: files.clone(),
    };
    let mut bytes = serde_json::to_vec_pretty(&contents).unwrap_or_default();
    bytes.push(b'\n');
    let fresh: PathBuf = dir.join(format!("{MARKER}.new"));
    match fs::remove_file(&fresh) {
        Err(e) if e.kind() != ErrorKind::NotFound => return Err(io_error(&fresh)(e)),
        _ => {}
    }
    super::write_synced(&fresh, &bytes)?;
    fs::rename(&fresh, dir.join(MARKER)).map_err(io_error(dir))
}
