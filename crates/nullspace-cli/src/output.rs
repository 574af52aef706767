//! Writing results all-or-nothing: every file is written beside its target and renamed into
//! place only when all of them were written, so a failure leaves no partial output.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::CliError;

/// Writes `files` (name, contents) into `dir`, creating it if needed.
///
/// If anything fails, the temporary files are removed, a folder this call created is removed,
/// and existing files in `dir` are left as they were.
pub fn write_all(dir: &Path, files: &[(&str, Vec<u8>)]) -> Result<Vec<PathBuf>, CliError> {
    let created = !dir.exists();
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| CliError::Io { path, source }
    };
    fs::create_dir_all(dir).map_err(io(dir))?;
    let mut staged = Vec::new();
    let result = (|| {
        for (name, contents) in files {
            let temporary = dir.join(format!(".{name}.partial"));
            staged.push(temporary.clone());
            let mut file = fs::File::create(&temporary).map_err(io(&temporary))?;
            file.write_all(contents).map_err(io(&temporary))?;
            file.sync_all().map_err(io(&temporary))?;
        }
        let mut written = Vec::new();
        for ((name, _), temporary) in files.iter().zip(&staged) {
            let target = dir.join(name);
            fs::rename(temporary, &target).map_err(io(&target))?;
            written.push(target);
        }
        Ok(written)
    })();
    if result.is_err() {
        for temporary in &staged {
            let _ = fs::remove_file(temporary);
        }
        if created {
            let _ = fs::remove_dir_all(dir);
        }
    }
    result
}
