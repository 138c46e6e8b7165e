//! An in-memory duplex byte stream, so a device emulator can run in a thread against a
//! client without a pseudo-terminal (portable, and usable in unit tests).

use std::collections::VecDeque;
use std::io::{ErrorKind, Read, Write};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

#[derive(Debug, Default)]
struct Queue {
    bytes: VecDeque<u8>,
    writer_gone: bool,
    reader_gone: bool,
}

#[derive(Debug, Default)]
struct Channel {
    queue: Mutex<Queue>,
    ready: Condvar,
}

/// One end of a [`duplex`] pair.
///
/// Reads wait at most 20 ms for data and then fail with [`ErrorKind::TimedOut`] (as a
/// serial port with a read timeout does); once the other end is dropped and the data is
/// read, a read returns 0 (end of stream) and a write fails with
/// [`ErrorKind::BrokenPipe`].
#[derive(Debug)]
pub struct PipeEnd {
    rx: Arc<Channel>,
    tx: Arc<Channel>,
}

/// Two connected ends: what one writes, the other reads.
///
/// ```
/// use std::io::{Read, Write};
/// let (mut a, mut b) = tactile_hw::fault::duplex();
/// a.write_all(b"HELLO\n")?;
/// let mut buf = [0u8; 6];
/// b.read_exact(&mut buf)?;
/// assert_eq!(&buf, b"HELLO\n");
/// drop(a);
/// assert_eq!(b.read(&mut buf)?, 0);
/// assert!(b.write_all(b"x").is_err());
/// # Ok::<(), std::io::Error>(())
/// ```
pub fn duplex() -> (PipeEnd, PipeEnd) {
    let ab = Arc::new(Channel::default());
    let ba = Arc::new(Channel::default());
    (
        PipeEnd {
            rx: ba.clone(),
            tx: ab.clone(),
        },
        PipeEnd { rx: ab, tx: ba },
    )
}

fn lock(c: &Channel) -> std::sync::MutexGuard<'_, Queue> {
    c.queue.lock().unwrap_or_else(|p| p.into_inner())
}

impl Read for PipeEnd {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if buf.is_empty() {
            return Ok(0);
        }
        let mut q = lock(&self.rx);
        if q.bytes.is_empty() && !q.writer_gone {
            q = self
                .rx
                .ready
                .wait_timeout(q, Duration::from_millis(20))
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
        if q.bytes.is_empty() {
            return if q.writer_gone {
                Ok(0)
            } else {
                Err(ErrorKind::TimedOut.into())
            };
        }
        let n = buf.len().min(q.bytes.len());
        for (slot, b) in buf.iter_mut().zip(q.bytes.drain(..n)) {
            *slot = b;
        }
        Ok(n)
    }
}

impl Write for PipeEnd {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let mut q = lock(&self.tx);
        if q.reader_gone {
            return Err(ErrorKind::BrokenPipe.into());
        }
        q.bytes.extend(buf);
        self.tx.ready.notify_all();
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        if lock(&self.tx).reader_gone {
            return Err(ErrorKind::BrokenPipe.into());
        }
        Ok(())
    }
}

impl Drop for PipeEnd {
    fn drop(&mut self) {
        lock(&self.tx).writer_gone = true;
        self.tx.ready.notify_all();
        lock(&self.rx).reader_gone = true;
        self.rx.ready.notify_all();
    }
}
