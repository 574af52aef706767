//! Reading input files within bounds: every file a robot or a scenario names is a regular file
//! of at most a documented size, read whole, with an error of its own for each way it is not.
//!
//! | what | cap |
//! |---|---|
//! | URDF | [`MAX_URDF_BYTES`] (64 MiB) |
//! | mesh (STL, OBJ, COLLADA) | [`MAX_MESH_BYTES`] (128 MiB, about 2.7 million binary STL triangles) |
//! | manifest, SRDF, scenario and other text | [`MAX_TEXT_BYTES`] (16 MiB) |
//!
//! ```
//! use nullspace_kinematics::{FileError, MAX_TEXT_BYTES, read_text};
//! let err = read_text("/dev/null".as_ref(), MAX_TEXT_BYTES, "a scenario").unwrap_err();
//! assert!(matches!(err, FileError::NotRegular { .. }));
//! let err = read_text("/".as_ref(), MAX_TEXT_BYTES, "a scenario").unwrap_err();
//! assert!(matches!(err, FileError::Folder { .. }));
//! ```

use std::fs;
use std::io::{ErrorKind, Read};
use std::path::{Path, PathBuf};

/// The largest URDF read (64 MiB; real ones, meshes apart, are well under 1 MiB).
pub const MAX_URDF_BYTES: u64 = 64 << 20;
/// The largest mesh file read (128 MiB). A collision hull needs a mesh's outline only: a
/// decimated copy of a larger mesh gives the same hull for a fraction of the load time.
pub const MAX_MESH_BYTES: u64 = 128 << 20;
/// The largest manifest, SRDF, scenario or other text file read (16 MiB).
pub const MAX_TEXT_BYTES: u64 = 16 << 20;

/// The OS error of a loop of symbolic links (`ELOOP`): 40 on Linux, 62 on macOS and the BSDs;
/// none elsewhere.
#[cfg(target_os = "linux")]
const ELOOP: Option<i32> = Some(40);
#[cfg(all(unix, not(target_os = "linux")))]
const ELOOP: Option<i32> = Some(62);
#[cfg(not(unix))]
const ELOOP: Option<i32> = None;

/// Why an input file could not be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FileError {
    /// Nothing is there.
    #[error("{}: no such file", path.display())]
    NotFound {
        /// The path.
        path: PathBuf,
    },
    /// A folder is there.
    #[error("{}: is a folder, not a file", path.display())]
    Folder {
        /// The path.
        path: PathBuf,
    },
    /// A device, pipe or socket is there (`/dev/zero` would be read forever).
    #[error("{}: is a {kind}, not a regular file; name the file itself", path.display())]
    NotRegular {
        /// The path.
        path: PathBuf,
        /// `device`, `pipe`, `socket` or `special file`.
        kind: &'static str,
    },
    /// The path runs into a loop of symbolic links.
    #[error("{}: a loop of symbolic links (or too many links in a row)", path.display())]
    SymlinkLoop {
        /// The path.
        path: PathBuf,
    },
    /// The file is larger than its kind's cap.
    #[error("{}: is {}, more than the {} {what} may have", path.display(), size_against(*size, *max), mebibytes(*max))]
    TooLarge {
        /// The path.
        path: PathBuf,
        /// Its size in bytes.
        size: u64,
        /// The cap in bytes.
        max: u64,
        /// What the file was read as (`a URDF`, `a mesh`, ...).
        what: &'static str,
    },
    /// A text file is not UTF-8.
    #[error("{}: is not UTF-8 text (invalid byte at offset {offset})", path.display())]
    NotText {
        /// The path.
        path: PathBuf,
        /// The offset of the first invalid byte.
        offset: usize,
    },
    /// Any other I/O error (permissions, ...).
    #[error("{}: {source}", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
}

impl FileError {
    /// The file at fault.
    pub fn path(&self) -> &Path {
        match self {
            FileError::NotFound { path }
            | FileError::Folder { path }
            | FileError::NotRegular { path, .. }
            | FileError::SymlinkLoop { path }
            | FileError::TooLarge { path, .. }
            | FileError::NotText { path, .. }
            | FileError::Io { path, .. } => path,
        }
    }

    fn from_io(path: &Path, source: std::io::Error) -> Self {
        let path = path.to_path_buf();
        match source.kind() {
            ErrorKind::NotFound => FileError::NotFound { path },
            ErrorKind::IsADirectory => FileError::Folder { path },
            _ if ELOOP.is_some() && source.raw_os_error() == ELOOP => {
                FileError::SymlinkLoop { path }
            }
            _ => FileError::Io { path, source },
        }
    }
}

/// `size` in MiB, or in bytes when the MiB would read as the cap itself.
fn size_against(size: u64, max: u64) -> String {
    let shown = mebibytes(size);
    if shown == mebibytes(max) {
        format!("{size} bytes")
    } else {
        shown
    }
}

