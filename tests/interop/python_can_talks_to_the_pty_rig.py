"""python-can, a client we did not write, talks to `bowden rig --pty`.

The virtual rig is served on a pseudo-terminal and opened with python-can's
own interfaces, as a user would open a real adapter: `slcan` (CANable, with
python-can's open sequence `C\\r S8\\r \\r O\\r O\\r`) and `seeedstudio` (the
CH340 USB-CAN-A, 2 000 000 baud, python-can's settings packet). Raw LK
frames go to motor 1 (0x141); replies are accepted on 0x141 (V2.35) or
0x181 (V2.36) and matched on DATA[0]. The replies must move as physics says:
a constant torque makes the speed grow and the encoder advance by the
integral of the speed; zero torque and motor off (0x80) stop the
acceleration, and a motor that is off ignores torque commands.

    python3 tests/interop/python_can_talks_to_the_pty_rig.py [path/to/bowden]

The binary comes from argv[1], else $BOWDEN_CLI, else target/debug/bowden.
Needs python-can 4.6.1 with pyserial (`cargo xtask test` installs both in a
venv under target/python). Ends with unittest's "Ran N tests" and "OK" or
"FAILED (failures=F, errors=E)".
"""

import os
import signal
import struct
import subprocess
import sys
import threading
import time
import unittest
from pathlib import Path

import can

ROOT = Path(__file__).resolve().parents[2]
BOWDEN = os.environ.get("BOWDEN_CLI", str(ROOT / "target" / "debug" / "bowden"))

MOTOR_ID = 1
COMMAND_ID = 0x140 + MOTOR_ID
REPLY_IDS = {0x140 + MOTOR_ID, 0x180 + MOTOR_ID}

# iqControl for +0.5 N·m at the output: 33 A / 2048 LSB × 0.06 N·m/A × 10:1
# (MG4005E-i10) = 0.00967 N·m per LSB.
IQ_HALF_NM = 52
# The MG4005's encoder: 16 bits per rotor turn, 10 rotor turns per output turn.
COUNTS_PER_ROTOR_TURN = 65536
PERIOD_S = 0.005


def lk(cmd, iq=0):
    """An LK command frame's 8 data bytes; iq goes to D4..5 (0xA1)."""
    return bytes([cmd, 0, 0, 0]) + struct.pack("<h", iq) + b"\x00\x00"


def state2(msg):
    """The 0x9C / 0xA1 reply: temperature °C, iq (raw), speed dps (rotor), encoder."""
    temperature, iq, speed_dps, encoder = struct.unpack("<bhhH", bytes(msg.data[1:8]))
    return {"temperature_c": temperature, "iq": iq, "speed_dps": speed_dps, "encoder": encoder}


