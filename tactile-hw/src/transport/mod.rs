//! A reusable ASCII line-protocol layer over any byte stream.
//!
//! [`LineTransport`] wraps anything that is `Read + Write` — a serial port (feature
//! `serial`: [`open_serial`]), one end of a pseudo-terminal, a TCP or Unix socket, an
//! in-memory pipe — and turns it into request/reply lines with a per-line deadline and
//! typed errors:
//!
//! - lines are ASCII, end with `\n` (a trailing `\r` is dropped), at most
//!   [`LineConfig::max_line_len`] bytes;
//! - a device line starting with `#` is a comment (debug output of a sketch) and is skipped
//!   by [`LineTransport::recv_reply`];
//! - a device line `ERR <message>` becomes [`HwError::DeviceError`];
//! - end of stream, hang-up and broken pipe become [`HwError::Disconnected`], a line not
//!   completed within [`LineConfig::timeout`] becomes [`HwError::Timeout`], a malformed line
//!   [`HwError::Protocol`] naming the line and its number, any other I/O failure
//!   [`HwError::Transport`].
//!
//! The transport knows nothing about samples or frames; the protocol on top attaches its
//! progress to the error with [`HwError::with_progress`].
//!
//! # Streams and timeouts
//!
//! The deadline is checked between reads, so a read must itself return within a bounded
//! time: serial ports and sockets with a read timeout (a short one, e.g. 20 ms, is best:
//! `open_serial` sets it), or streams that never block. A read that fails with
//! `TimedOut`, `WouldBlock` or `Interrupted` is retried until the deadline.
//!
//! # Adding a protocol
//!
//! 1. Write a client struct that owns a `LineTransport<S>` for a generic
//!    `S: Read + Write` (so tests can use a pseudo-terminal or an in-memory stream).
//! 2. Do a handshake first with [`LineTransport::handshake`] (`HELLO` → `HELLO <device>
//!    <version>`), so a wrong sketch fails with [`HwError::Handshake`] at connect time.
//! 3. Give every command one method: [`LineTransport::send_line`] the request, then
//!    [`LineTransport::expect`] the reply keyword, and parse the arguments with
//!    [`LineTransport::parse_arg`] (a bad number is a [`HwError::Protocol`] naming the
//!    line).
//! 4. In the action loop, map every error with [`HwError::with_progress`] so the frames
//!    already read travel inside the error.
//! 5. Unit-test the client's parsing on a [`ScriptedStream`] (the device's lines as a
//!    script, the host's commands collected).
//! 6. Write a device emulator that answers the same lines from a simulator and test the
//!    client end to end through `serialport::TTYPort::pair()` (see
//!    [`crate::strain_gripper::serial`] and `tests/strain_serial.rs`).

use std::io::{ErrorKind, Read, Write};
use std::time::{Duration, Instant};

use crate::{HwError, Result};

mod scripted;
pub use scripted::ScriptedStream;

/// Settings of a line transport.
#[derive(Debug, Clone, PartialEq)]
pub struct LineConfig {
    /// Longest wait for one complete line.
    pub timeout: Duration,
    /// Longest accepted line, bytes (without the line ending).
    pub max_line_len: usize,
}

impl Default for LineConfig {
    /// One second per line, 256-byte lines.
    fn default() -> Self {
        Self {
            timeout: Duration::from_secs(1),
            max_line_len: 256,
        }
    }
}

/// ASCII lines over a byte stream, with deadlines and typed errors.
///
/// See [`ScriptedStream`] for an example on an in-memory device.
#[derive(Debug)]
pub struct LineTransport<S> {
    stream: S,
    port: String,
    config: LineConfig,
    buf: Vec<u8>,
    line_no: u64,
    last_line: String,
}

impl<S: Read + Write> LineTransport<S> {
    /// Wrap `stream`, named `port` in errors.
    pub fn new(stream: S, port: impl Into<String>, config: LineConfig) -> Self {
        Self {
            stream,
            port: port.into(),
            config,
            buf: Vec::with_capacity(128),
            line_no: 0,
            last_line: String::new(),
        }
    }

    /// The port name used in errors.
    pub fn port(&self) -> &str {
        &self.port
    }

    /// The settings.
    pub fn config(&self) -> &LineConfig {
        &self.config
    }

    /// Change the per-line timeout.
    pub fn set_timeout(&mut self, timeout: Duration) {
        self.config.timeout = timeout;
    }

    /// Number of lines received so far (the last one's `line_no` in errors).
    pub fn lines_received(&self) -> u64 {
        self.line_no
    }

