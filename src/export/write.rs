//! Writing output files safely.
//!
//! - Each file is written to a temporary file created exclusively, with an
//!   unpredictable name, in the target folder (the tempfile crate), synced,
//!   then renamed over the final name. A symlink planted at any name is
//!   never followed: the temporary name cannot be guessed, and the rename
//!   replaces a symlink at the final name instead of writing through it.
//! - Temporary names are [`TEMP_PREFIX`] + 8 random characters +
//!   [`TEMP_SUFFIX`] (21 characters), so a final name of up to 255
//!   characters works, and temporaries of a killed run are recognised.
//! - An [`OutputDir`] holds an exclusive lock on the folder (flock on the
//!   folder itself, through fs4) while a build writes its set of files, so
//!   two runs into one folder take turns and never mix their files. On
//!   opening, it removes the temporaries that killed runs left behind.
//! - [`OutputDir::write_set`] removes the set's manifest first and writes it
//!   last: a set with a manifest whose sizes and CRC-32s match is complete.

use crate::error::Error;
use std::fs::File;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// Start of every temporary file name.
pub const TEMP_PREFIX: &str = ".cutfold-";
/// End of every temporary file name.
pub const TEMP_SUFFIX: &str = ".tmp";
/// Random characters in a temporary file name.
pub const TEMP_RANDOM_CHARS: usize = 8;
/// End of a build's manifest name: `{stem}.manifest.json`.
pub const MANIFEST_SUFFIX: &str = ".manifest.json";
/// Longest file name most file systems take, bytes.
pub const NAME_MAX_BYTES: usize = 255;

/// The manifest's file name for a set: `{stem}.manifest.json`, or, when
/// that would pass [`NAME_MAX_BYTES`], the stem cut short plus the CRC-32
/// of the whole stem (so long stems still get distinct manifests).
#[must_use]
pub fn manifest_name(stem: &str) -> String {
    let name = format!("{stem}{MANIFEST_SUFFIX}");
    if name.len() <= NAME_MAX_BYTES {
        return name;
    }
    let room = NAME_MAX_BYTES - MANIFEST_SUFFIX.len() - 9;
    let mut cut = room;
    while !stem.is_char_boundary(cut) {
        cut -= 1;
    }
    format!(
        "{}-{:08x}{MANIFEST_SUFFIX}",
        &stem[..cut],
        crc32fast::hash(stem.as_bytes())
    )
}

fn write_error(path: &Path, source: std::io::Error) -> Error {
    Error::Write {
        path: path.display().to_string(),
        source,
    }
}

/// Whether `name` is a temporary file of cutfold: this version's
/// (`.cutfold-XXXXXXXX.tmp`) or an older one's (`.NAME.tmp-PID`).
#[must_use]
pub fn is_temporary(name: &str) -> bool {
    let new = name.starts_with(TEMP_PREFIX)
        && name.ends_with(TEMP_SUFFIX)
        && name.len() == TEMP_PREFIX.len() + TEMP_RANDOM_CHARS + TEMP_SUFFIX.len();
    let old = name.starts_with('.')
        && name
            .rsplit_once(".tmp-")
            .is_some_and(|(_, pid)| !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()));
    new || old
}

/// Writes `bytes` to `path` through an exclusively created temporary file
/// in the same folder: written, synced, renamed. A failed or killed run
/// never leaves a half-written file at `path`. Takes no lock: use
/// [`OutputDir`] when other runs may write to the same folder.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| write_error(path, e))?;
    let mut b = tempfile::Builder::new();
    b.prefix(TEMP_PREFIX)
        .suffix(TEMP_SUFFIX)
        .rand_bytes(TEMP_RANDOM_CHARS);
    #[cfg(unix)]
    {
        // Like a plain file (the umask applies), not owner-only.
        use std::os::unix::fs::PermissionsExt;
        b.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut tmp = b.tempfile_in(dir).map_err(|e| write_error(path, e))?;
    tmp.write_all(bytes)
        .and_then(|_| tmp.as_file().sync_all())
        .map_err(|e| write_error(path, e))?;
    // On error the temporary is removed when `tmp` drops.
    tmp.persist(path).map_err(|e| write_error(path, e.error))?;
    Ok(())
}

/// Checks, before any work, that `path` can be an output folder: missing
/// (it will be created) or a folder. An existing file is
/// [`Error::OutputNotFolder`].
pub fn check_folder(path: &Path) -> Result<(), Error> {
    if path.exists() && !path.is_dir() {
        return Err(Error::OutputNotFolder {
            path: path.display().to_string(),
        });
    }
    Ok(())
}

