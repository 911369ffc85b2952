//! Bit timing from a bitrate and the device's clock and limits: the Linux
//! CAN layer's `can_calc_bittiming`, in integers as it is.

use super::control::{BtConst, DeviceBittiming};
use super::error::GsUsbError;
use crate::bitrate::Bitrate;

/// The sample point aimed at, ‰: 87.5 %, CiA's recommendation, for every
/// bitrate. (The kernel takes 75 % above 800 kbit/s and 80 % above
/// 500 kbit/s by default, for long buses; a bench bus of a metre or two has
/// no such need, and most CAN tools, candleLight's included, use 87.5 %.)
pub const SAMPLE_POINT_PERMILLE: u32 = 875;

/// The largest bitrate error accepted, in tenths of a percent: 0.5 %. The
/// kernel's `CAN_CALC_MAX_ERROR` is 50 (5 %, with a warning above 0); CAN
/// nodes resynchronise on edges and tolerate clock errors well under 1 %,
/// so a timing 5 % off would pass the kernel and still fail on the bus.
const MAX_ERROR_PERMILLE: u32 = 5;

/// `CAN_SYNC_SEG`: one time quantum, always.
const SYNC_SEG: u32 = 1;

/// A bit timing the device can make, and what it gives.
///
/// ```
/// use bowden_rig::gsusb::{BitTiming, BtConst};
/// use bowden_rig::Bitrate;
/// // candleLight at 48 MHz, 1 Mbit/s: 16 quanta of 62.5 ns, sampled at 87.5 %.
/// let t = BitTiming::calculate(Bitrate::Mbps1, &BtConst::CANDLELIGHT, 875).unwrap();
/// assert_eq!((t.timing.brp, t.timing.prop_seg, t.timing.phase_seg1, t.timing.phase_seg2, t.timing.sjw), (3, 6, 7, 2, 1));
/// assert_eq!((t.bitrate_bps, t.sample_point_permille), (1_000_000, 875));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BitTiming {
    /// What goes to the device (`gs_device_bittiming`).
    pub timing: DeviceBittiming,
    /// The bitrate it makes, bit/s.
    pub bitrate_bps: u32,
    /// Where it samples, ‰ of the bit.
    pub sample_point_permille: u32,
    /// The time quantum, ns.
    pub tq_ns: u32,
}

