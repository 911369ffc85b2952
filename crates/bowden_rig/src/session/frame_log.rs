//! The last frames on the bus, both ways: what the raw CAN console shows.

use alloc::collections::VecDeque;

use crate::frame::CanFrame;

/// How many frames the log keeps.
pub const FRAME_LOG_LEN: usize = 200;

/// Which way a frame went.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// From the host to the bus.
    Sent,
    /// From the bus to the host.
    Received,
}

/// One logged frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoggedFrame {
    /// Its number, from 0, counting every frame ever logged.
    pub seq: u64,
    /// When it was sent or received, s (the session's clock).
    pub t_secs: f64,
    /// Which way it went.
    pub dir: Direction,
    /// The frame.
    pub frame: CanFrame,
}

/// The last [`FRAME_LOG_LEN`] frames.
#[derive(Clone, Debug, Default)]
pub struct FrameLog {
    frames: VecDeque<LoggedFrame>,
    next: u64,
}

impl FrameLog {
    /// Logs `frame`, dropping the oldest beyond [`FRAME_LOG_LEN`].
    pub fn push(&mut self, t_secs: f64, dir: Direction, frame: CanFrame) {
        if self.frames.len() == FRAME_LOG_LEN {
            self.frames.pop_front();
        }
        self.frames.push_back(LoggedFrame {
            seq: self.next,
            t_secs,
            dir,
            frame,
        });
        self.next += 1;
    }

    /// The frames after number `after` (all kept with `None`), oldest first.
    pub fn since(&self, after: Option<u64>) -> impl Iterator<Item = &LoggedFrame> {
        self.frames
            .iter()
            .filter(move |f| after.is_none_or(|a| f.seq > a))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::StandardId;

    #[test]
    fn the_log_keeps_the_last_200_frames_and_numbers_every_one() {
        let mut log = FrameLog::default();
        for i in 0..250u16 {
            let f = CanFrame::from_array(StandardId::new(0x141).unwrap(), [(i % 256) as u8]);
            log.push(f64::from(i), Direction::Sent, f);
        }
        let all: alloc::vec::Vec<_> = log.since(None).collect();
        assert_eq!(all.len(), FRAME_LOG_LEN);
        assert_eq!(all[0].seq, 50);
        assert_eq!(all.last().unwrap().seq, 249);
        assert_eq!(log.since(Some(247)).count(), 2);
        assert_eq!(log.since(Some(249)).count(), 0);
    }
}
