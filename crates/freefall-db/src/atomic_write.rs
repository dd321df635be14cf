//! Replacing a file so that nobody ever sees it half-written.
//!
//! Every file the project writes (databases, CSV / JSON / PNG outputs, screenshots) goes
//! through [`write_atomically`]:
//!
//! 1. The destination is inspected: if it exists and is not a regular file (a directory, a
//!    device, a FIFO, a socket, or a symbolic link to one of those) the write is refused and
//!    nothing is created.
//! 2. A temporary file with a random name (`.NAME.XXXXXX.tmp`) is created *exclusively* in
//!    the destination's directory (`O_CREAT | O_EXCL`, by the `tempfile` crate), so a
//!    pre-existing path — a symbolic link planted there, another writer's file — is never
//!    opened, followed or reused, and two concurrent writers never share a file.
//! 3. The contents are written, flushed and synced to disk (`fsync`).
//! 4. The temporary file is renamed over the destination (atomic within one file system),
//!    and the directory is synced so the rename itself survives a crash.
//!
//! A reader that has the old file open (or memory-mapped) keeps the old inode, intact; a
//! reader that opens the path afterwards sees the complete new file. Nothing is ever
//! truncated or rewritten in place. On every error the temporary file is removed (its
//! `Drop`); only a process killed outright (`SIGKILL`, power loss) between steps 2 and 4 can
//! leave one behind, under its unique hidden name, where no later write will pick it up.
//! SIGINT, SIGTERM and SIGHUP do not: the `freefall` and `freefall-viewer` binaries handle
//! them by calling [`remove_temporaries`] before they exit (status 130). A program of yours
//! that uses this module can do the same from its own handler.
//!
//! A file that is replaced keeps its permissions (the mode of the old file is given to the
//! new one); a new file gets 0666 less the umask, as `File::create` would.
//!
//! Two files that belong together (a `.gltf` and its `.bin`) go through
//! [`write_pair_atomically`]: both destinations are checked before either is written, both
//! temporaries are complete before either is renamed, and the two renames happen under a
//! directory lock so concurrent writers of the same pair never mix their files.
//!
//! A destination that is a symbolic link to a regular file is replaced by the new file (the
//! link itself is replaced, its target is left alone), as `mv` would do.
//!
//! ```
//! let dir = std::env::temp_dir().join(format!("atomic-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let path = dir.join("hello.txt");
//! freefall_db::atomic_write::write_bytes(&path, b"hello").unwrap();
//! assert_eq!(std::fs::read(&path).unwrap(), b"hello");
//! // A directory is not a file to replace.
//! assert!(freefall_db::atomic_write::write_bytes(&dir, b"x").is_err());
//! ```

use std::ffi::OsString;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Why a file could not be written. The message names the file and the step that failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WriteError {
    /// The destination exists and is not a regular file.
    #[error("cannot write {path}: it is {kind}, not a regular file")]
    NotRegular {
        /// The destination.
        path: PathBuf,
        /// What it is instead (e.g. "a directory").
        kind: &'static str,
    },
    /// Two files of a pair ([`write_pair_atomically`]) are the same file.
    #[error("cannot write {path}: it is the same file as {other}, written with it")]
    SameFile {
        /// The first file of the pair.
        path: PathBuf,
        /// The second.
        other: PathBuf,
    },
    /// A step of the write failed; the temporary file has been removed.
    #[error("cannot write {path}: {step}: {source}")]
    Io {
        /// The destination.
        path: PathBuf,
        /// What was being done (e.g. "writing the temporary file").
        step: &'static str,
        /// The operating-system error.
        #[source]
        source: io::Error,
    },
    /// The code producing the contents failed with its own error (not an I/O error); the
    /// temporary file has been removed.
    #[error("cannot write {path}: {reason}")]
    Contents {
        /// The destination.
        path: PathBuf,
        /// The producer's error message.
        reason: String,
    },
}