    /// The wrapped stream.
    pub fn get_ref(&self) -> &S {
        &self.stream
    }

    /// The wrapped stream, mutably.
    pub fn get_mut(&mut self) -> &mut S {
        &mut self.stream
    }

    /// Give the stream back (bytes received after the last line are lost).
    pub fn into_inner(self) -> S {
        self.stream
    }

    fn io_error(&self, e: std::io::Error, expected: &str) -> HwError {
        match e.kind() {
            ErrorKind::UnexpectedEof
            | ErrorKind::BrokenPipe
            | ErrorKind::ConnectionReset
            | ErrorKind::ConnectionAborted
            | ErrorKind::NotConnected => HwError::Disconnected {
                port: self.port.clone(),
                after_samples: 0,
                partial: vec![],
            },
            ErrorKind::TimedOut | ErrorKind::WouldBlock => self.timeout_error(expected),
            // EIO is what Linux gives on a pseudo-terminal whose other end was closed.
            _ if e.raw_os_error() == Some(5) => HwError::Disconnected {
                port: self.port.clone(),
                after_samples: 0,
                partial: vec![],
            },
            _ => HwError::Transport {
                port: self.port.clone(),
                reason: e.to_string(),
                after_samples: 0,
                partial: vec![],
            },
        }
    }

    fn timeout_error(&self, expected: &str) -> HwError {
        HwError::Timeout {
            port: self.port.clone(),
            timeout_ms: self.config.timeout.as_millis() as u64,
            expected: expected.into(),
            after_samples: 0,
            partial: vec![],
        }
    }

    /// A [`HwError::Protocol`] about the last line received.
    pub fn protocol_error(&self, expected: impl Into<String>) -> HwError {
        HwError::Protocol {
            port: self.port.clone(),
            line_no: self.line_no,
            line: self.last_line.clone(),
            expected: expected.into(),
            after_samples: 0,
            partial: vec![],
        }
    }

    /// Send one line (`\n` is appended) and flush.
    ///
    /// # Errors
    /// `InvalidParam` (in [`HwError::Core`]) for a line with a line break or non-ASCII
    /// byte; [`HwError::Disconnected`], [`HwError::Timeout`] or [`HwError::Transport`] from
    /// the stream. A flush failing with [`ErrorKind::Other`] is a disconnect (that is how
    /// a serial port's drain reports a vanished peer).
    pub fn send_line(&mut self, line: &str) -> Result<()> {
        if !line.is_ascii() || line.contains(['\n', '\r']) {
            return Err(tactile_core::Error::param(
                "line",
                format!("{line:?}"),
                "a protocol line must be ASCII without line breaks",
            )
            .into());
        }
        let mut bytes = Vec::with_capacity(line.len() + 1);
        bytes.extend_from_slice(line.as_bytes());
        bytes.push(b'\n');
        let what = format!("the device to accept {line:?}");
        self.stream
            .write_all(&bytes)
            .map_err(|e| self.io_error(e, &what))?;
        self.stream.flush().map_err(|e| match e.kind() {
            // serialport's flush is `tcdrain`, which reports every failure (EIO once the
            // other end is gone: unplugged USB, closed pty) as a bare "flush failed".
            ErrorKind::Other => HwError::Disconnected {
                port: self.port.clone(),
                after_samples: 0,
                partial: vec![],
            },
            _ => self.io_error(e, &what),
        })
    }

