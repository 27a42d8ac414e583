//! Output files that appear whole or not at all: written under a temporary name in the same
//! folder and renamed into place on [`AtomicFile::commit`]. Dropped without commit, the
//! temporary file is removed, so an error never leaves a half-written output behind.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file being written under a temporary name.
pub struct AtomicFile {
    target: PathBuf,
    temporary: PathBuf,
    writer: Option<BufWriter<File>>,
}

/// `std::fs::create_dir_all`, with an error that says which part of `dir` is a file where a
/// folder is needed (the system's own message is "File exists" or "Not a directory").
pub fn create_folder(dir: &Path) -> io::Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| match dir.ancestors().find(|a| a.is_file()) {
        Some(file) => io::Error::new(
            e.kind(),
            format!("{} is a file, not a folder", file.display()),
        ),
        None => e,
    })
}

/// The temporary name used for `target`: `.NAME.tmp-PID.EXT` in the same folder (the extension
/// is kept so that format-sniffing writers such as image encoders still work).
pub fn temporary_path(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    let ext = target
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    target.with_file_name(format!(".{name}.tmp-{}{ext}", std::process::id()))
}

impl AtomicFile {
    /// Start writing `target` (its folder must exist).
    pub fn create(target: &Path) -> io::Result<AtomicFile> {
        let temporary = temporary_path(target);
        let file = File::create(&temporary).map_err(|e| {
            io::Error::new(e.kind(), format!("cannot create {}: {e}", target.display()))
        })?;
        Ok(AtomicFile {
            target: target.to_path_buf(),
            temporary,
            writer: Some(BufWriter::new(file)),
        })
    }

    /// Flush and move the file into place.
    pub fn commit(mut self) -> io::Result<()> {
        if let Some(mut w) = self.writer.take() {
            w.flush()?;
            w.get_ref().sync_all()?;
        }
        std::fs::rename(&self.temporary, &self.target)
    }

    /// The final path.
    pub fn target(&self) -> &Path {
        &self.target
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.writer.as_mut().expect("not committed").write(buf)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.writer.as_mut().expect("not committed").flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = std::fs::remove_file(&self.temporary);
        }
    }
}

/// Run `write` on a temporary path and rename the result to `target` if it succeeds; remove the
/// temporary file otherwise. For writers that want a path rather than a stream (plots).
pub fn write_via_temporary<E>(
    target: &Path,
    write: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), String>
where
    E: std::fmt::Display,
{
    let temporary = temporary_path(target);
    match write(&temporary) {
        Ok(()) => std::fs::rename(&temporary, target)
            .map_err(|e| format!("cannot move output into {}: {e}", target.display())),
        Err(e) => {
            let _ = std::fs::remove_file(&temporary);
            Err(format!("cannot write {}: {e}", target.display()))
        }
    }
}