impl WriteError {
    /// The operating-system error behind this failure, where there is one.
    pub fn io_error(&self) -> Option<&io::Error> {
        match self {
            WriteError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// What a non-regular file is, in words.
pub(crate) fn kind_of(file_type: std::fs::FileType) -> &'static str {
    if file_type.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if file_type.is_char_device() || file_type.is_block_device() {
            return "a device";
        }
        if file_type.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// Refuses `path` unless it is absent or a regular file (following symbolic links).
pub fn check_regular_destination(path: &Path) -> Result<(), WriteError> {
    match std::fs::metadata(path) {
        Ok(meta) if meta.is_file() => Ok(()),
        Ok(meta) => Err(WriteError::NotRegular {
            path: path.to_path_buf(),
            kind: kind_of(meta.file_type()),
        }),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
        Err(source) => Err(WriteError::Io {
            path: path.to_path_buf(),
            step: "cannot inspect the destination",
            source,
        }),
    }
}

/// The temporary files (and backups) this process is writing now, so that a signal
/// handler can remove them ([`remove_temporaries`]); `closed` once it has.
struct Live {
    paths: Vec<PathBuf>,
    closed: bool,
}

static LIVE: std::sync::Mutex<Live> = std::sync::Mutex::new(Live {
    paths: Vec::new(),
    closed: false,
});

fn live() -> std::sync::MutexGuard<'static, Live> {
    LIVE.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Removes every temporary file this process is writing through this module right now
/// and refuses to create new ones afterwards. For a binary's handler of SIGINT, SIGTERM
/// and SIGHUP, which then exits: the library installs no handler itself. Returns how many
/// files it removed.
///
/// A temporary is created and registered under one lock that this function takes too, so
/// none is ever created unseen; one that was renamed into place a moment before is simply
/// gone already. After this call every write fails with [`io::ErrorKind::Interrupted`].
pub fn remove_temporaries() -> usize {
    let mut live = live();
    live.closed = true;
    let mut removed = 0;
    for path in live.paths.drain(..) {
        if std::fs::remove_file(&path).is_ok() {
            removed += 1;
        }
    }
    removed
}

/// A temporary file known to [`remove_temporaries`]; removed when dropped.
struct Temporary<R = std::fs::File> {
    file: Option<tempfile::NamedTempFile<R>>,
    path: PathBuf,
}

impl<R> Temporary<R> {
    /// Creates it with `create` and registers it, under the registry's lock.
    fn create(
        create: impl FnOnce() -> io::Result<tempfile::NamedTempFile<R>>,
    ) -> io::Result<Temporary<R>> {
        let mut live = live();
        if live.closed {
            return Err(io::Error::new(
                io::ErrorKind::Interrupted,
                "the process is being terminated",
            ));
        }
        let file = create()?;
        let path = file.path().to_path_buf();
        live.paths.push(path.clone());
        Ok(Temporary {
            file: Some(file),
            path,
        })
    }

    fn inner(&mut self) -> &mut tempfile::NamedTempFile<R> {
        self.file
            .as_mut()
            .expect("a temporary holds its file until dropped")
    }

    /// Renames it to `to` (it is then no longer a temporary).
    fn persist(mut self, to: &Path) -> io::Result<()> {
        let file = self
            .file
            .take()
            .expect("a temporary holds its file until dropped");
        file.persist(to).map(drop).map_err(|e| e.error)
    }
}

impl Temporary {
    fn as_file(&self) -> &std::fs::File {
        self.file
            .as_ref()
            .expect("a temporary holds its file until dropped")
            .as_file()
    }

    fn as_file_mut(&mut self) -> &mut std::fs::File {
        self.inner().as_file_mut()
    }
}

impl<R> Drop for Temporary<R> {
    fn drop(&mut self) {
        let mut live = live();
        if let Some(k) = live.paths.iter().position(|p| p == &self.path) {
            live.paths.swap_remove(k);
        }
        // Removes the file if it was not persisted (under the lock, so a handler never
        // races the removal).
        drop(self.file.take());
    }
}

/// Where a file goes: its name, its directory, and whether something is there now.
struct Destination<'a> {
    path: &'a Path,
    name: &'a std::ffi::OsStr,
    dir: &'a Path,
}

impl<'a> Destination<'a> {
    /// Refuses `path` unless it is absent or a regular file, and unless it names a file.
    fn check(path: &'a Path) -> Result<Destination<'a>, WriteError> {
        check_regular_destination(path)?;
        let name = path.file_name().ok_or_else(|| WriteError::NotRegular {
            path: path.to_path_buf(),
            kind: "not a file name",
        })?;
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        Ok(Destination { path, name, dir })
    }

    fn io_err(&self, step: &'static str) -> impl FnOnce(io::Error) -> WriteError + '_ {
        move |source: io::Error| WriteError::Io {
            path: self.path.to_path_buf(),
            step,
            source,
        }
    }

    /// A new temporary file beside the destination holding what `write` produced, flushed
    /// and synced to disk, with the mode of the file it replaces (if any). Dropping it
    /// removes it; until then [`remove_temporaries`] can.
    fn write_temporary<F>(&self, write: F) -> Result<Temporary, WriteError>
    where
        F: FnOnce(&mut dyn Write) -> io::Result<()>,
    {
        let mut prefix = OsString::from(".");
        prefix.push(self.name);
        prefix.push(".");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        #[cfg(unix)]
        {
            // As `File::create` would: 0666 less the umask (tempfile's default is 0600).
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let mut tmp = Temporary::create(|| builder.tempfile_in(self.dir))
            .map_err(self.io_err("cannot create a temporary file beside it"))?;
        // A replaced file keeps its permissions: a `chmod 600` file must not become 644.
        if let Ok(meta) = std::fs::metadata(self.path) {
            if meta.is_file() {
                tmp.as_file()
                    .set_permissions(meta.permissions())
                    .map_err(self.io_err("cannot give the temporary file the old mode"))?;
            }
        }
        {
            let mut out = BufWriter::new(tmp.as_file_mut());
            write(&mut out).map_err(|e| {
                match e.get_ref().and_then(|r| r.downcast_ref::<Contents>()) {
                    Some(c) => WriteError::Contents {
                        path: self.path.to_path_buf(),
                        reason: c.0.clone(),
                    },
                    None => self.io_err("writing the temporary file failed")(e),
                }
            })?;
            out.flush()
                .map_err(self.io_err("writing the temporary file failed"))?;
        }
        tmp.as_file()
            .sync_all()
            .map_err(self.io_err("syncing the temporary file to disk failed"))?;
        Ok(tmp)
    }

    /// Renames `tmp` over the destination.
    fn commit(&self, tmp: Temporary) -> Result<(), WriteError> {
        // Between the check and here the destination may have become a directory; the
        // rename then fails (and the temporary file is removed). A device or FIFO planted in
        // that window is replaced, which is what a rename of a regular file over it does.
        tmp.persist(self.path)
            .map_err(self.io_err("cannot rename the temporary file over it"))?;
        Ok(())
    }

    /// Makes the renames into the directory durable. Not every platform can open a
    /// directory; a failure here cannot undo the (already visible) new file, so it is not
    /// reported.
    fn sync_dir(&self) {
        if let Ok(d) = std::fs::File::open(self.dir) {
            let _ = d.sync_all();
        }
    }
}

/// Writes the file at `path` with what `write` produces, atomically (see the module docs).
///
/// `write` gets a buffered writer onto the temporary file; an error it returns aborts the
/// write, removes the temporary file and leaves any existing file at `path` untouched.
pub fn write_atomically<F>(path: &Path, write: F) -> Result<(), WriteError>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let dest = Destination::check(path)?;
    let tmp = dest.write_temporary(write)?;
    dest.commit(tmp)?;
    dest.sync_dir();
    Ok(())
}

/// True when `a` and `b` name the same file: the same path, the same name in the same
/// (canonical) directory, or the same existing file through links.
fn same_file(a: &Destination<'_>, b: &Destination<'_>) -> bool {
    if a.path == b.path {
        return true;
    }
    let dir = |d: &Destination<'_>| std::fs::canonicalize(d.dir).ok();
    if a.name == b.name && dir(a).is_some() && dir(a) == dir(b) {
        return true;
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(ma), Ok(mb)) = (std::fs::metadata(a.path), std::fs::metadata(b.path)) {
            return ma.dev() == mb.dev() && ma.ino() == mb.ino();
        }
    }
    false
}

/// Writes two files that belong together, such as a `.gltf` and the `.bin` buffer it
/// names, so that a reader never sees one without the other and a failure changes neither:
///
/// 1. Both destinations are checked before anything is created: each must be absent or a
///    regular file, and they must not be the same file ([`WriteError::NotRegular`],
///    [`WriteError::SameFile`]).
/// 2. Both are written to their own temporary files and synced (an error there, such as a
///    full disk, removes both temporaries and leaves both destinations untouched).
/// 3. Under an exclusive advisory lock on the destination directory (`flock`; shared by
///    every writer that uses this function, so concurrent pairs never interleave), `first`
///    is renamed into place, then `second`. If the second rename fails, the old `first` is
///    put back (it was kept as a hard link), or removed if there was none; only on a file
///    system without hard links does the new `first` then stay beside the old `second`.
///
/// Write the file readers open (the `.gltf`) as `second`: it appears last.
pub fn write_pair_atomically<F, G>(
    first: &Path,
    write_first: F,
    second: &Path,
    write_second: G,
) -> Result<(), WriteError>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
    G: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let a = Destination::check(first)?;
    let b = Destination::check(second)?;
    if same_file(&a, &b) {
        return Err(WriteError::SameFile {
            path: first.to_path_buf(),
            other: second.to_path_buf(),
        });
    }
    let tmp_a = a.write_temporary(write_first)?;
    let tmp_b = b.write_temporary(write_second)?;
    // Lock both directories (one when they are the same), in a fixed order.
    let mut dirs: Vec<PathBuf> = [a.dir, b.dir]
        .iter()
        .map(|d| std::fs::canonicalize(d).unwrap_or_else(|_| d.to_path_buf()))
        .collect();
    dirs.sort();
    dirs.dedup();
    let mut locks = Vec::with_capacity(dirs.len());
    for d in &dirs {
        locks.push(
            crate::dir_lock::DirLock::exclusive(d)
                .map_err(a.io_err("cannot lock the destination directory"))?,
        );
    }
    // The old `first`, to put back if `second` cannot be renamed (removed on drop).
    let backup = match std::fs::symlink_metadata(first) {
        Ok(_) => Temporary::create(|| {
            tempfile::Builder::new()
                .prefix(".")
                .suffix(".old")
                .make_in(a.dir, |p| std::fs::hard_link(first, p))
        })
        .ok(),
        Err(_) => None,
    };
    let existed = backup.is_some() || std::fs::symlink_metadata(first).is_ok();
    a.commit(tmp_a)?;
    if let Err(e) = b.commit(tmp_b) {
        match backup {
            Some(old) => {
                let _ = old.persist(first);
            }
            None if !existed => {
                let _ = std::fs::remove_file(first);
            }
            None => {}
        }
        return Err(e);
    }
    drop(backup);
    drop(locks);
    a.sync_dir();
    if a.dir != b.dir {
        b.sync_dir();
    }
    Ok(())
}

/// An error of the producer of a file's contents that is not an I/O error, carried
/// through [`write_atomically`]'s `io::Result` and reported as [`WriteError::Contents`].
#[derive(Debug)]
pub struct Contents(pub String);

impl std::fmt::Display for Contents {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Contents {}

impl Contents {
    /// Wraps `error`'s message as an `io::Error` for a [`write_atomically`] closure.
    pub fn io(error: impl std::fmt::Display) -> io::Error {
        io::Error::other(Contents(error.to_string()))
    }
}

/// Writes `bytes` to `path` atomically (see [`write_atomically`]).
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    write_atomically(path, |out| out.write_all(bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("ff-atomic-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn entries(d: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn replaces_a_file_and_leaves_nothing_else() {
        let d = dir("replace");
        let p = d.join("a.bin");
        std::fs::write(&p, b"old contents").unwrap();
        write_bytes(&p, b"new").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"new");
        assert_eq!(entries(&d), ["a.bin"]);
    }

    #[test]
    fn a_failing_producer_keeps_the_old_file_and_removes_the_temporary() {
        let d = dir("fail");
        let p = d.join("a.bin");
        std::fs::write(&p, b"old").unwrap();
        let e = write_atomically(&p, |out| {
            out.write_all(b"partial")?;
            Err(io::Error::other("disk on fire"))
        })
        .unwrap_err();
        assert!(e.to_string().contains("writing the temporary file"), "{e}");
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
        assert_eq!(entries(&d), ["a.bin"]);
        let e = write_atomically(&p, |_| Err(Contents::io("no rows"))).unwrap_err();
        assert!(matches!(e, WriteError::Contents { .. }), "{e}");
        assert_eq!(entries(&d), ["a.bin"]);
    }

    #[test]
    fn a_directory_is_refused_and_nothing_is_created() {
        let d = dir("isdir");
        let target = d.join("sub");
        std::fs::create_dir(&target).unwrap();
        let e = write_bytes(&target, b"x").unwrap_err();
        assert!(e.to_string().contains("a directory"), "{e}");
        assert_eq!(entries(&d), ["sub"]);
        assert!(entries(&target).is_empty());
    }

    #[cfg(unix)]
    #[test]
    fn a_planted_temporary_symlink_is_never_followed() {
        let d = dir("symlink");
        let victim = d.join("victim.txt");
        std::fs::write(&victim, b"precious").unwrap();
        // The names an old writer used; none of them may be opened.
        std::os::unix::fs::symlink(&victim, d.join("o.ffdb.tmp")).unwrap();
        std::os::unix::fs::symlink(&victim, d.join(".o.ffdb.tmp")).unwrap();
        write_bytes(&d.join("o.ffdb"), b"database").unwrap();
        assert_eq!(std::fs::read(&victim).unwrap(), b"precious");
        assert_eq!(std::fs::read(d.join("o.ffdb")).unwrap(), b"database");
        assert_eq!(
            entries(&d),
            [".o.ffdb.tmp", "o.ffdb", "o.ffdb.tmp", "victim.txt"]
        );
    }

    #[cfg(unix)]
    #[test]
    fn devices_and_links_to_directories_are_refused() {
        let e = write_bytes(Path::new("/dev/null"), b"x").unwrap_err();
        assert!(e.to_string().contains("a device"), "{e}");
        let d = dir("linkdir");
        std::os::unix::fs::symlink(&d, d.join("here")).unwrap();
        let e = write_bytes(&d.join("here"), b"x").unwrap_err();
        assert!(e.to_string().contains("a directory"), "{e}");
    }

    /// The contents of a pair: `first` holds `n` bytes, `second` says how many.
    fn pair(d: &Path, n: usize) -> Result<(), WriteError> {
        write_pair_atomically(
            &d.join("g.bin"),
            |out| out.write_all(&vec![b'x'; n]),
            &d.join("g.gltf"),
            |out| write!(out, "{n}"),
        )
    }

    #[test]
    fn a_pair_is_written_whole_and_leaves_nothing_else() {
        let d = dir("pair");
        pair(&d, 5).unwrap();
        assert_eq!(entries(&d), ["g.bin", "g.gltf"]);
        assert_eq!(std::fs::read(d.join("g.gltf")).unwrap(), b"5");
        // A failing second producer leaves both old files and no temporary.
        let e = write_pair_atomically(
            &d.join("g.bin"),
            |out| out.write_all(b"new buffer"),
            &d.join("g.gltf"),
            |_| Err(io::Error::other("disk full")),
        )
        .unwrap_err();
        assert!(e.to_string().contains("g.gltf"), "{e}");
        assert_eq!(std::fs::read(d.join("g.bin")).unwrap(), b"xxxxx");
        assert_eq!(entries(&d), ["g.bin", "g.gltf"]);
    }

    #[test]
    fn a_pair_of_one_file_is_refused_before_writing() {
        // `--format gltf --out same.bin` would write the JSON over its own buffer.
        let d = dir("pairsame");
        std::fs::write(d.join("same.bin"), b"old").unwrap();
        std::fs::create_dir(d.join("sub")).unwrap();
        for other in [
            d.join("same.bin"),
            d.join("sub").join("..").join("same.bin"),
        ] {
            let e = write_pair_atomically(
                &d.join("same.bin"),
                |out| out.write_all(b"bin"),
                &other,
                |out| out.write_all(b"json"),
            )
            .unwrap_err();
            assert!(matches!(e, WriteError::SameFile { .. }), "{e}");
        }
        assert_eq!(std::fs::read(d.join("same.bin")).unwrap(), b"old");
        assert_eq!(entries(&d), ["same.bin", "sub"]);
    }

    #[cfg(unix)]
    #[test]
    fn a_pair_with_a_fifo_or_device_is_refused_before_the_other_is_touched() {
        // A FIFO `q.gltf` must fail before `q.bin` is replaced, and `/dev/full` as the
        // `.gltf` must not create `/dev/full.bin`.
        let d = dir("pairfifo");
        std::fs::write(d.join("q.bin"), b"DATA").unwrap();
        let made = std::process::Command::new("mkfifo")
            .arg(d.join("q.gltf"))
            .status()
            .unwrap();
        assert!(made.success());
        let e = write_pair_atomically(
            &d.join("q.bin"),
            |out| out.write_all(b"bin"),
            &d.join("q.gltf"),
            |out| out.write_all(b"json"),
        )
        .unwrap_err();
        assert!(e.to_string().contains("FIFO"), "{e}");
        assert_eq!(std::fs::read(d.join("q.bin")).unwrap(), b"DATA");
        assert_eq!(entries(&d), ["q.bin", "q.gltf"]);
        let e = write_pair_atomically(
            &d.join("full.bin"),
            |out| out.write_all(b"bin"),
            Path::new("/dev/full"),
            |out| out.write_all(b"json"),
        )
        .unwrap_err();
        assert!(e.to_string().contains("a device"), "{e}");
        assert!(!d.join("full.bin").exists());
    }

    #[test]
    fn concurrent_writers_of_one_pair_leave_a_matching_pair() {
        // Concurrent bakes to one `g.gltf` must leave a `.gltf` whose byteLength matches
        // its `.bin`.
        let d = dir("pairrace");
        for round in 0..15 {
            std::thread::scope(|s| {
                for k in 0..6 {
                    let d = &d;
                    s.spawn(move || pair(d, 1000 + 997 * k + round).unwrap());
                }
            });
            let said: usize = std::fs::read_to_string(d.join("g.gltf"))
                .unwrap()
                .parse()
                .unwrap();
            let len = std::fs::metadata(d.join("g.bin")).unwrap().len() as usize;
            assert_eq!(said, len, "round {round}");
            assert_eq!(entries(&d), ["g.bin", "g.gltf"], "round {round}");
        }
    }

    #[cfg(unix)]
    #[test]
    fn a_replaced_file_keeps_its_mode() {
        // `chmod 600 exist.csv` must survive the replacement (not become 644).
        use std::os::unix::fs::PermissionsExt;
        let d = dir("keepmode");
        let p = d.join("exist.csv");
        std::fs::write(&p, b"old").unwrap();
        for mode in [0o600, 0o640, 0o755] {
            std::fs::set_permissions(&p, std::fs::Permissions::from_mode(mode)).unwrap();
            write_bytes(&p, b"new").unwrap();
            let got = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
            assert_eq!(got, mode);
        }
        // Both files of a pair too.
        std::fs::write(d.join("g.bin"), b"").unwrap();
        std::fs::set_permissions(d.join("g.bin"), std::fs::Permissions::from_mode(0o600)).unwrap();
        pair(&d, 3).unwrap();
        let got = std::fs::metadata(d.join("g.bin"))
            .unwrap()
            .permissions()
            .mode()
            & 0o777;
        assert_eq!(got, 0o600);
    }

    #[cfg(unix)]
    #[test]
    fn a_new_file_gets_the_usual_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let d = dir("perm");
        let reference = d.join("plain");
        std::fs::write(&reference, b"").unwrap();
        let p = d.join("atomic");
        write_bytes(&p, b"").unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&p), mode(&reference));
    }
}