/// An output folder, locked for this run while the value lives.
#[derive(Debug)]
pub struct OutputDir {
    path: PathBuf,
    // The flock is released when the handle closes.
    lock: File,
}

impl OutputDir {
    /// Creates the folder if missing, waits for the exclusive lock on it,
    /// then removes temporaries left by killed runs. An existing file at
    /// `path` is [`Error::OutputNotFolder`].
    pub fn open(path: &Path) -> Result<OutputDir, Error> {
        check_folder(path)?;
        std::fs::create_dir_all(path).map_err(|e| write_error(path, e))?;
        // Unix locks the folder itself, so no lock file is left in it;
        // elsewhere a folder cannot be opened as a file.
        #[cfg(unix)]
        let lock = File::open(path).map_err(|e| write_error(path, e))?;
        #[cfg(not(unix))]
        let lock = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(path.join(".cutfold.lock"))
            .map_err(|e| write_error(path, e))?;
        fs4::fs_std::FileExt::lock_exclusive(&lock).map_err(|e| write_error(path, e))?;
        let dir = OutputDir {
            path: path.to_path_buf(),
            lock,
        };
        dir.remove_temporaries();
        Ok(dir)
    }

    /// The folder.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Removes every temporary file in the folder. Safe while the lock is
    /// held: any temporary there belongs to a run that has died. Returns
    /// how many were removed.
    pub fn remove_temporaries(&self) -> usize {
        self.remove_matching(is_temporary, &[])
    }

    /// Removes the files of the folder whose name `matches` and is not in
    /// `keep` (say, the `panel-N.svg` sheets of an earlier, larger panel),
    /// and returns how many were removed. Files that cannot be removed are
    /// left as they are.
    pub fn remove_matching(&self, matches: impl Fn(&str) -> bool, keep: &[&str]) -> usize {
        let Ok(entries) = std::fs::read_dir(&self.path) else {
            return 0;
        };
        let mut n = 0;
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().to_string();
            let is_file = e.file_type().is_ok_and(|t| t.is_file() || t.is_symlink());
            if is_file
                && matches(&name)
                && !keep.contains(&name.as_str())
                && std::fs::remove_file(e.path()).is_ok()
            {
                n += 1;
            }
        }
        n
    }

    /// Writes one file into the folder (see [`write_atomic`]) and returns
    /// its path.
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<PathBuf, Error> {
        let path = self.path.join(name);
        write_atomic(&path, bytes)?;
        Ok(path)
    }

    /// Writes a build's set of files: removes its manifest ([`manifest_name`]),
    /// writes every file, syncs the folder, then writes the manifest (file
    /// names, sizes and CRC-32s) last. Calls `on_written` with each path
    /// as soon as that file is in place (the manifest's last) and returns
    /// the paths.
    pub fn write_set(
        &self,
        stem: &str,
        files: &[(String, Vec<u8>)],
        mut on_written: impl FnMut(&Path),
    ) -> Result<Vec<PathBuf>, Error> {
        let manifest = self.path.join(manifest_name(stem));
        match std::fs::remove_file(&manifest) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(write_error(&manifest, e))
            }
            _ => {}
        }
        let mut out = Vec::with_capacity(files.len() + 1);
        for (name, bytes) in files {
            let path = self.write(name, bytes)?;
            on_written(&path);
            out.push(path);
        }
        self.sync()?;
        let text = manifest_json(files);
        let path = self.write(&manifest_name(stem), text.as_bytes())?;
        self.sync()?;
        on_written(&path);
        out.push(path);
        Ok(out)
    }

    /// Syncs the folder, so the renames are on disk.
    fn sync(&self) -> Result<(), Error> {
        // Not every platform can sync a folder; the renames stand anyway.
        let _ = self.lock.sync_all();
        Ok(())
    }
}

/// The manifest of a set of files: the tool, then each file's name, size
/// in bytes and CRC-32 (hex), in the order written.
#[must_use]
pub fn manifest_json(files: &[(String, Vec<u8>)]) -> String {
    let list: Vec<serde_json::Value> = files
        .iter()
        .map(|(name, bytes)| {
            serde_json::json!({
                "name": name,
                "bytes": bytes.len(),
                "crc32": format!("{:08x}", crc32fast::hash(bytes)),
            })
        })
        .collect();
    let v = serde_json::json!({
        "tool": format!("cutfold {}", env!("CARGO_PKG_VERSION")),
        "files": list,
    });
    serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"
}

