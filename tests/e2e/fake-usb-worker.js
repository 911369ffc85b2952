// Imported by the rig worker before its own code (the test prepends the
// import): a fake navigator.usb whose devices (two candleLights, as on a
// bench with two rigs) are the VirtualRig compiled to wasm behind its emulated gs_usb device, so the worker's real WebUSB
// path (claim, control transfers, bulk transfers, clearHalt, disconnect)
// runs against the emulated candleLight. A BroadcastChannel lets the test
// choose what the device is before Connect, unplug it, stall an endpoint,
// and see every transfer the worker made.
import init, { VirtualRig } from '/pkg/bowden_wasm.js';

const channel = new BroadcastChannel('bowden-fake-usb');
const say = (msg) => channel.postMessage(msg);
const bulk = (number, direction) => ({ endpointNumber: number, direction, type: 'bulk', packetSize: 64 });
// What the device is: a candleLight, or something that is not one.
let profile = { kind: 'candle', busBps: 1_000_000, fclkHz: 48_000_000 };

function configuration(kind) {
  const iface = (interfaceNumber, interfaceClass, endpoints) => ({
    interfaceNumber,
    alternate: { alternateSetting: 0, interfaceClass, interfaceSubclass: 0, interfaceProtocol: 0, endpoints },
  });
  // A CDC serial device (a CANable with slcan firmware, say).
  if (kind === 'cdc') return { configurationValue: 1, interfaces: [iface(0, 0x02, []), iface(1, 0x0a, [bulk(1, 'in'), bulk(1, 'out')])] };
  if (kind === 'one-endpoint') return { configurationValue: 1, interfaces: [iface(0, 0xff, [bulk(1, 'in')])] };
  // A candleLight build whose gs_usb interface comes second, after DFU.
  if (kind === 'candle-at-1') return { configurationValue: 1, interfaces: [iface(0, 0xfe, []), iface(1, 0xff, [bulk(1, 'in'), bulk(2, 'out')])] };
  // candleLight: the gs_usb interface and its DFU interface.
  return { configurationValue: 1, interfaces: [iface(0, 0xff, [bulk(1, 'in'), bulk(2, 'out')]), iface(1, 0xfe, [])] };
}

/** The gs_usb interface's number in the current profile. */
const gsInterface = () => (profile.kind === 'candle-at-1' ? 1 : 0);

class FakeDevice {
  vendorId = 0x1d50;
  productId = 0x606f;
  productName = 'candleLight USB to CAN adapter';

  constructor(serialNumber) {
    this.serialNumber = serialNumber;
  }
  configuration = null;
  plugged = true;
  stall = null;
  halted = { in: false, out: false };

  async open() {
    await init();
    // The plant of the page's default link, which the tests' runs use.
    this.rig = VirtualRig.onBus('', 'gsusb', 1, profile.busBps, profile.fclkHz);
    if (profile.refuse !== undefined) this.rig.refuseControl(profile.refuse);
    this.t0 = performance.now();
    this.plugged = true;
    this.closed = false;
    this.pending = null;
    this.configuration = null;
    opened = this;
    say({ type: 'opened', serialNumber: this.serialNumber });
  }

  now() {
    return (performance.now() - this.t0) / 1000;
  }

  async selectConfiguration() {
    this.configuration = configuration(profile.kind);
  }

  async claimInterface(n) {
    if (profile.kind === 'claimed') throw new DOMException('Unable to claim interface.', 'NetworkError');
    say({ type: 'claimed', interface: n });
  }

  async releaseInterface() {}

  async close() {
    this.closed = true;
    say({ type: 'closed' });
  }

  gone() {
    if (!this.plugged) throw new DOMException('The device was disconnected.', 'NotFoundError');
  }

  control(direction, setup, data, length) {
    this.gone();
    say({ type: 'control', direction, request: setup.request, value: setup.value, index: setup.index, requestType: setup.requestType, recipient: setup.recipient, data: data ? Array.from(data) : null });
    // HOST_FORMAT (0) and DEVICE_CONFIG (5) name the interface in wIndex,
    // as the kernel sends them: a wrong one is refused, as a device would.
    if ((setup.request === 0 || setup.request === 5) && setup.index !== gsInterface()) return { status: 'stall' };
    try {
      return { status: 'ok', data: this.rig.control(direction, setup.request, data ?? new Uint8Array(), length, this.now()) };
    } catch {
      return { status: 'stall' };
    }
  }

  async controlTransferOut(setup, data) {
    const r = this.control('out', setup, new Uint8Array(data), 0);
    return { status: r.status, bytesWritten: r.status === 'ok' ? data.byteLength : 0 };
  }

  async controlTransferIn(setup, length) {
    const r = this.control('in', setup, null, length);
    return { status: r.status, data: r.data ? new DataView(r.data.buffer) : undefined };
  }

  async transferOut(endpoint, data) {
    const bytes = new Uint8Array(data);
    say({ type: 'written', endpoint, bytes: Array.from(bytes), plugged: this.plugged, at: performance.now() });
    this.gone();
    if (this.halted.out || this.stall === 'out') {
      this.stall = null;
      this.halted.out = true;
      return { status: 'stall', bytesWritten: 0 };
    }
    this.rig.receive(bytes, this.now());
    return { status: 'ok', bytesWritten: bytes.length };
  }

  transferIn(endpoint, length) {
    return new Promise((resolve, reject) => {
      const poll = () => {
        if (!this.plugged || this.closed) {
          reject(new DOMException(this.closed ? 'The transfer was cancelled.' : 'The device was disconnected.', this.closed ? 'AbortError' : 'NotFoundError'));
          return;
        }
        if (this.halted.in || this.stall === 'in') {
          this.stall = null;
          this.halted.in = true;
          resolve({ status: 'stall' });
          return;
        }
        this.rig.advance(this.now());
        const out = this.rig.takeOutput();
        if (out) this.pending = this.pending ? Uint8Array.from([...this.pending, ...out]) : out;
        // Whole 20-byte host frames, as many as the transfer has room for.
        const n = Math.min(this.pending?.length ?? 0, Math.floor(length / 20) * 20);
        if (n > 0) {
          const data = this.pending.slice(0, n);
          this.pending = this.pending.length > n ? this.pending.slice(n) : null;
          say({ type: 'read', bytes: Array.from(data) });
          resolve({ status: 'ok', data: new DataView(data.buffer) });
        } else setTimeout(poll, 1);
      };
      poll();
    });
  }

  async clearHalt(direction, endpoint) {
    this.gone();
    this.halted[direction] = false;
    say({ type: 'cleared', direction, endpoint });
  }

  unplug() {
    this.plugged = false;
    const e = new Event('disconnect');
    e.device = this;
    usb.dispatchEvent(e);
  }
}

// Two adapters granted, as on a bench with two rigs; the page asks for
// CANDLE-0001 unless a test says otherwise. Faults go to the one opened.
const devices = [new FakeDevice('CANDLE-0000'), new FakeDevice('CANDLE-0001')];
let opened = devices[1];
const usb = new EventTarget();
usb.getDevices = async () => devices;
Object.defineProperty(navigator, 'usb', { value: usb, configurable: true });

channel.addEventListener('message', (e) => {
  const m = e.data;
  if (m.type === 'profile') {
    profile = { kind: 'candle', busBps: 1_000_000, fclkHz: 48_000_000, ...m.profile };
    say({ type: 'profile-set', profile });
  }
  if (m.type === 'unplug') opened.unplug();
  if (m.type === 'stall') opened.stall = m.direction;
  if (m.type === 'overflow') opened.rig.overflow();
});
