//! Writing the outputs: every file through a temporary file beside it, renamed into place only once all are
//! written, so that a failed run leaves no partial file.
use std::path::{Path, PathBuf};

/// Write `contents` to a temporary file beside `path` (renamed onto `path` once every output is written).
fn write_temp(path: &Path, contents: &str) -> std::io::Result<PathBuf> {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    std::fs::write(&tmp, contents)?;
    Ok(tmp)
}

/// Write every (path, contents) through temporary files, renamed into place only once all are written.
pub fn write_all(contents: &[(&PathBuf, String)]) -> Result<(), String> {
    let mut tmps = Vec::new();
    for (path, text) in contents {
        match write_temp(path, text) {
            Ok(tmp) => tmps.push((tmp, *path)),
            Err(e) => {
                for (t, _) in &tmps {
                    std::fs::remove_file(t).ok();
                }
                return Err(format!("cannot write `{}`: {e}", path.display()));
            }
        }
    }
    for (i, (tmp, path)) in tmps.iter().enumerate() {
        if let Err(e) = std::fs::rename(tmp, path) {
            for (t, _) in &tmps[i..] {
                std::fs::remove_file(t).ok();
            }
            return Err(format!("cannot write `{}`: {e}", path.display()));
        }
    }
    Ok(())
}
