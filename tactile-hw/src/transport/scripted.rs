//! [`ScriptedStream`]: an in-memory device for protocol tests.

use std::io::{Cursor, ErrorKind, Read, Write};

/// An in-memory byte stream standing in for a device: reads return a fixed script (the
/// device's lines), writes are collected (the host's commands).
///
/// After the script, reads report end of stream (the device hung up), or, for
/// [`ScriptedStream::silent`], `WouldBlock` forever (the device stopped answering but the
/// line stays open), which [`super::LineTransport`] turns into a timeout. `&mut
/// ScriptedStream` is a stream too, so a test can hand it to a client or an emulator and
/// read [`ScriptedStream::written`] afterwards.
///
/// ```
/// use tactile_hw::transport::{LineConfig, LineTransport, ScriptedStream};
/// let mut t = LineTransport::new(ScriptedStream::new("# boot\r\nV 512\n"), "script", LineConfig::default());
/// t.send_line("READ").unwrap();
/// let args = t.expect("V", "a `V <counts>` line").unwrap();
/// assert_eq!(t.parse_arg::<u16>(&args, 0, "counts").unwrap(), 512);
/// assert_eq!(t.get_ref().written(), b"READ\n");
/// // The script is exhausted: end of stream is a disconnect.
/// assert!(matches!(t.recv_line("anything"), Err(tactile_hw::HwError::Disconnected { .. })));
/// ```
#[derive(Debug, Clone, Default)]
pub struct ScriptedStream {
    rx: Cursor<Vec<u8>>,
    tx: Vec<u8>,
    silent: bool,
}

impl ScriptedStream {
    /// A stream that reads `script`, then reports end of stream.
    pub fn new(script: impl Into<Vec<u8>>) -> Self {
        Self {
            rx: Cursor::new(script.into()),
            tx: Vec::new(),
            silent: false,
        }
    }

    /// A stream that reads `script`, then never returns data (`WouldBlock`).
    pub fn silent(script: impl Into<Vec<u8>>) -> Self {
        Self {
            silent: true,
            ..Self::new(script)
        }
    }

    /// Everything written to the stream so far.
    pub fn written(&self) -> &[u8] {
        &self.tx
    }

    /// [`ScriptedStream::written`] as text (invalid UTF-8 replaced).
    pub fn written_text(&self) -> String {
        String::from_utf8_lossy(&self.tx).into_owned()
    }
}

impl Read for ScriptedStream {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.rx.read(buf)?;
        if n == 0 && self.silent && !buf.is_empty() {
            return Err(std::io::Error::new(
                ErrorKind::WouldBlock,
                "scripted device is silent",
            ));
        }
        Ok(n)
    }
}

impl Write for ScriptedStream {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.tx.extend_from_slice(buf);
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_script_then_eof_or_would_block() {
        let mut buf = [0u8; 8];
        let mut s = ScriptedStream::new("ab");
        assert_eq!(s.read(&mut buf).unwrap(), 2);
        assert_eq!(s.read(&mut buf).unwrap(), 0);
        let mut q = ScriptedStream::silent("c");
        assert_eq!(q.read(&mut buf).unwrap(), 1);
        assert_eq!(q.read(&mut buf).unwrap_err().kind(), ErrorKind::WouldBlock);
        write!(&mut q, "x{}", 1).unwrap();
        // `&mut ScriptedStream` is a stream as well
        fn takes_stream(mut s: impl Write) {
            s.write_all(b"\n").unwrap();
        }
        takes_stream(&mut q);
        assert_eq!(q.written(), b"x1\n");
        assert_eq!(q.written_text(), "x1\n");
    }
}
