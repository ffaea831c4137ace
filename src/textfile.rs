//! Text input shared by every reader (motion files, ratings, EMG): UTF-8 decoding that names the
//! line where the text stops being UTF-8.

/// The message for a file that is not UTF-8 text.
pub const NOT_UTF8: &str = "the file is not UTF-8 text; save it as UTF-8 (or ASCII)";

/// Decode `bytes` as UTF-8 with a leading byte-order mark dropped, or return the 1-based line
/// of the first invalid byte.
pub fn decode_utf8(bytes: &[u8]) -> Result<&str, usize> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        bytes[..e.valid_up_to()]
            .iter()
            .filter(|b| **b == b'\n')
            .count()
            + 1
    })?;
    Ok(text.strip_prefix('\u{feff}').unwrap_or(text))
}

/// Write `bytes` to `path` atomically: to a temporary file in the same folder, synced, then
/// renamed over `path`, so that a reader never sees a half-written file and a failed write
/// leaves the old file as it was.
pub fn write_atomic(path: &std::path::Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".to_string());
    let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