    /// Receive the next line (without its ending), waiting at most the timeout.
    /// `expected` describes what is awaited, for the error message.
    ///
    /// # Errors
    /// [`HwError::Timeout`], [`HwError::Disconnected`] (end of stream), [`HwError::Protocol`]
    /// for an over-long or non-ASCII line, [`HwError::Transport`].
    pub fn recv_line(&mut self, expected: &str) -> Result<String> {
        let deadline = Instant::now() + self.config.timeout;
        let mut chunk = [0u8; 256];
        loop {
            if let Some(end) = self.buf.iter().position(|&b| b == b'\n') {
                let mut raw: Vec<u8> = self.buf.drain(..=end).collect();
                raw.pop();
                if raw.last() == Some(&b'\r') {
                    raw.pop();
                }
                self.line_no += 1;
                self.last_line = String::from_utf8_lossy(&raw).into_owned();
                if !raw.is_ascii() {
                    return Err(self.protocol_error(format!("an ASCII line ({expected})")));
                }
                if raw.len() > self.config.max_line_len {
                    return Err(self.protocol_error(format!(
                        "a line of at most {} bytes ({expected})",
                        self.config.max_line_len
                    )));
                }
                return Ok(self.last_line.clone());
            }
            if self.buf.len() > self.config.max_line_len + 2 {
                self.line_no += 1;
                self.last_line = String::from_utf8_lossy(&self.buf).into_owned();
                self.buf.clear();
                return Err(self.protocol_error(format!(
                    "a line of at most {} bytes ({expected})",
                    self.config.max_line_len
                )));
            }
            if Instant::now() >= deadline {
                return Err(self.timeout_error(expected));
            }
            match self.stream.read(&mut chunk) {
                Ok(0) => {
                    return Err(HwError::Disconnected {
                        port: self.port.clone(),
                        after_samples: 0,
                        partial: vec![],
                    });
                }
                Ok(n) => self.buf.extend_from_slice(&chunk[..n]),
                Err(e)
                    if matches!(
                        e.kind(),
                        ErrorKind::TimedOut | ErrorKind::WouldBlock | ErrorKind::Interrupted
                    ) =>
                {
                    if matches!(e.kind(), ErrorKind::WouldBlock) {
                        std::thread::sleep(Duration::from_millis(1));
                    }
                }
                Err(e) => return Err(self.io_error(e, expected)),
            }
        }
    }

    /// Receive the next reply line: skips `#` comment lines and turns `ERR <message>` into
    /// [`HwError::DeviceError`].
    ///
    /// # Errors
    /// As [`LineTransport::recv_line`], plus [`HwError::DeviceError`].
    pub fn recv_reply(&mut self, expected: &str) -> Result<String> {
        loop {
            let line = self.recv_line(expected)?;
            if line.starts_with('#') {
                continue;
            }
            if line == "ERR" || line.starts_with("ERR ") {
                return Err(HwError::DeviceError {
                    port: self.port.clone(),
                    message: line.get(4..).unwrap_or("").trim().to_string(),
                    after_samples: 0,
                    partial: vec![],
                });
            }
            return Ok(line);
        }
    }

    /// Receive a reply whose first word is `keyword` and return the other words.
    ///
    /// # Errors
    /// [`HwError::Protocol`] naming the line when the keyword differs; as
    /// [`LineTransport::recv_reply`].
    pub fn expect(&mut self, keyword: &str, expected: &str) -> Result<Vec<String>> {
        let line = self.recv_reply(expected)?;
        let mut words = line.split_ascii_whitespace();
        if words.next() != Some(keyword) {
            return Err(self.protocol_error(expected));
        }
        Ok(words.map(str::to_string).collect())
    }

    /// Parse argument `index` of a reply as `T`.
    ///
    /// # Errors
    /// [`HwError::Protocol`] naming the last line when the argument is missing or bad.
    pub fn parse_arg<T: std::str::FromStr>(
        &self,
        args: &[String],
        index: usize,
        what: &str,
    ) -> Result<T> {
        args.get(index)
            .and_then(|a| a.parse::<T>().ok())
            .ok_or_else(|| self.protocol_error(format!("argument {} = {what}", index + 1)))
    }

    /// Send `HELLO`, expect `HELLO <device> <version>` and check both.
    ///
    /// # Errors
    /// [`HwError::Handshake`] for another device or version; transport errors.
    pub fn handshake(&mut self, device: &str, version: u32) -> Result<()> {
        self.send_line("HELLO")?;
        let want = format!("HELLO {device} {version}");
        let line = self.recv_reply(&format!("the greeting {want:?}"))?;
        if line.split_ascii_whitespace().collect::<Vec<_>>().join(" ") != want {
            return Err(HwError::Handshake {
                port: self.port.clone(),
                expected: want,
                got: line,
            });
        }
        Ok(())
    }
}

