//! The one writer of every output file: the command line's and the app's.
//!
//! In: a path (or a folder and file names) and the bytes to write; what may be written over.
//! Out: the files, each written to a temporary file beside its target, synced and renamed, so
//! that a reader never sees a half-written file and a failed write leaves the old file as it
//! was; a set of files ([`FileSet`]) is written to temporaries first and renamed only when every
//! one of them is written, so a failure leaves the old set intact; or a [`WriteError`] naming the
//! path and what to do.
//!
//! Rules:
//! - an input of the run is never an output: paths are compared after resolving links and `..`
//!   (so `in/../in/frames.csv` is the same file as `in/frames.csv`), and on Unix also by device
//!   and inode (a hard link to an input is that input), inside `--out` folders too;
//! - only regular files are written over: a symbolic link, FIFO, device, socket or folder at the
//!   target is refused, with `--force` too (the rename would replace the node with a file);
//! - an existing file is replaced only with `force`;
//! - [`STDOUT`] (`-`) as a single file's path writes to standard output;
//! - every target is checked before anything is written ([`Writer::check`]), so a refused set
//!   writes nothing.

use std::io::Write as _;
use std::path::{Path, PathBuf};

/// The path that means "standard output" where a command writes a single file.
pub const STDOUT: &str = "-";

/// Whether `path` is [`STDOUT`].
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == STDOUT
}

/// Why an output was not written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The output is one of the run's inputs.
    #[error("{} is an input of this run; choose another output", path.display())]
    IsInput {
        /// The output path.
        path: PathBuf,
    },
    /// The output exists and `force` was not given.
    #[error("{} exists; pass --force to overwrite it", path.display())]
    Exists {
        /// The output path.
        path: PathBuf,
    },
    /// The target is not a regular file (writing over it would replace a link or a device).
    #[error("{} is {kind}, not a regular file; only regular files are written over (--force too): choose another output", path.display())]
    NotRegular {
        /// The output path.
        path: PathBuf,
        /// What it is ("a symbolic link", "a FIFO", "a device", …).
        kind: &'static str,
    },
    /// An output folder exists and is not a folder.
    #[error("{} exists and is not a folder; choose another output folder", path.display())]
    NotAFolder {
        /// The folder path.
        path: PathBuf,
    },
    /// Two files of one set have the same name.
    #[error("{} is written twice in one set", path.display())]
    Duplicate {
        /// The output path.
        path: PathBuf,
    },
    /// The file system refused.
    #[error("cannot write {}: {cause}", path.display())]
    Io {
        /// The output path (`-` for standard output).
        path: PathBuf,
        /// Cause (in the message, not a separate source, so that it is printed once).
        cause: std::io::Error,
    },
}

impl WriteError {
    /// Whether standard output was closed by its reader (`shoulderlab … | head`).
    pub fn is_broken_pipe(&self) -> bool {
        matches!(self, WriteError::Io { cause, .. } if cause.kind() == std::io::ErrorKind::BrokenPipe)
    }
}

/// An input to protect: its resolved path and (Unix) its device and inode.
#[derive(Clone, Debug)]
struct Protected {
    resolved: PathBuf,
    id: Option<(u64, u64)>,
}

/// Writes outputs under the rules of the module docs.
#[derive(Clone, Debug, Default)]
pub struct Writer {
    force: bool,
    inputs: Vec<Protected>,
}

impl Writer {
    /// A writer that replaces existing files only when `force` is true.
    pub fn new(force: bool) -> Self {
        Self {
            force,
            inputs: Vec::new(),
        }
    }

    /// Never write over `input` (a file the run reads).
    pub fn protect(mut self, input: &Path) -> Self {
        self.inputs.push(Protected {
            resolved: resolved(input),
            id: file_id(input),
        });
        self
    }

