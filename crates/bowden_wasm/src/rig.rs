//! Handles over `bowden_rig` for the hardware worker: the rig loop, the
//! virtual rig at the other end of the wire, and recordings read back from
//! CSV. Conversions only; the loop's logic and its safety live in the crate.

use bowden_core::math::{deg_to_rad, rad_to_deg};
use bowden_core::{link, Metrics, Scenario};
use bowden_rig::lk::ErrorFlags;
use bowden_rig::{
    RigConfig, RigOptions, RigSession, SessionState, VirtualRigConfig, ADAPTERS, RIG_PARAMS,
};
use js_sys::Float64Array;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use crate::to_js;

/// The rig table (`bowden_rig::RIG_PARAMS`), as an array of plain objects
/// `{key, label, unit, group, kind: {type, …}, doc, matters_when}`: the page
/// builds its rig controls from it.
#[wasm_bindgen(js_name = rigParams)]
pub fn rig_params() -> Result<JsValue, JsError> {
    to_js(RIG_PARAMS)
}

/// The adapters (`bowden_rig::ADAPTERS`): `{name, label, protocol, link,
/// serial, usb_ids, setup_help}`, where `link` is `serial` or `usb`,
/// `serial` is Web Serial's `SerialOptions` for `port.open()` (null for a
/// USB adapter), `usb_ids` the chooser's filters and `setup_help` the
/// adapter's setup notes, a paragraph each.
#[wasm_bindgen(js_name = rigAdapters)]
pub fn rig_adapters() -> Result<JsValue, JsError> {
    to_js(ADAPTERS)
}

/// The adapter and the motor id, read by the rig table as every setting is.
fn device(adapter_name: &str, motor_id_raw: u8) -> Result<RigOptions, JsError> {
    let mut o = RigOptions::default();
    for (key, text) in [
        ("adapter", adapter_name.to_string()),
        ("motor_id", motor_id_raw.to_string()),
    ] {
        o.set(key, &text)
            .map_err(|e| JsError::new(&e.to_string()))?;
    }
    Ok(o)
}

fn scenario(link: &str) -> Result<Scenario, JsError> {
    link::decode(link).map_err(|e| JsError::new(&e.to_string()))
}

fn column_from(col: Option<&[f64]>, name: &str, from: usize) -> Result<Float64Array, JsError> {
    let col = col.ok_or_else(|| {
        JsError::new(&format!(
            "unknown column `{name}`; allowed: {}",
            bowden_rig::Recording::COLUMNS.join(", ")
        ))
    })?;
    Ok(Float64Array::from(col.get(from..).unwrap_or(&[])))
}

/// The page's settings, a plain object of the rig table's keys with text,
/// number or boolean values, read by `RigOptions::set` as `bowden drive`'s
/// flags are; a missing key (or `null`) keeps the table's default.
fn options(value: &JsValue) -> Result<RigOptions, JsError> {
    let mut options = RigOptions::default();
    if value.is_undefined() || value.is_null() {
        return Ok(options);
    }
    let object: &js_sys::Object = value
        .dyn_ref()
        .ok_or_else(|| JsError::new("rig options: expected an object of the rig table's keys"))?;
    for entry in js_sys::Object::entries(object).iter() {
        let pair: js_sys::Array = entry.unchecked_into();
        let key = pair.get(0).as_string().unwrap_or_default();
        let value = pair.get(1);
        let text = if let Some(text) = value.as_string() {
            text
        } else if let Some(n) = value.as_f64() {
            format!("{n}")
        } else if let Some(on) = value.as_bool() {
            on.to_string()
        } else if value.is_undefined() || value.is_null() {
            continue;
        } else {
            return Err(JsError::new(&format!(
                "rig options: `{key}` is not text, a number or a boolean"
            )));
        };
        options
            .set(&key, &text)
            .map_err(|e| JsError::new(&e.to_string()))?;
    }
    Ok(options)
}

fn session(scenario: &Scenario, options: &RigOptions) -> Result<RigSession, JsError> {
    let config = options
        .apply(RigConfig::default())
        .map_err(|e| JsError::new(&e.to_string()))?;
    RigSession::new(scenario, config).map_err(|e| JsError::new(&e.to_string()))
}

/// The 200 Hz rig loop (`bowden_rig::RigSession`): the worker feeds it the
/// port's bytes and the time, ticks it every period and writes what it
/// returns. Its controller and observer are the simulator's, built from the
/// same link.
#[wasm_bindgen]
pub struct Rig {
    session: RigSession,
    scenario: Scenario,
}

