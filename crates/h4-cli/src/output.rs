//! Where the CLI writes: stdout or a file, with a closed stdout (`h4 run | head -1`) ending the
//! program quietly instead of panicking.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use anyhow::Context;

/// An output destination named on the command line: `-` is stdout.
#[derive(Debug)]
pub enum Sink {
    Stdout(BufWriter<io::Stdout>),
    File(BufWriter<File>),
}

impl Sink {
    /// Opens `path`, or stdout for `-`.
    pub fn open(path: &Path) -> anyhow::Result<Self> {
        if path.as_os_str() == "-" {
            return Ok(Self::Stdout(BufWriter::new(io::stdout())));
        }
        let file =
            File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
        Ok(Self::File(BufWriter::new(file)))
    }

    pub fn stdout() -> Self {
        Self::Stdout(BufWriter::new(io::stdout()))
    }

    fn writer(&mut self) -> &mut dyn Write {
        match self {
            Self::Stdout(w) => w,
            Self::File(w) => w,
        }
    }

    /// Writes one line.
    pub fn line(&mut self, text: &str) -> io::Result<()> {
        writeln!(self.writer(), "{text}")
    }

    pub fn finish(mut self) -> io::Result<()> {
        self.writer().flush()
    }
}

/// Writes text and a newline to stdout.
pub fn print_out(text: &str) -> anyhow::Result<()> {
    let mut out = Sink::stdout();
    out.line(text)?;
    out.finish()?;
    Ok(())
}

/// Whether an error is stdout (or a pipe) having been closed by the reader.
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|cause| {
        cause
            .downcast_ref::<io::Error>()
            .is_some_and(|io| io.kind() == io::ErrorKind::BrokenPipe)
    })
}