    /// Never write over any of `inputs`.
    pub fn protect_all<'a>(self, inputs: impl IntoIterator<Item = &'a Path>) -> Self {
        inputs.into_iter().fold(self, Writer::protect)
    }

    /// Whether `path` may be written: standard output, or not an input, not a link, device or
    /// FIFO, and not an existing file unless `force`.
    pub fn check(&self, path: &Path) -> Result<(), WriteError> {
        if is_stdout(path) {
            return Ok(());
        }
        let r = resolved(path);
        let id = file_id(path);
        if self
            .inputs
            .iter()
            .any(|p| p.resolved == r || (id.is_some() && p.id == id))
        {
            return Err(WriteError::IsInput {
                path: path.to_path_buf(),
            });
        }
        match std::fs::symlink_metadata(path) {
            Ok(m) => {
                if let Some(kind) = non_regular_kind(&m) {
                    return Err(WriteError::NotRegular {
                        path: path.to_path_buf(),
                        kind,
                    });
                }
                if !self.force {
                    return Err(WriteError::Exists {
                        path: path.to_path_buf(),
                    });
                }
                Ok(())
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
            Err(cause) => Err(WriteError::Io {
                path: path.to_path_buf(),
                cause,
            }),
        }
    }

    /// Whether `dir` may hold outputs: a folder, or not there yet.
    pub fn check_folder(&self, dir: &Path) -> Result<(), WriteError> {
        match std::fs::metadata(dir) {
            Ok(m) if !m.is_dir() => Err(WriteError::NotAFolder {
                path: dir.to_path_buf(),
            }),
            _ => Ok(()),
        }
    }

    /// Check every file of a set in `dir` ([`Writer::check_folder`], then [`Writer::check`]
    /// each), before anything is computed or written.
    pub fn check_set<'a>(
        &self,
        dir: &Path,
        names: impl IntoIterator<Item = &'a str>,
    ) -> Result<(), WriteError> {
        self.check_folder(dir)?;
        for n in names {
            self.check(&dir.join(n))?;
        }
        Ok(())
    }

    /// Write `bytes` to `path` ([`Writer::check`] first; the folder is created), or to standard
    /// output where `path` is [`STDOUT`].
    pub fn write(&self, path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
        self.check(path)?;
        let io = |cause| WriteError::Io {
            path: path.to_path_buf(),
            cause,
        };
        if is_stdout(path) {
            let mut out = std::io::stdout().lock();
            return out.write_all(bytes).and_then(|()| out.flush()).map_err(io);
        }
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(io)?;
        }
        crate::textfile::write_atomic(path, bytes).map_err(io)
    }

    /// Start a set of files in `dir` (created), written with [`FileSet::add`] and put in place
    /// by [`FileSet::commit`].
    pub fn set(&self, dir: &Path) -> Result<FileSet<'_>, WriteError> {
        self.check_folder(dir)?;
        std::fs::create_dir_all(dir).map_err(|cause| WriteError::Io {
            path: dir.to_path_buf(),
            cause,
        })?;
        Ok(FileSet {
            writer: self,
            dir: dir.to_path_buf(),
            staged: Vec::new(),
        })
    }

    /// Write several files into `dir` (created) as a set: every target is checked before the
    /// first is written, all are written to temporaries, then renamed. Returns their paths.
    pub fn write_all(
        &self,
        dir: &Path,
        files: &[(&str, &[u8])],
    ) -> Result<Vec<PathBuf>, WriteError> {
        self.check_set(dir, files.iter().map(|(n, _)| *n))?;
        let mut set = self.set(dir)?;
        for (name, bytes) in files {
            set.add(name, bytes)?;
        }
        set.commit()
    }
}

/// A set of files being written into one folder: each is written to a temporary file beside its
/// target; [`FileSet::commit`] renames them all into place (restoring the old files if a rename
/// fails). Dropped without a commit, the temporaries are removed and nothing changes.
#[derive(Debug)]
pub struct FileSet<'w> {
    writer: &'w Writer,
    dir: PathBuf,
    /// (temporary, target).
    staged: Vec<(PathBuf, PathBuf)>,
}

