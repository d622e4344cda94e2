//! Output directories that appear whole or not at all: files are written
//! into a hidden sibling directory, which is renamed into place at the end.

use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use crate::error::unwritable;
use crate::owners::{self, Writer};

/// A directory being written; it becomes `target` on [`Staging::commit`]
/// and vanishes if dropped before.
pub struct Staging {
    target: PathBuf,
    tmp: PathBuf,
    /// Subdirectories written into the target itself, which the finished
    /// output takes over.
    carried: Vec<String>,
    writer: Writer,
    committed: bool,
}

impl Staging {
    /// Starts writing `writer`'s output that will become `target` (its
    /// `--out`, checked by [`owners::check`]).
    pub fn new(target: &Path, writer: Writer) -> Result<Self> {
        owners::check(target, "--out", writer)?;
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "out".into());
        let parent = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        fs::create_dir_all(parent).map_err(|e| unwritable(target, &e))?;
        remove_stale(parent, &name);
        let tmp = parent.join(format!(".{name}.tmp-{}", std::process::id()));
        if tmp.exists() {
            fs::remove_dir_all(&tmp)?;
        }
        crate::interrupt::create_hidden(&tmp, || fs::create_dir(&tmp))
            .map_err(|e| unwritable(target, &e))?;
        Ok(Self {
            target: target.to_path_buf(),
            tmp,
            carried: Vec::new(),
            writer,
            committed: false,
        })
    }

    /// Keeps the target's subdirectory `name`, written there directly, in
    /// the finished output.
    pub fn carry(&mut self, name: &str) {
        self.carried.push(name.to_string());
    }

    /// The directory being written.
    pub fn path(&self) -> &Path {
        &self.tmp
    }

    /// A buffered writer for `name` inside the directory.
    pub fn create(&self, name: &str) -> Result<BufWriter<fs::File>> {
        let path = self.tmp.join(name);
        let f = fs::File::create(&path).with_context(|| format!("creating {}", path.display()))?;
        Ok(BufWriter::with_capacity(1 << 20, f))
    }

    /// Writes `name` whole.
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<()> {
        let mut w = self.create(name)?;
        w.write_all(bytes)?;
        w.flush()?;
        Ok(())
    }

    /// Moves the finished directory into place, replacing an earlier output.
    pub fn commit(mut self) -> Result<PathBuf> {
        owners::check(&self.target, "--out", self.writer)?;
        for name in &self.carried {
            let kept = self.target.join(name);
            if kept.is_dir() {
                fs::rename(&kept, self.tmp.join(name))
                    .with_context(|| format!("keeping {}", kept.display()))?;
            }
        }
        if self.target.exists() {
            fs::remove_dir_all(&self.target)
                .with_context(|| format!("replacing {}", self.target.display()))?;
        }
        fs::rename(&self.tmp, &self.target)
            .with_context(|| format!("moving output to {}", self.target.display()))?;
        crate::interrupt::untrack(&self.tmp);
        self.committed = true;
        Ok(self.target.clone())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.tmp);
            crate::interrupt::untrack(&self.tmp);
        }
    }
}

/// Removes the staging directories `.NAME.tmp-PID` of `name` left beside
/// it by runs that were killed: those whose process is gone (where the
/// system lists processes in /proc).
fn remove_stale(parent: &Path, name: &str) {
    let prefix = format!(".{name}.tmp-");
    let (Ok(entries), true) = (fs::read_dir(parent), Path::new("/proc/self").exists()) else {
        return;
    };
    for entry in entries.flatten() {
        let file = entry.file_name().to_string_lossy().into_owned();
        let pid = file
            .strip_prefix(&prefix)
            .and_then(|p| p.parse::<u32>().ok());
        if let Some(pid) = pid
            && pid != std::process::id()
            && !Path::new("/proc").join(pid.to_string()).exists()
        {
            let _ = fs::remove_dir_all(entry.path());
        }
    }
}

/// A file that appears whole or not at all: written beside its target
/// under a hidden name, then renamed into place on [`AtomicFile::commit`].
pub struct AtomicFile {
    target: PathBuf,
    tmp: PathBuf,
    writer: Option<BufWriter<fs::File>>,
}

impl AtomicFile {
    /// Starts writing `target`.
    pub fn create(target: &Path) -> Result<Self> {
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "out".into());
        let tmp = target.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
        let f = crate::interrupt::create_hidden(&tmp, || fs::File::create(&tmp))
            .with_context(|| format!("creating {}", tmp.display()))?;
        Ok(Self {
            target: target.to_path_buf(),
            tmp,
            writer: Some(BufWriter::with_capacity(1 << 20, f)),
        })
    }

    /// Writes `bytes` to `target` whole.
    pub fn write(target: &Path, bytes: &[u8]) -> Result<()> {
        let mut f = Self::create(target)?;
        f.write_all(bytes)?;
        f.commit()
    }

    /// Flushes, syncs and renames the file into place; on failure the
    /// hidden file is removed.
    pub fn commit(mut self) -> Result<()> {
        let done = self.finish();
        if done.is_err() {
            let _ = fs::remove_file(&self.tmp);
        }
        crate::interrupt::untrack(&self.tmp);
        done
    }

    fn finish(&mut self) -> Result<()> {
        if let Some(w) = self.writer.take() {
            let f = w
                .into_inner()
                .map_err(|e| e.into_error())
                .with_context(|| format!("writing {}", self.tmp.display()))?;
            f.sync_all()?;
        }
        fs::rename(&self.tmp, &self.target)
            .with_context(|| format!("moving {} into place", self.target.display()))
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match &mut self.writer {
            Some(w) => w.write(buf),
            None => Ok(0),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.writer.as_mut().map_or(Ok(()), |w| w.flush())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.is_some() {
            self.writer = None;
            let _ = fs::remove_file(&self.tmp);
            crate::interrupt::untrack(&self.tmp);
        }
    }
}

/// Writes `text` to standard output. A reader that has gone away
/// (`marsim run | head`) gives an error of kind `BrokenPipe`, which `main`
/// takes as a quiet end, as ripgrep does; nothing panics.
pub fn print_stdout(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(())
}

/// Whether `e` is standard output closed under us.
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// One CSV field, quoted when it holds a comma, quote or line break.
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}
