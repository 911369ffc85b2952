//! Bit timing from a device's BT_CONST, as the kernel's can_calc_bittiming
//! computes it, checked against known settings of a 48 MHz candleLight and
//! against the limits of every bitrate.

use bowden_rig::gsusb::{BitTiming, BtConst, GsUsbError, SAMPLE_POINT_PERMILLE};
use bowden_rig::Bitrate;

/// (brp, prop_seg, phase_seg1, phase_seg2, sjw) of a timing.
fn regs(t: &BitTiming) -> (u32, u32, u32, u32, u32) {
    let d = t.timing;
    (d.brp, d.prop_seg, d.phase_seg1, d.phase_seg2, d.sjw)
}

#[test]
fn candlelight_at_48_mhz_gets_the_kernels_known_settings() {
    let c = BtConst::CANDLELIGHT;
    // `ip link set can0 type can bitrate 1000000` on a candleLight reports
    // "sample-point 0.750 tq 62 prop-seg 5 phase-seg1 6 phase-seg2 4 ...
    // brp 3": the kernel's default 75 % above 800 kbit/s. Its SJW is 2 since
    // 6.3 (`can_sjw_set_default`: phase-seg2 / 2; before, 1).
    let t = BitTiming::calculate(Bitrate::Mbps1, &c, 750).unwrap();
    assert_eq!(regs(&t), (3, 5, 6, 4, 2));
    assert_eq!((t.tq_ns, t.sample_point_permille), (62, 750));
    // At 500 kbit/s the kernel's default is 87.5 %: "sample-point 0.875
    // tq 125 prop-seg 6 phase-seg1 7 phase-seg2 2 sjw 1 brp 6" (phase-seg2
    // / 2 is 1 there either way).
    let t = BitTiming::calculate(Bitrate::Kbps500, &c, 875).unwrap();
    assert_eq!(regs(&t), (6, 6, 7, 2, 1));
    assert_eq!(t.tq_ns, 125);
    // Ours, 87.5 % at 1 Mbit/s: 16 quanta of 62.5 ns, 14 before the sample.
    let t = BitTiming::calculate(Bitrate::Mbps1, &c, SAMPLE_POINT_PERMILLE).unwrap();
    assert_eq!(regs(&t), (3, 6, 7, 2, 1));
    assert_eq!((t.bitrate_bps, t.sample_point_permille), (1_000_000, 875));
}

#[test]
fn every_bitrate_is_exact_on_a_candlelight_and_within_its_limits() {
    let c = BtConst::CANDLELIGHT;
    for bitrate in Bitrate::ALL {
        let t = BitTiming::calculate(bitrate, &c, SAMPLE_POINT_PERMILLE).unwrap();
        let d = t.timing;
        let tseg1 = d.prop_seg + d.phase_seg1;
        assert!((c.tseg1_min..=c.tseg1_max).contains(&tseg1), "{bitrate}");
        assert!(
            (c.tseg2_min..=c.tseg2_max).contains(&d.phase_seg2),
            "{bitrate}"
        );
        assert!((c.brp_min..=c.brp_max).contains(&d.brp), "{bitrate}");
        assert!(d.sjw >= 1 && d.sjw <= c.sjw_max && d.sjw <= d.phase_seg2);
        // The bitrate it makes, recomputed from the registers.
        let made = c.fclk_can / (d.brp * (1 + tseg1 + d.phase_seg2));
        assert_eq!(made, bitrate.bits_per_sec(), "{bitrate}");
        assert_eq!(t.bitrate_bps, made);
        // Never after the sample point asked for, and near it.
        assert!(
            t.sample_point_permille <= SAMPLE_POINT_PERMILLE,
            "{bitrate}"
        );
        assert!(
            t.sample_point_permille >= 850,
            "{bitrate}: {}",
            t.sample_point_permille
        );
    }
}

#[test]
fn other_clocks_are_searched_within_their_limits() {
    // An 80 MHz FDCAN-style clock with wide segments (candleLight FD boards).
    let wide = BtConst {
        fclk_can: 80_000_000,
        tseg1_min: 1,
        tseg1_max: 256,
        tseg2_min: 1,
        tseg2_max: 128,
        sjw_max: 128,
        brp_min: 1,
        brp_max: 512,
        brp_inc: 1,
        ..BtConst::CANDLELIGHT
    };
    let t = BitTiming::calculate(Bitrate::Mbps1, &wide, 875).unwrap();
    assert_eq!(t.bitrate_bps, 1_000_000);
    assert_eq!(t.sample_point_permille, 875);
    // A prescaler that only steps by 2: the chosen brp is even.
    let even = BtConst {
        brp_inc: 2,
        brp_min: 2,
        ..BtConst::CANDLELIGHT
    };
    let t = BitTiming::calculate(Bitrate::Kbps250, &even, 875).unwrap();
    assert_eq!(t.timing.brp % 2, 0);
    assert_eq!(t.bitrate_bps, 250_000);
}

#[test]
fn a_clock_too_slow_or_off_by_more_than_half_a_percent_is_an_error() {
    let slow = BtConst {
        fclk_can: 4_000_000,
        ..BtConst::CANDLELIGHT
    };
    // 4 MHz still makes 1 Mbit/s, with 4 quanta of 250 ns and brp 1; 1 MHz
    // cannot, whatever the segments.
    let t = BitTiming::calculate(Bitrate::Mbps1, &slow, 875).unwrap();
    assert_eq!(
        (t.timing.brp, t.bitrate_bps, t.sample_point_permille),
        (1, 1_000_000, 750)
    );
    let too_slow = BtConst {
        fclk_can: 1_000_000,
        ..BtConst::CANDLELIGHT
    };
    assert_eq!(
        BitTiming::calculate(Bitrate::Mbps1, &too_slow, 875),
        Err(GsUsbError::BitrateUnreachable {
            bitrate: Bitrate::Mbps1,
            fclk_hz: 1_000_000
        })
    );
    // 7.3 MHz makes no bitrate near 1 Mbit/s within 0.5 % (7 quanta: 1.043).
    let odd = BtConst {
        fclk_can: 7_300_000,
        ..BtConst::CANDLELIGHT
    };
    assert!(matches!(
        BitTiming::calculate(Bitrate::Mbps1, &odd, 875),
        Err(GsUsbError::BitrateUnreachable { .. })
    ));
    let empty = BtConst {
        tseg1_min: 9,
        tseg1_max: 8,
        ..BtConst::CANDLELIGHT
    };
    assert_eq!(
        BitTiming::calculate(Bitrate::Mbps1, &empty, 875),
        Err(GsUsbError::BadLimits)
    );
}