#[wasm_bindgen]
impl Rig {
    /// A session for the scenario of `link`, through `adapter` (`slcan` or
    /// `usbcana`), to LK motor `motor_id` (1–32).
    #[wasm_bindgen(constructor)]
    pub fn new(link: &str, adapter_name: &str, motor_id_raw: u8) -> Result<Rig, JsError> {
        let scenario = scenario(link)?;
        let session = session(&scenario, &device(adapter_name, motor_id_raw)?)?;
        Ok(Rig { session, scenario })
    }

    /// A session with the page's settings: an object of the rig table's
    /// keys (`rigParams()`), e.g. `{adapter: 'usbcana', torque_limit_nm:
    /// '0.5'}`. A value outside its range is an error that names the key,
    /// the value and the range.
    #[wasm_bindgen(js_name = withOptions)]
    pub fn with_options(link: &str, settings: JsValue) -> Result<Rig, JsError> {
        let scenario = scenario(link)?;
        let session = session(&scenario, &options(&settings)?)?;
        Ok(Rig { session, scenario })
    }

    /// Opens the adapter (its bytes are queued for `takeOutput`).
    pub fn connect(&mut self, now_secs: f64) -> Result<(), JsError> {
        self.session
            .connect(now_secs)
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Turns the motor on and starts reading its state.
    pub fn arm(&mut self, now_secs: f64) -> Result<(), JsError> {
        self.session
            .arm(now_secs)
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Starts the scenario's experiment (step or sine).
    pub fn start(&mut self, now_secs: f64) -> Result<(), JsError> {
        self.session
            .start(now_secs)
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Jogs instead: the reference is a live target, which starts at the
    /// measured angle (`RigSession::start_jog`).
    #[wasm_bindgen(js_name = startJog)]
    pub fn start_jog(&mut self, now_secs: f64) -> Result<(), JsError> {
        self.session
            .start_jog(now_secs)
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Sets the jog's target, degrees relative to the angle at arming,
    /// brought inside the angle limits; returns the target set, degrees.
    #[wasm_bindgen(js_name = setJogTargetDeg)]
    pub fn set_jog_target_deg(&mut self, target_deg: f64) -> Result<f64, JsError> {
        self.session
            .set_jog_target(deg_to_rad(target_deg))
            .map(rad_to_deg)
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Moves the jog's target by `steps` of the rig table's jog step;
    /// returns the target set, degrees.
    #[wasm_bindgen(js_name = stepJogTarget)]
    pub fn step_jog_target(&mut self, steps: f64) -> Result<f64, JsError> {
        self.session
            .step_jog_target(steps)
            .map(rad_to_deg)
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Stops: motor off, then idle.
    pub fn stop(&mut self, now_secs: f64) {
        self.session.stop(now_secs);
    }

    /// The port is gone: motor off is queued at once and the session is idle.
    pub fn disconnect(&mut self, now_secs: f64) {
        self.session.disconnect(now_secs);
    }

    /// Bytes the port read, with the time they arrived.
    pub fn receive(&mut self, bytes: &[u8], now_secs: f64) {
        self.session.receive(bytes, now_secs);
    }

    /// One control period.
    pub fn tick(&mut self, now_secs: f64) {
        self.session.tick(now_secs);
    }

    /// The control period h of the scenario, s: what the worker paces.
    #[wasm_bindgen(js_name = periodSecs)]
    pub fn period_secs(&self) -> f64 {
        self.scenario.h_secs()
    }

    /// When the watchdog stops the session if no valid reply comes first,
    /// in the caller's time; `undefined` when nothing is awaited.
    #[wasm_bindgen(js_name = watchdogDeadline)]
    pub fn watchdog_deadline(&self) -> Option<f64> {
        self.session.watchdog_deadline()
    }

    /// When the worker must wake between periods: the watchdog's deadline,
    /// or a fresh read's (`angle_read` `fresh`) if that comes first;
    /// `undefined` when neither is pending.
    #[wasm_bindgen(js_name = wakeDeadline)]
    pub fn wake_deadline(&self) -> Option<f64> {
        self.session.wake_deadline()
    }

    /// Whether a period waits for its fresh read's reply: bytes that
    /// arrive now go to `receive` at once, and `takeOutput` then holds the
    /// period's torque command.
    #[wasm_bindgen(js_name = awaitingRead)]
    pub fn awaiting_read(&self) -> bool {
        self.session.awaiting_read()
    }

    /// Between periods (at `wakeDeadline`): stops with motor off if a
    /// request has gone unanswered for the watchdog's time; otherwise a
    /// fresh read unanswered by its deadline has its period commanded on
    /// the latest angle, and counted late.
    pub fn watch(&mut self, now_secs: f64) {
        self.session.watch(now_secs);
    }

    /// The bytes to write to the port now, if any.
    #[wasm_bindgen(js_name = takeOutput)]
    pub fn take_output(&mut self) -> Option<Vec<u8>> {
        self.session.poll_output()
    }

    /// How `takeOutput`'s bytes go out: `undefined` for a byte stream (a
    /// serial port), or the size of each transfer (gs_usb: one 20-byte
    /// host frame per bulk OUT).
    #[wasm_bindgen(js_name = outTransferLen)]
    pub fn out_transfer_len(&self) -> Option<usize> {
        self.session.out_transfer_len()
    }

    /// The gs_usb set-up of this session's bitrate on the device whose
    /// interfaces are `interfaces` (`[{number, class, endpoints: [{number,
    /// direction: "in" | "out", type: "bulk" | …}]}]`, WebUSB's
    /// configuration, alternate 0). Refused, with a message that says why,
    /// for a device that is not gs_usb or lacks its bulk endpoints.
    #[wasm_bindgen(js_name = gsUsbSetup)]
    pub fn gs_usb_setup(&self, interfaces: JsValue) -> Result<GsUsbSetup, JsError> {
        let interfaces = usb_interfaces(&interfaces)?;
        let iface = bowden_rig::gsusb::GsUsbInterface::find(&interfaces)
            .map_err(|e| JsError::new(&e.to_string()))?;
        Ok(GsUsbSetup {
            setup: bowden_rig::gsusb::GsUsbSetup::new(iface, self.session.config().bitrate),
        })
    }

    /// Frames the adapter has taken and not yet echoed (gs_usb; 0 for the
    /// serial protocols): closing waits for 0 before it resets the channel.
    #[wasm_bindgen(js_name = txInFlight)]
    pub fn tx_in_flight(&self) -> u32 {
        self.session.tx_in_flight()
    }

    /// A USB transfer failed: `kind` `stall` (the host cleared the halt) or
    /// `timeout` (after `ms`), on `endpoint`, IN if `inbound`. A fault: the
    /// session sends motor off and stops.
    #[wasm_bindgen(js_name = linkFault)]
    pub fn link_fault(
        &mut self,
        kind: &str,
        endpoint: u8,
        inbound: bool,
        ms: u32,
        now_secs: f64,
    ) -> Result<(), JsError> {
        let fault = match kind {
            "stall" => bowden_rig::LinkFault::Stalled { endpoint, inbound },
            "timeout" => bowden_rig::LinkFault::TimedOut {
                endpoint,
                inbound,
                ms,
            },
            other => {
                return Err(JsError::new(&format!(
                    "unknown link fault `{other}`; allowed: stall, timeout"
                )))
            }
        };
        self.session.link_fault(fault, now_secs);
        Ok(())
    }

    /// `idle`, `connected`, `arming`, `armed`, `running` or `stopping`.
    pub fn state(&self) -> String {
        self.session.state().to_string()
    }

    /// True while the control loop sends torque commands: what the worker's
    /// period statistics cover. A bool, so the loop can ask every period
    /// without making a string.
    #[wasm_bindgen(js_name = isRunning)]
    pub fn is_running(&self) -> bool {
        self.session.state() == SessionState::Running
    }

    /// The frames on the bus after number `after` (every one kept, the last
    /// 200, for a negative `after`), oldest first: `[{seq, t, dir: "tx" |
    /// "rx", frame: "141#A1…" (candump's form), meaning}]`, `meaning` the
    /// LK command or reply in words (`bowden_rig::lk::describe`).
    pub fn frames(&self, after: f64) -> Result<JsValue, JsError> {
        use bowden_rig::session::Direction;
        let after = (after >= 0.0).then_some(after as u64);
        let list: Vec<serde_json::Value> = self
            .session
            .frames_since(after)
            .map(|f| {
                serde_json::json!({
                    "seq": f.seq,
                    "t": f.t_secs,
                    "dir": match f.dir { Direction::Sent => "tx", Direction::Received => "rx" },
                    "frame": f.frame.to_string(),
                    "meaning": bowden_rig::lk::describe(&f.frame),
                })
            })
            .collect();
        to_js(&list)
    }

    /// What the page renders: `{state, actions: {connect, arm, start,
    /// stop}, stop: {kind, reason} | null, counts: {periods, framesSent,
    /// framesReceived, replies, garbageBytes, adapterErrors, ignoredFrames}}`,
    /// `kind` being `finished`, `request`, `disconnect` or `fault`.
    pub fn snapshot(&self) -> Result<JsValue, JsError> {
        let s = self.session.snapshot();
        let a = s.actions;
        let c = s.counts;
        to_js(&serde_json::json!({
            "state": s.state.to_string(),
            "actions": {
                "connect": a.connect, "arm": a.arm, "start": a.start, "stop": a.stop,
                "jog": a.jog, "target": a.target,
            },
            "stop": s.stop.map(|r| serde_json::json!({ "kind": r.kind().name(), "reason": r.to_string() })),
            // Degrees, as the page shows them.
            "jog": s.jog.map(|j| serde_json::json!({
                "targetDeg": rad_to_deg(j.target_rad),
                "refDeg": rad_to_deg(j.ref_rad),
                "minDeg": rad_to_deg(j.min_rad),
                "maxDeg": rad_to_deg(j.max_rad),
                "stepDeg": rad_to_deg(j.step_rad),
            })),
            "lastRunWasJog": self.session.last_run_was_jog(),
            "counts": {
                "periods": c.periods,
                "framesSent": c.frames_sent,
                "framesReceived": c.frames_received,
                "replies": c.replies,
                "garbageBytes": c.garbage_bytes,
                "adapterErrors": c.adapter_errors,
                "ignoredFrames": c.ignored_frames,
                "lateReads": c.late_reads,
            },
        }))
    }

    /// Why the last run ended, if it did.
    #[wasm_bindgen(js_name = stopReason)]
    pub fn stop_reason(&self) -> Option<String> {
        self.session.stop_reason().map(|r| r.to_string())
    }

    /// Whether the last run ended on a fault (a limit, the watchdog, an
    /// error flag) rather than a request, its end or a disconnect.
    #[wasm_bindgen(js_name = stopIsFault)]
    pub fn stop_is_fault(&self) -> bool {
        self.session.stop_reason().is_some_and(|r| r.is_fault())
    }

    /// The number of recorded samples.
    #[wasm_bindgen(getter)]
    pub fn len(&self) -> usize {
        self.session.recording().len()
    }

    /// True when nothing is recorded yet.
    #[wasm_bindgen(js_name = isEmpty)]
    pub fn is_empty(&self) -> bool {
        self.session.recording().is_empty()
    }

    /// Recording column `name` from sample `from` on (for incremental plots).
    pub fn column(&self, name: &str, from: usize) -> Result<Float64Array, JsError> {
        column_from(self.session.recording().column(name), name, from)
    }

    /// The recording as CSV (`bowden_rig::CSV_HEADER`).
    pub fn csv(&self) -> String {
        self.session.recording().to_csv()
    }

    /// The Table-I metrics of the recording, computed as for a simulation;
    /// `null` for a jog, which follows the user's targets, not an
    /// experiment.
    pub fn metrics(&self) -> Result<JsValue, JsError> {
        if self.session.last_run_was_jog() {
            return Ok(JsValue::NULL);
        }
        to_js(&Metrics::of(
            &self.session.recording().to_trajectory(),
            &self.scenario,
        ))
    }

    /// Link counters: `{frames, replies, garbage_bytes, adapter_errors, ignored_frames, late_reads}`.
    pub fn stats(&self) -> Result<JsValue, JsError> {
        let s = self.session.stats();
        let out = js_sys::Object::new();
        for (k, v) in [
            ("frames", s.frames),
            ("replies", s.replies),
            ("garbage_bytes", s.garbage_bytes),
            ("adapter_errors", s.adapter_errors),
            ("ignored_frames", s.ignored_frames),
            ("late_reads", s.late_reads),
        ] {
            js_sys::Reflect::set(&out, &k.into(), &JsValue::from(v as f64))
                .map_err(|_| JsError::new("cannot build the stats object"))?;
        }
        Ok(out.into())
    }
}

fn usb_interfaces(value: &JsValue) -> Result<Vec<bowden_rig::gsusb::UsbInterface>, JsError> {
    use bowden_rig::gsusb::{Direction, Endpoint, EndpointKind, UsbInterface};
    let bad = || {
        JsError::new(
            "USB interfaces: expected [{number, class, endpoints: [{number, direction, type}]}]",
        )
    };
    let field = |o: &JsValue, k: &str| js_sys::Reflect::get(o, &k.into()).map_err(|_| bad());
    let byte = |v: JsValue| {
        v.as_f64()
            .filter(|n| (0.0..=255.0).contains(n))
            .map(|n| n as u8)
    };
    let list: &js_sys::Array = value.dyn_ref().ok_or_else(bad)?;
    let mut out = Vec::new();
    for i in list.iter() {
        let eps: js_sys::Array = field(&i, "endpoints")?.dyn_into().map_err(|_| bad())?;
        let mut endpoints = Vec::new();
        for e in eps.iter() {
            let direction = match field(&e, "direction")?.as_string().as_deref() {
                Some("in") => Direction::In,
                Some("out") => Direction::Out,
                _ => return Err(bad()),
            };
            let kind = match field(&e, "type")?.as_string().as_deref() {
                Some("bulk") => EndpointKind::Bulk,
                Some("interrupt") => EndpointKind::Interrupt,
                Some("isochronous") => EndpointKind::Isochronous,
                _ => return Err(bad()),
            };
            endpoints.push(Endpoint {
                number: byte(field(&e, "number")?).ok_or_else(bad)?,
                direction,
                kind,
            });
        }
        out.push(UsbInterface {
            number: byte(field(&i, "number")?).ok_or_else(bad)?,
            class: byte(field(&i, "class")?).ok_or_else(bad)?,
            endpoints,
        });
    }
    Ok(out)
}

/// The gs_usb set-up (`bowden_rig::gsusb::GsUsbSetup`) for the worker to
/// run over WebUSB: each control transfer as `{direction: "in" | "out",
/// request, value, index, data, length, name}` (vendor, interface), and
/// the device's answer handed back to `next`, which gives the next one or
/// says why the device cannot be used.
#[wasm_bindgen]
pub struct GsUsbSetup {
    setup: bowden_rig::gsusb::GsUsbSetup,
}

fn transfer_js(t: &bowden_rig::gsusb::ControlTransfer) -> Result<JsValue, JsError> {
    use bowden_rig::gsusb::Direction;
    to_js(&serde_json::json!({
        "direction": match t.direction { Direction::In => "in", Direction::Out => "out" },
        "request": t.request as u8,
        "name": t.request.name(),
        "value": t.value,
        "index": t.index,
        "data": t.data,
        "length": t.length,
    }))
}

#[wasm_bindgen]
impl GsUsbSetup {
    /// The interface to claim.
    #[wasm_bindgen(getter, js_name = interfaceNumber)]
    pub fn interface_number(&self) -> u8 {
        self.setup.interface().number
    }

    /// The bulk IN endpoint's number.
    #[wasm_bindgen(getter, js_name = endpointIn)]
    pub fn endpoint_in(&self) -> u8 {
        self.setup.interface().endpoint_in
    }

    /// The bulk OUT endpoint's number.
    #[wasm_bindgen(getter, js_name = endpointOut)]
    pub fn endpoint_out(&self) -> u8 {
        self.setup.interface().endpoint_out
    }

    /// The bound of each control transfer, ms (the kernel's 1000).
    #[wasm_bindgen(getter, js_name = controlTimeoutMs)]
    pub fn control_timeout_ms(&self) -> u32 {
        bowden_rig::gsusb::CONTROL_TIMEOUT_MS
    }

    /// The bound of each bulk OUT transfer, ms.
    #[wasm_bindgen(getter, js_name = bulkOutTimeoutMs)]
    pub fn bulk_out_timeout_ms(&self) -> u32 {
        bowden_rig::gsusb::BULK_OUT_TIMEOUT_MS
    }

    /// The length each bulk IN transfer asks for.
    #[wasm_bindgen(getter, js_name = inTransferLen)]
    pub fn in_transfer_len(&self) -> usize {
        bowden_rig::gsusb::IN_TRANSFER_LEN
    }

    /// The first transfer (HOST_FORMAT).
    pub fn first(&self) -> Result<JsValue, JsError> {
        transfer_js(&self.setup.first())
    }

    /// How the last transfer ended: `status` as WebUSB says it (`ok`,
    /// `stall`, `babble`, or `timeout`/an error's words from the worker),
    /// with the bytes an IN transfer read. Gives the next transfer, or
    /// `undefined` once the channel is started.
    pub fn next(&mut self, status: &str, data: Option<Vec<u8>>) -> Result<JsValue, JsError> {
        use bowden_rig::gsusb::ControlOutcome;
        let data = data.unwrap_or_default();
        let outcome = if status == "ok" {
            ControlOutcome::Done(&data)
        } else {
            ControlOutcome::Failed(status)
        };
        match self.setup.next(outcome) {
            Ok(Some(t)) => transfer_js(&t),
            Ok(None) => Ok(JsValue::UNDEFINED),
            Err(e) => Err(JsError::new(&e.to_string())),
        }
    }

    /// MODE reset (what closes the channel).
    pub fn reset(&self) -> Result<JsValue, JsError> {
        transfer_js(&self.setup.reset())
    }

    /// What was set: `1 Mbit/s, sample point 87.5 %, brp 3 (62 ns quanta),
    /// firmware 2` (empty before BT_CONST).
    pub fn summary(&self) -> String {
        let (Some(t), Some(d)) = (self.setup.bit_timing(), self.setup.device_config()) else {
            return String::new();
        };
        format!(
            "{} bit/s, sample point {:.1} %, brp {} ({} ns quanta), firmware {}",
            t.bitrate_bps,
            f64::from(t.sample_point_permille) / 10.0,
            t.timing.brp,
            t.tq_ns,
            d.sw_version
        )
    }

    /// The message for a claim the operating system refused (`detail`, the
    /// browser's words), with the Linux hint.
    #[wasm_bindgen(js_name = claimRefused)]
    pub fn claim_refused(detail: &str) -> String {
        bowden_rig::gsusb::GsUsbError::ClaimRefused {
            detail: detail.to_string(),
        }
        .to_string()
    }
}

/// The virtual rig: an LK motor emulator behind an emulated adapter, on the
/// simulator's plant. It speaks the same bytes as the real adapter.
#[wasm_bindgen]
pub struct VirtualRig {
    rig: bowden_rig::VirtualRig,
}

#[wasm_bindgen]
impl VirtualRig {
    /// A virtual rig with the plant of `link`'s scenario behind `adapter`.
    #[wasm_bindgen(constructor)]
    pub fn new(link: &str, adapter_name: &str, motor_id_raw: u8) -> Result<VirtualRig, JsError> {
        let scenario = scenario(link)?;
        let o = device(adapter_name, motor_id_raw)?;
        let motor_id = o
            .apply(RigConfig::default())
            .map_err(|e| JsError::new(&e.to_string()))?
            .motor_id;
        let config = VirtualRigConfig {
            adapter: o.adapter().protocol,
            motor_id,
            ..VirtualRigConfig::default()
        };
        Ok(VirtualRig {
            rig: bowden_rig::VirtualRig::new(&scenario, config),
        })
    }

    /// A virtual rig whose motor listens at `bus_bps` (a bitrate of
    /// `Bitrate`), and whose emulated gs_usb device has a CAN clock of
    /// `fclk_hz` (candleLight's 48 MHz otherwise).
    #[wasm_bindgen(js_name = onBus)]
    pub fn on_bus(
        link: &str,
        adapter_name: &str,
        motor_id_raw: u8,
        bus_bps: u32,
        fclk_hz: u32,
    ) -> Result<VirtualRig, JsError> {
        let mut rig = Self::new(link, adapter_name, motor_id_raw)?;
        let bus_bitrate = bowden_rig::Bitrate::from_bits_per_sec(bus_bps)
            .ok_or_else(|| JsError::new(&format!("{bus_bps} bit/s is not a CAN bitrate here")))?;
        let config = VirtualRigConfig {
            bus_bitrate,
            gsusb_bt_const: bowden_rig::gsusb::BtConst {
                fclk_can: fclk_hz,
                ..bowden_rig::gsusb::BtConst::CANDLELIGHT
            },
            ..*rig.rig.config()
        };
        rig.rig = bowden_rig::VirtualRig::new(&scenario(link)?, config);
        Ok(rig)
    }

    /// A gs_usb control transfer (`direction` `in` or `out`): the bytes an
    /// IN transfer reads, nothing for OUT; an error `stall` when the
    /// emulated device refuses it.
    pub fn control(
        &mut self,
        direction: &str,
        request: u8,
        data: &[u8],
        length: usize,
        now_secs: f64,
    ) -> Result<Vec<u8>, JsError> {
        use bowden_rig::gsusb::Direction;
        let direction = match direction {
            "in" => Direction::In,
            _ => Direction::Out,
        };
        self.rig
            .control(direction, request, data, length, now_secs)
            .map_err(|_| JsError::new("stall"))
    }

    /// Fault: the emulated gs_usb device stalls request `request` (a
    /// `GS_USB_BREQ_*` code) from now on.
    #[wasm_bindgen(js_name = refuseControl)]
    pub fn refuse_control(&mut self, request: u8) -> Result<(), JsError> {
        let request = bowden_rig::gsusb::Request::from_code(request)
            .ok_or_else(|| JsError::new(&format!("unknown gs_usb request {request}")))?;
        self.rig.refuse_control(request);
        Ok(())
    }

    /// Fault: the emulated gs_usb device's next frame carries
    /// `GS_CAN_FLAG_OVERFLOW`.
    pub fn overflow(&mut self) {
        self.rig.overflow();
    }

    /// Bytes the host wrote, at time `now_secs`.
    pub fn receive(&mut self, bytes: &[u8], now_secs: f64) {
        self.rig.receive(bytes, now_secs);
    }

    /// Advances the plant to `now_secs`.
    pub fn advance(&mut self, now_secs: f64) {
        self.rig.advance(now_secs);
    }

    /// The bytes the adapter sends back, if any.
    #[wasm_bindgen(js_name = takeOutput)]
    pub fn take_output(&mut self) -> Option<Vec<u8>> {
        self.rig.poll_output()
    }

    /// Fault: drop the next `n` replies.
    #[wasm_bindgen(js_name = dropReplies)]
    pub fn drop_replies(&mut self, n: u32) {
        self.rig.drop_replies(n);
    }

    /// Fault: put `bytes` on the wire.
    #[wasm_bindgen(js_name = injectGarbage)]
    pub fn inject_garbage(&mut self, bytes: &[u8]) {
        self.rig.inject_garbage(bytes);
    }

    /// Fault: raise the motor's error flags (errorState bits, V2.36).
    #[wasm_bindgen(js_name = raiseErrors)]
    pub fn raise_errors(&mut self, bits: u8) {
        self.rig.raise_errors(ErrorFlags(bits));
    }

    /// Fault: the device disappears (stops answering).
    pub fn disconnect(&mut self) {
        self.rig.disconnect();
    }

    /// True while the device answers.
    #[wasm_bindgen(js_name = isConnected)]
    pub fn is_connected(&self) -> bool {
        self.rig.is_connected()
    }

    /// True while the emulated motor is on (after 0x88, before 0x80).
    #[wasm_bindgen(js_name = isMotorOn)]
    pub fn is_motor_on(&self) -> bool {
        self.rig.is_motor_on()
    }

    /// The secondary angle of the plant, deg.
    #[wasm_bindgen(js_name = angleDeg)]
    pub fn angle_deg(&self) -> f64 {
        rad_to_deg(self.rig.angle_rad())
    }
}

/// A recording of flat rows in `bowden_rig::Recording::COLUMNS` order (SI,
/// as the worker streams them and the page stores them).
fn from_rows(rows: &[f64]) -> Result<bowden_rig::Recording, JsError> {
    let n = bowden_rig::Recording::COLUMNS.len();
    if !rows.len().is_multiple_of(n) {
        return Err(JsError::new(&format!(
            "{} values is not a whole number of {n}-column rows",
            rows.len()
        )));
    }
    let mut r = bowden_rig::Recording::default();
    for row in rows.chunks_exact(n) {
        let v = |i: usize| row.get(i).copied().unwrap_or(0.0);
        r.push(bowden_rig::RigSample {
            t_s: v(0),
            ref_rad: v(1),
            theta_rad: v(2),
            theta_motor_rad: v(3),
            omega_rad_s: v(4),
            vel_hat_rad_s: v(5),
            tau_cmd_nm: v(6),
            iq_control: v(7),
            iq_a: v(8),
            temperature_c: v(9),
        });
    }
    Ok(r)
}

/// The recording CSV of flat rows in `bowden_rig::Recording::COLUMNS` order
/// (SI, as the worker streams them), read as `angle_read` says (`fresh` or
/// `reply`, the rig table's), exactly as `Rig.csv()` writes it: so a
/// recording kept in the browser exports the same bytes as the live one.
#[wasm_bindgen(js_name = recordingCsv)]
pub fn recording_csv(rows: &[f64], angle_read: &str) -> Result<String, JsError> {
    let read = bowden_rig::AngleRead::from_name(angle_read).ok_or_else(|| {
        JsError::new(&format!(
            "angle read `{angle_read}` is not one; allowed: fresh, reply"
        ))
    })?;
    let mut r = from_rows(rows)?;
    r.angle_read = read;
    Ok(r.to_csv())
}

/// The recording's column names, in the order the worker streams them.
#[wasm_bindgen(js_name = recordingColumns)]
pub fn recording_columns() -> Vec<String> {
    bowden_rig::Recording::COLUMNS
        .iter()
        .map(|c| c.to_string())
        .collect()
}

/// A recording read back from its CSV, for the page to reopen.
#[wasm_bindgen]
pub struct Recording {
    recording: bowden_rig::Recording,
}

#[wasm_bindgen]
impl Recording {
    /// Reads a CSV written by `Rig.csv()`; the error names the bad line.
    #[wasm_bindgen(js_name = fromCsv)]
    pub fn from_csv(text: &str) -> Result<Recording, JsError> {
        bowden_rig::Recording::from_csv(text)
            .map(|recording| Recording { recording })
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// A recording of flat rows in `recordingColumns()` order, as the page
    /// stores them: shown without a round trip through CSV.
    #[wasm_bindgen(js_name = fromRows)]
    pub fn from_rows(rows: &[f64]) -> Result<Recording, JsError> {
        from_rows(rows).map(|recording| Recording { recording })
    }

    /// The number of samples.
    #[wasm_bindgen(getter)]
    pub fn len(&self) -> usize {
        self.recording.len()
    }

    /// True when it has no samples.
    #[wasm_bindgen(js_name = isEmpty)]
    pub fn is_empty(&self) -> bool {
        self.recording.is_empty()
    }

    /// Column `name`.
    pub fn column(&self, name: &str) -> Result<Float64Array, JsError> {
        column_from(self.recording.column(name), name, 0)
    }

    /// Its metrics, for the scenario of `link`.
    pub fn metrics(&self, link: &str) -> Result<JsValue, JsError> {
        to_js(&Metrics::of(
            &self.recording.to_trajectory(),
            &scenario(link)?,
        ))
    }
}

/// What a wake-up of the worker's loop is for (`bowden_rig::pacing::Due`).
#[wasm_bindgen]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Due {
    /// Nothing yet: wait until `wakeAt()`.
    Early = 0,
    /// A control period starts now (missed ones were skipped).
    Period = 1,
    /// Only the watchdog: call `Rig.watch(now)`.
    Watchdog = 2,
}

/// The loop's pacing policy (`bowden_rig::Pacing`), the one `bowden drive`
/// runs: the worker's timer wakes at `wakeAt()` and asks `due()` what for.
/// Times are the caller's seconds.
#[wasm_bindgen]
pub struct Pacing {
    pacing: bowden_rig::Pacing,
}

#[wasm_bindgen]
impl Pacing {
    /// A grid of period `period_secs` whose first period starts one period
    /// after `now_secs`.
    #[wasm_bindgen(constructor)]
    pub fn new(period_secs: f64, now_secs: f64) -> Result<Pacing, JsError> {
        if !(period_secs.is_finite() && period_secs > 0.0) {
            return Err(JsError::new(&format!(
                "the period must be a positive number of seconds, not {period_secs}"
            )));
        }
        Ok(Pacing {
            pacing: bowden_rig::Pacing::new(period_secs, now_secs),
        })
    }

    /// Lateness under this keeps the grid, s (`bowden_rig::pacing::REGRID_SECS`).
    #[wasm_bindgen(js_name = regridSecs)]
    pub fn regrid_secs() -> f64 {
        bowden_rig::pacing::REGRID_SECS
    }

    /// When to wake: the next period, or the watchdog's deadline if sooner.
    #[wasm_bindgen(js_name = wakeAt)]
    pub fn wake_at(&self, watchdog_secs: Option<f64>) -> f64 {
        self.pacing.wake_secs(watchdog_secs)
    }

    /// Woken at `now_secs`: what for. A period moves the grid on, and is
    /// counted in the statistics if `measuring`.
    pub fn due(&mut self, now_secs: f64, watchdog_secs: Option<f64>, measuring: bool) -> Due {
        match self.pacing.due(now_secs, watchdog_secs, measuring) {
            bowden_rig::Due::Early => Due::Early,
            bowden_rig::Due::Period { .. } => Due::Period,
            bowden_rig::Due::Watchdog => Due::Watchdog,
        }
    }

    /// Statistics from `now_secs` on (a run's start).
    #[wasm_bindgen(js_name = resetStats)]
    pub fn reset_stats(&mut self, now_secs: f64) {
        self.pacing.reset_stats(now_secs);
    }

    /// The measured periods' `|period − h|` in `bins` bins of `width_ms`
    /// each, from 0 (the last holds every longer one).
    pub fn histogram(&self, width_ms: f64, bins: usize) -> Vec<u32> {
        self.pacing.histogram(width_ms * 1e-3, bins.min(1000))
    }

    /// The measured periods: `{n, p99Ms, maxPeriodMs, maxJitterMs, skipped,
    /// regridded, worst: [{ms, atMs}]}` (p99Ms null before the first).
    pub fn stats(&self) -> Result<JsValue, JsError> {
        let s = self.pacing.stats();
        let ms = |secs: f64| secs * 1e3;
        let worst: Vec<serde_json::Value> = s
            .worst
            .iter()
            .map(|w| serde_json::json!({ "ms": ms(w.secs), "atMs": ms(w.at_secs) }))
            .collect();
        to_js(&serde_json::json!({
            "n": s.periods,
            "p99Ms": s.p99_jitter_secs.map(ms),
            "maxPeriodMs": ms(s.max_period_secs),
            "maxJitterMs": ms(s.max_jitter_secs),
            "skipped": s.skipped,
            "regridded": s.regridded,
            "worst": worst,
        }))
    }
}