/// Open a serial port for a line protocol: 8N1 at `baud`, the port's read timeout set to
/// 20 ms slices so the line deadline of `config` is honoured.
///
/// # Errors
/// [`HwError::Transport`] when the port cannot be opened or configured.
#[cfg(feature = "serial")]
pub fn open_serial(
    path: &str,
    baud: u32,
    config: LineConfig,
) -> Result<LineTransport<Box<dyn serialport::SerialPort>>> {
    let slice = config.timeout.min(Duration::from_millis(20));
    let port = serialport::new(path, baud)
        .timeout(slice)
        .open()
        .map_err(|e| HwError::Transport {
            port: path.into(),
            reason: e.to_string(),
            after_samples: 0,
            partial: vec![],
        })?;
    Ok(LineTransport::new(port, path, config))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(rx: &[u8], silent: bool) -> LineTransport<ScriptedStream> {
        let stream = if silent {
            ScriptedStream::silent(rx)
        } else {
            ScriptedStream::new(rx)
        };
        LineTransport::new(
            stream,
            "mock",
            LineConfig {
                timeout: Duration::from_millis(30),
                max_line_len: 24,
            },
        )
    }

    #[test]
    fn empty_stream_is_a_disconnect() {
        assert!(matches!(
            t(b"", false).recv_line("x"),
            Err(HwError::Disconnected { .. })
        ));
    }

    #[test]
    fn silent_stream_times_out() {
        let e = t(b"", true).recv_line("a V line").unwrap_err();
        assert!(matches!(e, HwError::Timeout { timeout_ms: 30, .. }), "{e}");
        assert!(e.to_string().contains("a V line"));
    }

    #[test]
    fn partial_line_then_silence_times_out() {
        assert!(matches!(
            t(b"V 12", true).recv_line("x"),
            Err(HwError::Timeout { .. })
        ));
    }

    #[test]
    fn crlf_comments_and_err() {
        let mut tr = t(b"# hi\r\nOK\r\nERR motor stalled\n", false);
        assert_eq!(tr.recv_reply("OK").unwrap(), "OK");
        match tr.recv_reply("OK") {
            Err(HwError::DeviceError { message, .. }) => assert_eq!(message, "motor stalled"),
            other => panic!("{other:?}"),
        }
        assert_eq!(tr.lines_received(), 3);
    }

    #[test]
    fn wrong_keyword_and_bad_argument_name_the_line() {
        let mut tr = t(b"X 1\nV abc\n", false);
        match tr.expect("V", "a V line") {
            Err(HwError::Protocol { line_no, line, .. }) => {
                assert_eq!(line_no, 1);
                assert_eq!(line, "X 1");
            }
            other => panic!("{other:?}"),
        }
        let args = tr.expect("V", "a V line").unwrap();
        match tr.parse_arg::<u16>(&args, 0, "counts") {
            Err(HwError::Protocol {
                line_no: 2, line, ..
            }) => assert_eq!(line, "V abc"),
            other => panic!("{other:?}"),
        }
        assert!(tr.parse_arg::<u16>(&args, 3, "counts").is_err());
    }

    #[test]
    fn overlong_and_non_ascii_lines_are_protocol_errors() {
        assert!(matches!(
            t(b"0123456789abcdefghijklmnopqrstuvwxyz\n", false).recv_line("x"),
            Err(HwError::Protocol { .. })
        ));
        assert!(matches!(
            t("V 1\u{e9}\n".as_bytes(), false).recv_line("x"),
            Err(HwError::Protocol { .. })
        ));
    }

    #[test]
    fn send_rejects_line_breaks_and_writes_newline() {
        let mut tr = t(b"", false);
        assert!(matches!(tr.send_line("A\nB"), Err(HwError::Core(_))));
        tr.send_line("CLOSE 3").unwrap();
        assert_eq!(tr.get_ref().written(), b"CLOSE 3\n");
    }

    #[test]
    fn handshake_checks_name_and_version() {
        let mut ok = t(b"HELLO dev 1\n", false);
        ok.handshake("dev", 1).unwrap();
        let mut bad = t(b"HELLO dev 2\n", false);
        assert!(matches!(
            bad.handshake("dev", 1),
            Err(HwError::Handshake { .. })
        ));
    }

    #[test]
    fn failed_drain_is_a_disconnect_and_failed_write_a_transport_error() {
        struct Broken(ErrorKind, bool);
        impl Read for Broken {
            fn read(&mut self, _: &mut [u8]) -> std::io::Result<usize> {
                Ok(0)
            }
        }
        impl Write for Broken {
            fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
                if self.1 {
                    Err(std::io::Error::new(self.0, "write failed"))
                } else {
                    Ok(b.len())
                }
            }
            fn flush(&mut self) -> std::io::Result<()> {
                Err(std::io::Error::new(self.0, "flush failed"))
            }
        }
        let mut t = LineTransport::new(Broken(ErrorKind::Other, false), "b", LineConfig::default());
        assert!(matches!(
            t.send_line("READ"),
            Err(HwError::Disconnected { .. })
        ));
        let mut t = LineTransport::new(
            Broken(ErrorKind::PermissionDenied, true),
            "b",
            LineConfig::default(),
        );
        match t.send_line("READ") {
            Err(HwError::Transport { port, reason, .. }) => {
                assert_eq!(port, "b");
                assert!(reason.contains("write failed"));
            }
            other => panic!("{other:?}"),
        }
    }
}
