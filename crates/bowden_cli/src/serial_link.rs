//! The serial port `bowden drive` talks through: a real USB-CAN adapter or
//! the virtual rig's pty, opened with its adapter's line settings from
//! `bowden_rig::ADAPTERS` (the page's worker opens Web Serial with the same
//! ones).

use std::io::{self, Read, Write};
use std::time::Duration;

use bowden_rig::adapters::{self, SerialSettings};
use serialport::{ClearBuffer, DataBits, FlowControl, Parity, SerialPort, StopBits};

/// An open serial port. See the [module docs](self).
pub struct SerialLink {
    port: Box<dyn SerialPort>,
    buf: Vec<u8>,
}

impl SerialLink {
    /// Opens `path` with the line `serial`, dropping anything left in its
    /// buffers from an earlier client.
    pub fn open(path: &str, serial: &SerialSettings) -> Result<Self, String> {
        let stop_bits = match serial.stop_bits {
            1 => StopBits::One,
            2 => StopBits::Two,
            n => {
                return Err(format!(
                    "--stop-bits {n}: a serial line has 1 or 2 stop bits"
                ))
            }
        };
        let data_bits = match serial.data_bits {
            7 => DataBits::Seven,
            _ => DataBits::Eight,
        };
        let parity = match serial.parity {
            adapters::Parity::None => Parity::None,
            adapters::Parity::Even => Parity::Even,
            adapters::Parity::Odd => Parity::Odd,
        };
        let flow_control = match serial.flow_control {
            adapters::FlowControl::None => FlowControl::None,
            adapters::FlowControl::Hardware => FlowControl::Hardware,
        };
        let port = serialport::new(path, serial.baud_rate)
            .data_bits(data_bits)
            .parity(parity)
            .stop_bits(stop_bits)
            .flow_control(flow_control)
            // Writes wait at most this long for room; reads never wait.
            .timeout(Duration::from_millis(100))
            .open()
            .map_err(|e| format!("--port {path}: {e}"))?;
        port.clear(ClearBuffer::All)
            .map_err(|e| format!("--port {path}: cannot clear its buffers: {e}"))?;
        Ok(Self {
            port,
            buf: vec![0; serial.buffer_size.max(1) as usize],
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