class PtyRig:
    """A `bowden rig --pty` process and its stderr log."""

    def __init__(self, adapter):
        self.proc = subprocess.Popen(
            [BOWDEN, "rig", "--pty", "--adapter", adapter],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        self.tty = self.proc.stdout.readline().strip()
        if not self.tty.startswith("/dev/"):
            self.proc.kill()
            raise RuntimeError(f"bowden rig printed {self.tty!r}, not a tty path")
        self.log = []
        self._reader = threading.Thread(target=self._read_log, daemon=True)
        self._reader.start()

    def _read_log(self):
        for line in self.proc.stderr:
            self.log.append(line.rstrip("\n"))

    def saw(self, event, timeout=1.0):
        """True once a log line ends with `event` (e.g. ": motor off")."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if any(line.endswith(event) for line in self.log):
                return True
            time.sleep(0.01)
        return False

    def stop(self):
        """SIGTERM; returns the exit code."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        try:
            code = self.proc.wait(timeout=2)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            code = self.proc.wait()
        self._reader.join(timeout=1)
        self.proc.stdout.close()
        self.proc.stderr.close()
        return code


class RigTests:
    """The tests, for one python-can interface; subclasses say which."""

    adapter = None

    def open_bus(self, tty):
        raise NotImplementedError

    def setUp(self):
        self.rig = PtyRig(self.adapter)
        try:
            self.bus = self.open_bus(self.rig.tty)
        except Exception:
            self.rig.stop()
            raise

    def tearDown(self):
        self.bus.shutdown()
        self.assertEqual(self.rig.stop(), 0, "the rig exits 0 on SIGTERM")

    def command(self, data, timeout=0.2):
        """Sends one frame to the motor; returns its reply (same DATA[0])."""
        self.bus.send(can.Message(arbitration_id=COMMAND_ID, is_extended_id=False, data=data))
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            msg = self.bus.recv(timeout=max(deadline - time.monotonic(), 0.001))
            if (
                msg is not None
                and not msg.is_extended_id
                and msg.arbitration_id in REPLY_IDS
                and len(msg.data) == 8
                and msg.data[0] == data[0]
            ):
                return msg
        self.fail(f"no reply to 0x{data[0]:02X} within {timeout} s")

    def hold(self, iq, seconds):
        """0xA1 torque commands every 5 ms for `seconds`; the replies' states and times."""
        samples = []
        start = time.monotonic()
        while time.monotonic() - start < seconds:
            reply = state2(self.command(lk(0xA1, iq)))
            reply["t_s"] = time.monotonic() - start
            samples.append(reply)
            time.sleep(PERIOD_S)
        return samples

    def test_run_is_echoed_and_state1_reports_the_motor_on(self):
        echo = self.command(lk(0x88))
        self.assertEqual(bytes(echo.data), lk(0x88))
        s1 = self.command(lk(0x9A))
        _, temperature, voltage_10mv, _, motor_state, errors = struct.unpack("<BbhhBB", bytes(s1.data))
        self.assertEqual(motor_state, 0x00, "motorState: on")
        self.assertEqual(errors, 0)
        self.assertEqual(voltage_10mv, 2400, "24.00 V")
        self.assertTrue(0 < temperature < 80)

    def test_torque_accelerates_the_motor_and_advances_the_encoder(self):
        self.command(lk(0x88))
        samples = self.hold(IQ_HALF_NM, 0.3)
        self.assertGreater(len(samples), 20)
        # An ideal current loop: the motor reports the iq it was told.
        self.assertTrue(all(s["iq"] == IQ_HALF_NM for s in samples))
        speeds = [s["speed_dps"] for s in samples]
        thirds = [speeds[i * len(speeds) // 3 : (i + 1) * len(speeds) // 3] for i in range(3)]
        means = [sum(t) / len(t) for t in thirds]
        self.assertGreater(speeds[-1], 0)
        self.assertTrue(means[0] < means[1] < means[2], f"speed grows: {means}")
        # The encoder advances by the integral of the reported speed.
        advanced = 0
        for a, b in zip(samples, samples[1:]):
            step = (b["encoder"] - a["encoder"]) % COUNTS_PER_ROTOR_TURN
            self.assertLess(step, COUNTS_PER_ROTOR_TURN // 2, "forwards, less than half a turn a sample")
            advanced += step
        integral_deg = sum(
            0.5 * (a["speed_dps"] + b["speed_dps"]) * (b["t_s"] - a["t_s"]) for a, b in zip(samples, samples[1:])
        )
        advanced_deg = advanced * 360 / COUNTS_PER_ROTOR_TURN
        self.assertGreater(advanced_deg, 0)
        self.assertLess(abs(advanced_deg - integral_deg), 0.25 * integral_deg, f"{advanced_deg}° vs ∫ω = {integral_deg}°")

    def test_zero_torque_then_motor_off_stop_the_acceleration(self):
        self.command(lk(0x88))
        pushed = self.hold(IQ_HALF_NM, 0.2)
        self.assertGreater(pushed[-1]["speed_dps"], pushed[0]["speed_dps"])
        # The torque acts until the next command lands, so the first reply
        # of this phase is the fastest; from there on, nothing pushes.
        coasting = self.hold(0, 0.15)
        self.assertTrue(all(s["iq"] == 0 for s in coasting))
        speeds = [s["speed_dps"] for s in coasting]
        # Nothing pushes, so the motor gains no speed overall: by thirds of
        # the phase the mean speed falls. Sample to sample it may rise a
        # little: the motor's rotor and the secondary ring through the cable
        # as the cable unloads (about 130 Hz on the calibrated plant), which
        # a single reply can catch on the upswing; by less than 5 %.
        thirds = [speeds[i * len(speeds) // 3 : (i + 1) * len(speeds) // 3] for i in range(3)]
        means = [sum(t) / len(t) for t in thirds]
        self.assertTrue(means[0] > means[1] > means[2], f"no acceleration: {means} from {speeds}")
        self.assertLessEqual(max(speeds), 1.05 * speeds[0] + 1, f"no acceleration: {speeds}")
        self.assertLess(speeds[-1], speeds[0], "friction slows it")
        echo = self.command(lk(0x80))
        self.assertEqual(bytes(echo.data), lk(0x80))
        self.assertTrue(self.rig.saw(": motor off"), self.rig.log)
        s1 = self.command(lk(0x9A))
        self.assertEqual(s1.data[6], 0x10, "motorState: off")
        # Off, the motor still replies to torque commands but does not act.
        ignored = self.hold(IQ_HALF_NM, 0.1)
        self.assertTrue(all(s["iq"] == 0 for s in ignored))
        self.assertLessEqual(max(s["speed_dps"] for s in ignored), speeds[-1] + 1)


class SlcanTests(RigTests, unittest.TestCase):
    """python-can's `slcan` interface, as for a CANable."""

    adapter = "slcan"

    def open_bus(self, tty):
        # python-can sleeps 2 s after opening by default, for real adapters
        # that reset on open; a pty does not, and the bytes sent are the same.
        return can.Bus(interface="slcan", channel=tty, bitrate=1_000_000, sleep_after_open=0)


class SeeedstudioTests(RigTests, unittest.TestCase):
    """python-can's `seeedstudio` interface, as for a CH340 USB-CAN-A."""

    adapter = "usbcana"

    def open_bus(self, tty):
        return can.Bus(interface="seeedstudio", channel=tty, baudrate=2_000_000, bitrate=1_000_000)


if __name__ == "__main__":
    if len(sys.argv) > 1 and not sys.argv[1].startswith("-"):
        BOWDEN = sys.argv.pop(1)
    print(f"python-can {can.__version__} against {BOWDEN}", flush=True)
    # A hung rig or port must not hang the test layer: SIGALRM ends the run.
    signal.alarm(60)
    unittest.main(verbosity=2)