impl FileSet<'_> {
    /// Write `bytes` as the set's file `name` (to a temporary until [`FileSet::commit`]).
    pub fn add(&mut self, name: &str, bytes: &[u8]) -> Result<(), WriteError> {
        self.add_with(name, &mut |w| w.write_all(bytes))
    }

    /// Write the set's file `name` by `write` into a buffered temporary (until
    /// [`FileSet::commit`]): a long table goes to disk as it is formatted.
    pub fn add_with(
        &mut self,
        name: &str,
        write: &mut dyn FnMut(&mut dyn std::io::Write) -> std::io::Result<()>,
    ) -> Result<(), WriteError> {
        let target = self.dir.join(name);
        if self.staged.iter().any(|(_, t)| *t == target) {
            return Err(WriteError::Duplicate { path: target });
        }
        self.writer.check(&target)?;
        let tmp = self.dir.join(format!(".{name}.new{}", std::process::id()));
        let result = (|| {
            let mut f = std::io::BufWriter::with_capacity(1 << 16, std::fs::File::create(&tmp)?);
            write(&mut f)?;
            f.into_inner().map_err(|e| e.into_error())?.sync_all()
        })();
        if let Err(cause) = result {
            let _ = std::fs::remove_file(&tmp);
            return Err(WriteError::Io {
                path: target,
                cause,
            });
        }
        self.staged.push((tmp, target));
        Ok(())
    }

    /// Put every file of the set in place. The old files are kept (hard-linked aside) until the
    /// last rename has succeeded; if one fails, the renamed ones are put back.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, WriteError> {
        let staged = std::mem::take(&mut self.staged);
        // Re-check: a target may have appeared since it was staged.
        for (_, target) in &staged {
            if let Err(e) = self.writer.check(target) {
                remove_all(staged.iter().map(|(t, _)| t));
                return Err(e);
            }
        }
        let mut backups: Vec<Option<PathBuf>> = Vec::new();
        for (_, target) in &staged {
            let backup = target.with_file_name(format!(
                ".{}.old{}",
                target
                    .file_name()
                    .map(|n| n.to_string_lossy())
                    .unwrap_or_default(),
                std::process::id()
            ));
            backups.push(std::fs::hard_link(target, &backup).ok().map(|()| backup));
        }
        for (k, (tmp, target)) in staged.iter().enumerate() {
            if let Err(cause) = std::fs::rename(tmp, target) {
                // Put the old set back: restore the replaced files, remove the new ones.
                for ((_, done), backup) in staged.iter().zip(&backups).take(k) {
                    match backup {
                        Some(b) => {
                            let _ = std::fs::rename(b, done);
                        }
                        None => {
                            let _ = std::fs::remove_file(done);
                        }
                    }
                }
                remove_all(staged.iter().skip(k).map(|(t, _)| t));
                remove_all(backups.iter().skip(k).flatten());
                return Err(WriteError::Io {
                    path: target.clone(),
                    cause,
                });
            }
        }
        remove_all(backups.iter().flatten());
        if let Ok(d) = std::fs::File::open(&self.dir) {
            let _ = d.sync_all();
        }
        Ok(staged.into_iter().map(|(_, t)| t).collect())
    }
}

impl Drop for FileSet<'_> {
    fn drop(&mut self) {
        remove_all(self.staged.iter().map(|(t, _)| t));
    }
}

fn remove_all<'a>(paths: impl IntoIterator<Item = &'a PathBuf>) {
    for p in paths {
        let _ = std::fs::remove_file(p);
    }
}

/// What a non-regular file is, for the message; `None` for a regular file.
fn non_regular_kind(m: &std::fs::Metadata) -> Option<&'static str> {
    let t = m.file_type();
    if t.is_file() {
        return None;
    }
    if t.is_symlink() {
        return Some("a symbolic link");
    }
    if t.is_dir() {
        return Some("a folder");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return Some("a FIFO (named pipe)");
        }
        if t.is_char_device() || t.is_block_device() {
            return Some("a device");
        }
        if t.is_socket() {
            return Some("a socket");
        }
    }
    Some("not a regular file")
}

/// Device and inode of an existing file (Unix), to recognise hard links to an input.
fn file_id(path: &Path) -> Option<(u64, u64)> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
    }
    #[cfg(not(unix))]
    {
        let _ = path;
        None
    }
}

