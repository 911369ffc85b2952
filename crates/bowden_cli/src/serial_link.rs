//! The serial port `bowden drive` talks through: a real USB-CAN adapter or
//! the virtual rig's pty.
//!
//! | adapter | line | why |
//! |---|---|---|
//! | slcan | 115 200 baud, 8N1 | CANable is USB CDC-ACM: the firmware ignores the line coding, any rate works |
//! | usbcana | 2 000 000 baud, 8N2 | the CH340's UART runs at 2 Mbaud; `canusb.c`, the Linux tool for this adapter, opens it with two stop bits |
//!
//! Two stop bits for USB-CAN-A, although python-can's `seeedstudio`
//! interface opens it 8N1 and is reported to work: a UART receiver checks
//! only the first stop bit, so 8N2 from the host is accepted by an adapter
//! expecting either, while 8N1 would not suit one that insisted on two. The
//! cost is one bit in eleven. `--stop-bits 1` is there in case an adapter
//! disagrees (no real one has been tried). The page's Web Serial worker
//! opens it the same way (`stopBits: 2`).

use std::io::{self, Read, Write};
use std::time::Duration;

use bowden_rig::AdapterKind;
use serialport::{ClearBuffer, DataBits, FlowControl, Parity, SerialPort, StopBits};

/// The baud rate for each protocol.
pub fn baud_rate(adapter: AdapterKind) -> u32 {
    match adapter {
        AdapterKind::Slcan => 115_200,
        AdapterKind::UsbCanA => 2_000_000,
    }
}

/// The stop bits used unless `--stop-bits` says otherwise.
pub fn default_stop_bits(adapter: AdapterKind) -> u8 {
    match adapter {
        AdapterKind::Slcan => 1,
        AdapterKind::UsbCanA => 2,
    }
}

/// An open serial port. See the [module docs](self).
pub struct SerialLink {
    port: Box<dyn SerialPort>,
    buf: Vec<u8>,
}

impl SerialLink {
    /// Opens `path` for `adapter`, dropping anything left in its buffers
    /// from an earlier client.
    pub fn open(path: &str, adapter: AdapterKind, stop_bits: u8) -> Result<Self, String> {
        let stop_bits = match stop_bits {
            1 => StopBits::One,
            2 => StopBits::Two,
            n => {
                return Err(format!(
                    "--stop-bits {n}: a serial line has 1 or 2 stop bits"
                ))
            }
        };
        let port = serialport::new(path, baud_rate(adapter))
            .data_bits(DataBits::Eight)
            .parity(Parity::None)
            .stop_bits(stop_bits)
            .flow_control(FlowControl::None)
            // Writes wait at most this long for room; reads never wait.
            .timeout(Duration::from_millis(100))
            .open()
            .map_err(|e| format!("--port {path}: {e}"))?;
        port.clear(ClearBuffer::All)
            .map_err(|e| format!("--port {path}: cannot clear its buffers: {e}"))?;
        Ok(Self {
            port,
            buf: vec![0; 4096],
        })
    }

    /// Whatever has arrived, without waiting; empty when nothing has.
    pub fn read_available(&mut self) -> io::Result<&[u8]> {
        let waiting = self.port.bytes_to_read()?;
        if waiting == 0 {
            return Ok(&[]);
        }
        let n = usize::try_from(waiting).map_or(self.buf.len(), |w| w.min(self.buf.len()));
        let Some(buf) = self.buf.get_mut(..n) else {
            return Ok(&[]);
        };
        let read = self.port.read(buf)?;
        Ok(self.buf.get(..read).unwrap_or_default())
    }

    /// Writes all of `bytes`.
    pub fn write_all(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.port.write_all(bytes)
    }

    /// Waits until what was written has left the computer.
    pub fn drain(&mut self) -> io::Result<()> {
        self.port.flush()
    }
}