fn mebibytes(bytes: u64) -> String {
    let mib = bytes as f64 / f64::from(1 << 20);
    if mib >= 10.0 || mib.fract() == 0.0 {
        format!("{mib:.0} MiB")
    } else {
        format!("{mib:.1} MiB")
    }
}

/// Whether `metadata` is a regular file, or the error saying what it is instead.
fn regular(path: &Path, metadata: &fs::Metadata) -> Result<(), FileError> {
    let kind = metadata.file_type();
    if kind.is_file() {
        return Ok(());
    }
    if kind.is_dir() {
        return Err(FileError::Folder {
            path: path.to_path_buf(),
        });
    }
    Err(FileError::NotRegular {
        path: path.to_path_buf(),
        kind: special_kind(&kind),
    })
}

#[cfg(unix)]
fn special_kind(kind: &fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if kind.is_block_device() || kind.is_char_device() {
        "device"
    } else if kind.is_fifo() {
        "pipe"
    } else if kind.is_socket() {
        "socket"
    } else {
        "special file"
    }
}

#[cfg(not(unix))]
fn special_kind(_: &fs::FileType) -> &'static str {
    "special file"
}

/// Checks that `path` names a regular file (following links), without opening it.
pub fn check_regular_file(path: &Path) -> Result<(), FileError> {
    let metadata = fs::metadata(path).map_err(|e| FileError::from_io(path, e))?;
    regular(path, &metadata)
}

/// Reads the regular file at `path`, refusing it if it is larger than `max_bytes`; `what`
/// names its kind in the error (`"a mesh"`).
pub fn read_bytes(path: &Path, max_bytes: u64, what: &'static str) -> Result<Vec<u8>, FileError> {
    // Looked at before opening: opening a pipe would wait for a writer.
    check_regular_file(path)?;
    let file = fs::File::open(path).map_err(|e| FileError::from_io(path, e))?;
    let metadata = file.metadata().map_err(|e| FileError::from_io(path, e))?;
    regular(path, &metadata)?;
    let too_large = |size| FileError::TooLarge {
        path: path.to_path_buf(),
        size,
        max: max_bytes,
        what,
    };
    if metadata.len() > max_bytes {
        return Err(too_large(metadata.len()));
    }
    // The file may grow while it is read: never more than the cap and one byte.
    let mut bytes = Vec::with_capacity(metadata.len() as usize);
    file.take(max_bytes + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| FileError::from_io(path, e))?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// [`read_bytes`] for a UTF-8 text file.
pub fn read_text(path: &Path, max_bytes: u64, what: &'static str) -> Result<String, FileError> {
    String::from_utf8(read_bytes(path, max_bytes, what)?).map_err(|e| FileError::NotText {
        path: path.to_path_buf(),
        offset: e.utf8_error().valid_up_to(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_of_path_that_is_not_a_regular_file_has_its_own_error() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("missing.toml");
        assert!(matches!(
            read_text(&missing, 10, "a test"),
            Err(FileError::NotFound { .. })
        ));
        assert!(matches!(
            read_text(dir.path(), 10, "a test"),
            Err(FileError::Folder { .. })
        ));
        #[cfg(unix)]
        {
            let zero = dir.path().join("zero.srdf");
            std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
            let err = read_text(&zero, 10, "a test").unwrap_err();
            assert!(
                matches!(err, FileError::NotRegular { kind: "device", .. }),
                "{err}"
            );
            let (a, b) = (dir.path().join("a"), dir.path().join("b"));
            std::os::unix::fs::symlink(&b, &a).unwrap();
            std::os::unix::fs::symlink(&a, &b).unwrap();
            let err = read_text(&a, 10, "a test").unwrap_err();
            assert!(matches!(err, FileError::SymlinkLoop { .. }), "{err}");
            assert!(err.to_string().contains("loop of symbolic links"), "{err}");
        }
        let big = dir.path().join("big.urdf");
        fs::write(&big, vec![b' '; 3 << 20]).unwrap();
        let err = read_text(&big, 2 << 20, "a URDF").unwrap_err();
        assert!(
            err.to_string()
                .ends_with("is 3 MiB, more than the 2 MiB a URDF may have"),
            "{err}"
        );
        let latin = dir.path().join("latin.toml");
        fs::write(&latin, b"name = \"caf\xe9\"").unwrap();
        let err = read_text(&latin, 100, "a test").unwrap_err();
        assert!(
            matches!(err, FileError::NotText { offset: 11, .. }),
            "{err}"
        );
        assert_eq!(err.path(), latin);
        fs::write(&latin, b"ok").unwrap();
        assert_eq!(read_text(&latin, 2, "a test").unwrap(), "ok");
    }
}
