//! Lines to standard output that end the program quietly when the reader
//! has gone (`cargo xtask bench md | head -1`), where `println!` panics.

use std::io::{ErrorKind, Write};

use anyhow::Context;

/// Writes `line` and a newline to standard output and flushes it. A closed
/// pipe exits with status 0 (the reader has what it wanted); any other
/// write error is returned.
pub fn line(line: std::fmt::Arguments) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{line}").and_then(|()| out.flush()) {
        Err(e) if e.kind() == ErrorKind::BrokenPipe => std::process::exit(0),
        result => result.context("writing to standard output"),
    }
}