/// `path` with links and `..` resolved as far as it exists (its parent when the file does not
/// exist yet), for comparing outputs with inputs.
fn resolved(path: &Path) -> PathBuf {
    if let Ok(p) = std::fs::canonicalize(path) {
        return p;
    }
    match (path.parent(), path.file_name()) {
        (Some(dir), Some(name)) => {
            let dir = if dir.as_os_str().is_empty() {
                Path::new(".")
            } else {
                dir
            };
            std::fs::canonicalize(dir)
                .map(|d| d.join(name))
                .unwrap_or_else(|_| path.to_path_buf())
        }
        _ => path.to_path_buf(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("shoulderlab-write-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).expect("tmp");
        d
    }

    #[test]
    fn an_input_is_never_an_output_even_by_another_spelling() {
        let d = tmp("input");
        let input = d.join("frames.csv");
        std::fs::write(&input, "t,x\n0,1\n").expect("write");
        let w = Writer::new(true).protect(&input);
        let other = d
            .join("..")
            .join(d.file_name().expect("name"))
            .join("frames.csv");
        assert!(matches!(
            w.write(&other, b"new"),
            Err(WriteError::IsInput { .. })
        ));
        assert!(matches!(
            w.write_all(&d, &[("summary.json", b"{}"), ("frames.csv", b"x")]),
            Err(WriteError::IsInput { .. })
        ));
        assert!(
            !d.join("summary.json").exists(),
            "a refused set writes nothing"
        );
        assert_eq!(std::fs::read_to_string(&input).expect("read"), "t,x\n0,1\n");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn a_hard_link_to_an_input_is_that_input() {
        let d = tmp("hardlink");
        let input = d.join("motion.csv");
        std::fs::write(&input, "x").expect("write");
        let link = d.join("other.csv");
        std::fs::hard_link(&input, &link).expect("link");
        let w = Writer::new(true).protect(&input);
        assert!(matches!(w.check(&link), Err(WriteError::IsInput { .. })));
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn an_existing_file_needs_force() {
        let d = tmp("force");
        let out = d.join("out.csv");
        Writer::new(false).write(&out, b"one").expect("new file");
        let err = Writer::new(false).write(&out, b"two").expect_err("exists");
        assert!(err.to_string().contains("--force"), "{err}");
        Writer::new(true).write(&out, b"two").expect("forced");
        assert_eq!(std::fs::read_to_string(&out).expect("read"), "two");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_is_never_replaced_even_with_force() {
        let d = tmp("symlink");
        let real = d.join("real.csv");
        std::fs::write(&real, "keep").expect("write");
        let link = d.join("link.csv");
        std::os::unix::fs::symlink(&real, &link).expect("symlink");
        let err = Writer::new(true).write(&link, b"new").expect_err("link");
        assert!(err.to_string().contains("symbolic link"), "{err}");
        assert!(std::fs::symlink_metadata(&link)
            .expect("meta")
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read_to_string(&real).expect("read"), "keep");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn a_failed_set_leaves_the_old_set_and_no_temporaries() {
        let d = tmp("set");
        std::fs::write(d.join("a.csv"), "old a").expect("write");
        std::fs::write(d.join("b.csv"), "old b").expect("write");
        let w = Writer::new(true);
        {
            let mut set = w.set(&d).expect("set");
            set.add("a.csv", b"new a").expect("a");
            set.add("b.csv", b"new b").expect("b");
            assert!(matches!(
                set.add("a.csv", b"again"),
                Err(WriteError::Duplicate { .. })
            ));
            // Dropped without a commit: the old set stays.
        }
        assert_eq!(
            std::fs::read_to_string(d.join("a.csv")).expect("a"),
            "old a"
        );
        assert_eq!(
            std::fs::read_to_string(d.join("b.csv")).expect("b"),
            "old b"
        );
        let names: Vec<_> = std::fs::read_dir(&d)
            .expect("dir")
            .map(|e| e.expect("entry").file_name())
            .collect();
        assert_eq!(names.len(), 2, "{names:?}");
        let mut set = w.set(&d).expect("set");
        set.add("a.csv", b"new a").expect("a");
        set.add("b.csv", b"new b").expect("b");
        set.commit().expect("commit");
        assert_eq!(
            std::fs::read_to_string(d.join("a.csv")).expect("a"),
            "new a"
        );
        assert_eq!(std::fs::read_dir(&d).expect("dir").count(), 2);
        let _ = std::fs::remove_dir_all(&d);
    }
}