impl BitTiming {
    /// The timing for `bitrate` on a device of `btc`, sampling as near
    /// `sample_point_permille` as it can without passing it, by the kernel's
    /// search: every total of segments from the longest down, the
    /// prescaler for it, the smallest bitrate error first and then the
    /// smallest sample-point error. An error of more than 0.5 %, or limits
    /// that leave nothing, is a [`GsUsbError`].
    pub fn calculate(
        bitrate: Bitrate,
        btc: &BtConst,
        sample_point_permille: u32,
    ) -> Result<Self, GsUsbError> {
        let target = bitrate.bits_per_sec();
        let cannot = GsUsbError::BitrateUnreachable {
            bitrate,
            fclk_hz: btc.fclk_can,
        };
        let limits_ok = btc.fclk_can > 0
            && btc.brp_inc > 0
            && btc.brp_min <= btc.brp_max
            && btc.tseg1_min <= btc.tseg1_max
            && btc.tseg2_min <= btc.tseg2_max
            && btc.tseg1_max <= 1024
            && btc.tseg2_max <= 1024;
        if !limits_ok {
            return Err(GsUsbError::BadLimits);
        }
        let sp_nominal = sample_point_permille.min(1000);
        let mut best_bitrate_error = u32::MAX;
        let mut best_sp_error = u32::MAX;
        let mut best: Option<(u32, u32)> = None;
        // tseg even = round down, odd = round up (the kernel's comment).
        let top = (btc.tseg1_max + btc.tseg2_max) * 2 + 1;
        let bottom = (btc.tseg1_min + btc.tseg2_min) * 2;
        for tseg in (bottom..=top).rev() {
            let tsegall = SYNC_SEG + tseg / 2;
            let Some(per_bit) = tsegall.checked_mul(target) else {
                continue;
            };
            let brp = btc.fclk_can / per_bit + tseg % 2;
            let brp = (brp / btc.brp_inc) * btc.brp_inc;
            if brp < btc.brp_min || brp > btc.brp_max || brp == 0 {
                continue;
            }
            let Some(made) = brp.checked_mul(tsegall).map(|d| btc.fclk_can / d) else {
                continue;
            };
            let bitrate_error = target.abs_diff(made);
            if bitrate_error > best_bitrate_error {
                continue;
            }
            if bitrate_error < best_bitrate_error {
                best_sp_error = u32::MAX;
            }
            let Some((_, _, sp)) = sample_point(btc, sp_nominal, tseg / 2) else {
                continue;
            };
            let sp_error = sp_nominal.abs_diff(sp);
            // `>=`: of equal sample points the first found, the smaller
            // prescaler (the kernel since 5.19, "prefer small bit rate
            // pre-scalers over larger ones").
            if sp_error >= best_sp_error {
                continue;
            }
            best_sp_error = sp_error;
            best_bitrate_error = bitrate_error;
            best = Some((tseg / 2, brp));
            if bitrate_error == 0 && sp_error == 0 {
                break;
            }
        }
        let Some((tseg, brp)) = best else {
            return Err(cannot);
        };
        let error_permille = (u64::from(best_bitrate_error) * 1000 / u64::from(target)) as u32;
        if error_permille > MAX_ERROR_PERMILLE {
            return Err(cannot);
        }
        let Some((tseg1, tseg2, sp)) = sample_point(btc, sp_nominal, tseg) else {
            return Err(cannot);
        };
        // Within the registers' limits, which the search does not recheck.
        let fits = (btc.tseg1_min..=btc.tseg1_max).contains(&tseg1)
            && (btc.tseg2_min..=btc.tseg2_max).contains(&tseg2);
        if !fits {
            return Err(cannot);
        }
        let prop_seg = tseg1 / 2;
        let timing = DeviceBittiming {
            prop_seg,
            phase_seg1: tseg1 - prop_seg,
            phase_seg2: tseg2,
            // The kernel's default when the user gives none (since 6.3,
            // `can_sjw_set_default`): phase_seg2 / 2, at least 1 and at
            // most phase_seg1; here also at most the device's sjw_max,
            // which the kernel would refuse instead.
            sjw: 1u32
                .max((tseg1 - prop_seg).min(tseg2 / 2))
                .min(btc.sjw_max.max(1)),
            brp,
        };
        let tq_ns = (u64::from(brp) * 1_000_000_000 / u64::from(btc.fclk_can)) as u32;
        Ok(Self {
            timing,
            bitrate_bps: btc.fclk_can / (brp * (SYNC_SEG + tseg1 + tseg2)),
            sample_point_permille: sp,
            tq_ns,
        })
    }
}

/// The kernel's `can_update_sample_point`: of the two tseg2 nearest the
/// nominal sample point, the best one not after it, as (tseg1, tseg2,
/// sample point ‰); `None` when both pass it.
fn sample_point(btc: &BtConst, nominal: u32, tseg: u32) -> Option<(u32, u32, u32)> {
    let mut best: Option<(u32, u32, u32)> = None;
    let mut best_error = u32::MAX;
    let all = tseg + SYNC_SEG;
    for i in 0..=1u32 {
        let tseg2 = (all - (nominal * all) / 1000).saturating_sub(i);
        let mut tseg2 = tseg2.clamp(btc.tseg2_min, btc.tseg2_max);
        let mut tseg1 = tseg.saturating_sub(tseg2);
        if tseg1 > btc.tseg1_max {
            tseg1 = btc.tseg1_max;
            tseg2 = tseg - tseg1;
        }
        let sp = 1000 * (all - tseg2) / all;
        let error = nominal.abs_diff(sp);
        if sp <= nominal && error < best_error {
            best = Some((tseg1, tseg2, sp));
            best_error = error;
        }
    }
    best
}
