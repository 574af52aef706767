//! Writing results all-or-nothing: every file is written beside its target and renamed into
//! place only when all of them were written, so a failure leaves no partial output.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::CliError;

/// Writes `files` (path relative to `dir`, contents) into `dir`, creating folders as needed.
///
/// If anything fails, the temporary files are removed, the folders this call created are
/// removed, and existing files are left as they were.
pub fn write_all(dir: &Path, files: &[(PathBuf, Vec<u8>)]) -> Result<Vec<PathBuf>, CliError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| CliError::Io { path, source }
    };
    let mut created: Vec<PathBuf> = Vec::new();
    let mut staged = Vec::new();
    let result = (|| {
        for (name, contents) in files {
            let target = dir.join(name);
            let folder = target.parent().unwrap_or(dir).to_path_buf();
            if !folder.exists() {
                // Remember the outermost folder created, to remove it on failure.
                let mut outermost = folder.clone();
                while let Some(parent) = outermost
                    .parent()
                    .filter(|p| !p.as_os_str().is_empty() && !p.exists())
                {
                    outermost = parent.to_path_buf();
                }
                fs::create_dir_all(&folder).map_err(io(&folder))?;
                created.push(outermost);
            }
            let file_name = target
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let temporary = folder.join(format!(".{file_name}.partial"));
            staged.push((temporary.clone(), target));
            let mut file = fs::File::create(&temporary).map_err(io(&temporary))?;
            file.write_all(contents).map_err(io(&temporary))?;
            file.sync_all().map_err(io(&temporary))?;
        }
        let mut written = Vec::new();
        for (temporary, target) in &staged {
            fs::rename(temporary, target).map_err(io(target))?;
            written.push(target.clone());
        }
        Ok(written)
    })();
    if result.is_err() {
        for (temporary, _) in &staged {
            let _ = fs::remove_file(temporary);
        }
        for folder in created.iter().rev() {
            let _ = fs::remove_dir_all(folder);
        }
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_nested_files_and_cleans_up_on_failure() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("out");
        let files = vec![
            (PathBuf::from("a/summary.json"), b"{}".to_vec()),
            (PathBuf::from("table.md"), b"|".to_vec()),
        ];
        let written = write_all(&dir, &files).unwrap();
        assert_eq!(written.len(), 2);
        assert_eq!(fs::read(dir.join("a/summary.json")).unwrap(), b"{}");

        // A target that is a folder cannot be replaced by a file: nothing new may remain.
        let bad = root.path().join("bad");
        fs::create_dir_all(bad.join("x/clash")).unwrap();
        let files = vec![
            (PathBuf::from("y/ok.txt"), b"1".to_vec()),
            (PathBuf::from("x/clash"), b"2".to_vec()),
        ];
        assert!(write_all(&bad, &files).is_err());
        assert!(!bad.join("y").exists());
        assert!(bad.join("x/clash").is_dir());
        assert_eq!(fs::read_dir(bad.join("x")).unwrap().count(), 1);
    }
}
