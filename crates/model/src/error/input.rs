//! Reading a file the user names (issue 31, class 4): it must be a regular file (a device
//! such as `/dev/zero` or a FIFO never ends) of at most a stated size, read whole; line
//! readers cap a line's length. The errors are `std::io::Error`s of kind `InvalidInput` /
//! `InvalidData`, so `error::environment_failure` keeps them bad input (exit 2).
use std::io::{BufRead, ErrorKind, Read};
use std::path::Path;

const MIB: u64 = 1 << 20;
/// A scenario, its base, a sweep file, a run directory's JSON or scenario copy: 16 MiB (the
/// shipped ones are under 10 kB).
pub const TOML_MAX: u64 = 16 * MIB;
/// A URDF: 64 MiB (the shipped one is 20 kB; a URDF with inline meshes stays far below).
pub const URDF_MAX: u64 = 64 * MIB;
/// A mesh (STL, OBJ): 256 MiB (about 5 million triangles of binary STL).
pub const MESH_MAX: u64 = 256 * MIB;
/// A CSV table read whole (`runs.csv`, a pass map): 256 MiB (a 100 000-run batch is ~50 MB).
pub const CSV_MAX: u64 = 256 * MIB;
/// A line of a trace or a CSV: 1 MiB (a trace row is about 2 kB).
pub const LINE_MAX: u64 = MIB;

/// The bytes of `path`, refused when it is not a regular file or larger than `cap`.
pub fn read_bytes(path: &Path, cap: u64) -> std::io::Result<Vec<u8>> {
    let meta = std::fs::metadata(path)?;
    // a directory keeps the OS's own error (EISDIR, from the read below)
    if !meta.is_file() && !meta.is_dir() {
        return Err(std::io::Error::new(
            ErrorKind::InvalidInput,
            "not a regular file (a device, a FIFO or a socket)",
        ));
    }
    if meta.len() > cap {
        return Err(too_large(meta.len(), cap));
    }
    let mut bytes = Vec::new();
    // the file may grow between the two: read at most one byte more than the cap
    std::fs::File::open(path)?
        .take(cap + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > cap {
        return Err(too_large(bytes.len() as u64, cap));
    }
    Ok(bytes)
}

/// As [`read_bytes`], as UTF-8 text (std's message for text that is not).
pub fn read_text(path: &Path, cap: u64) -> std::io::Result<String> {
    String::from_utf8(read_bytes(path, cap)?).map_err(|_| {
        std::io::Error::new(ErrorKind::InvalidData, "stream did not contain valid UTF-8")
    })
}

fn too_large(len: u64, cap: u64) -> std::io::Error {
    std::io::Error::new(
        ErrorKind::InvalidData,
        format!(
            "{len} bytes, larger than the {} MiB such a file may have",
            cap / MIB
        ),
    )
}

/// Reads one line into `buf` (cleared first), at most [`LINE_MAX`] bytes: `Ok(None)` for a
/// longer one (what is left of it unread), else the bytes read (0 at the end).
pub fn read_line_capped(
    input: &mut impl BufRead,
    buf: &mut String,
) -> std::io::Result<Option<usize>> {
    buf.clear();
    let got = input.take(LINE_MAX + 1).read_line(buf)?;
    if got as u64 > LINE_MAX {
        return Ok(None);
    }
    Ok(Some(got))
}

/// A CSV table read whole ([`CSV_MAX`]), none of its lines longer than [`LINE_MAX`].
pub fn read_table(path: &Path) -> std::io::Result<String> {
    let text = read_text(path, CSV_MAX)?;
    if let Some(i) = text.split('\n').position(|l| l.len() as u64 > LINE_MAX) {
        return Err(std::io::Error::new(
            ErrorKind::InvalidData,
            format!("line {}: longer than {LINE_MAX} bytes", i + 1),
        ));
    }
    Ok(text)
}