/// Checks a folder's set against its manifest: `Ok(names)` when every file
/// it lists is there with its size and CRC-32, else a sentence saying what
/// differs (no manifest means the set is incomplete).
pub fn verify_set(dir: &Path, stem: &str) -> Result<Vec<String>, String> {
    let path = dir.join(manifest_name(stem));
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut names = Vec::new();
    for f in v["files"].as_array().into_iter().flatten() {
        let name = f["name"].as_str().unwrap_or_default();
        let bytes = std::fs::read(dir.join(name)).map_err(|e| format!("{name}: {e}"))?;
        let crc = format!("{:08x}", crc32fast::hash(&bytes));
        if f["bytes"].as_u64() != Some(bytes.len() as u64) || f["crc32"].as_str() != Some(&crc) {
            return Err(format!("{name} is not the file the manifest lists"));
        }
        names.push(name.to_string());
    }
    Ok(names)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporaries_are_recognised_and_short() {
        assert!(is_temporary(".cutfold-a1B2c3D4.tmp"));
        assert!(is_temporary(".oscillator.svg.tmp-12345"));
        assert!(!is_temporary("oscillator.svg"));
        assert!(!is_temporary(".cutfold-a1B2c3D4.tmp.svg"));
        assert!(!is_temporary(".hidden.tmp-"));
        assert_eq!(
            TEMP_PREFIX.len() + TEMP_RANDOM_CHARS + TEMP_SUFFIX.len(),
            21
        );
        assert_eq!(manifest_name("oscillator"), "oscillator.manifest.json");
        let long = manifest_name(&"n".repeat(251));
        assert_eq!(long.len(), NAME_MAX_BYTES);
        assert_ne!(long, manifest_name(&"n".repeat(250)));
    }

    #[test]
    fn a_set_is_written_with_its_manifest_last() {
        let t = tempfile::tempdir().unwrap();
        std::fs::write(t.path().join(".cutfold-AAAAAAAA.tmp"), b"left by kill -9").unwrap();
        let d = OutputDir::open(t.path()).unwrap();
        assert!(!t.path().join(".cutfold-AAAAAAAA.tmp").exists());
        let files = vec![
            ("a.svg".to_string(), b"<svg/>".to_vec()),
            ("a.dxf".to_string(), b"0\nEOF\n".to_vec()),
        ];
        let mut seen = Vec::new();
        let paths = d
            .write_set("a", &files, |p| seen.push(p.to_path_buf()))
            .unwrap();
        assert_eq!(seen, paths);
        assert_eq!(paths.last().unwrap(), &t.path().join("a.manifest.json"));
        assert_eq!(verify_set(t.path(), "a").unwrap(), ["a.svg", "a.dxf"]);
        std::fs::write(t.path().join("a.svg"), b"<svg></svg>").unwrap();
        assert!(verify_set(t.path(), "a").is_err());
        // Names up to the system's 255 bytes work.
        let long = format!("{}.svg", "n".repeat(251));
        d.write(&long, b"x").unwrap();
        assert_eq!(std::fs::read(t.path().join(&long)).unwrap(), b"x");
        let left: Vec<String> = std::fs::read_dir(t.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            .filter(|n| n.starts_with('.'))
            .collect();
        assert!(left.is_empty(), "{left:?}");
    }

    #[test]
    fn a_file_is_not_an_output_folder() {
        let t = tempfile::tempdir().unwrap();
        let f = t.path().join("afile");
        std::fs::write(&f, b"keep me").unwrap();
        let e = OutputDir::open(&f).unwrap_err();
        assert!(matches!(e, Error::OutputNotFolder { .. }), "{e}");
        assert_eq!(std::fs::read(&f).unwrap(), b"keep me");
    }

    #[cfg(unix)]
    #[test]
    fn a_planted_symlink_is_replaced_not_followed() {
        let t = tempfile::tempdir().unwrap();
        let victim = t.path().join("victim");
        std::fs::write(&victim, b"precious").unwrap();
        std::os::unix::fs::symlink(&victim, t.path().join("a.svg")).unwrap();
        OutputDir::open(t.path())
            .unwrap()
            .write("a.svg", b"new")
            .unwrap();
        assert_eq!(std::fs::read(&victim).unwrap(), b"precious");
        let m = std::fs::symlink_metadata(t.path().join("a.svg")).unwrap();
        assert!(m.file_type().is_file());
    }

    #[test]
    fn stale_files_are_removed_on_request() {
        let t = tempfile::tempdir().unwrap();
        for n in ["panel-1.svg", "panel-2.svg", "panel-3.svg", "other.svg"] {
            std::fs::write(t.path().join(n), b"x").unwrap();
        }
        let d = OutputDir::open(t.path()).unwrap();
        let n = d.remove_matching(|n| n.starts_with("panel-"), &["panel-1.svg"]);
        assert_eq!(n, 2);
        assert!(t.path().join("panel-1.svg").exists() && t.path().join("other.svg").exists());
    }
}
