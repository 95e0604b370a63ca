//! What the user reads: results on standard output (a closed pipe ends the
//! program quietly), warnings and errors on standard error, each cause of
//! an error once.

use std::io::{ErrorKind, Write};

/// Writes `text` and a newline to standard output. A closed pipe
/// (`isopack info x | head -1`) is not an error.
pub fn line(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}").and_then(|()| out.flush()) {
        Err(e) if e.kind() != ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}

/// Prints a warning on standard error.
pub fn warn(text: &str) {
    eprintln!("warning: {text}");
}

/// Prints `error: ...` and then every cause whose text the lines above do
/// not already contain (library errors often repeat their source).
pub fn report(error: &anyhow::Error) {
    let mut shown = error.to_string();
    eprintln!("error: {shown}");
    for cause in error.chain().skip(1) {
        let text = cause.to_string();
        if !shown.contains(&text) {
            eprintln!("  because: {text}");
            shown.push('\n');
            shown.push_str(&text);
        }
    }
}
