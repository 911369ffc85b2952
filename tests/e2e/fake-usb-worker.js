// Imported by the rig worker before its own code (the test prepends the
// import): a fake navigator.usb whose one device is the VirtualRig compiled
// to wasm behind its emulated gs_usb device, so the worker's real WebUSB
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
  // candleLight: the gs_usb interface and its DFU interface.
  return { configurationValue: 1, interfaces: [iface(0, 0xff, [bulk(1, 'in'), bulk(2, 'out')]), iface(1, 0xfe, [])] };
}

class FakeDevice {
  vendorId = 0x1d50;
  productId = 0x606f;
  productName = 'candleLight USB to CAN adapter';
  configuration = null;
  plugged = true;
  stall = null;
  halted = { in: false, out: false };

  async open() {
    await init();
    this.rig = VirtualRig.onBus('v=1', 'gsusb', 1, profile.busBps, profile.fclkHz);
    if (profile.refuse !== undefined) this.rig.refuseControl(profile.refuse);
    this.t0 = performance.now();
    this.plugged = true;
    this.closed = false;
    this.pending = null;
    this.configuration = null;
    say({ type: 'opened' });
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

const device = new FakeDevice();
const usb = new EventTarget();
usb.getDevices = async () => [device];
Object.defineProperty(navigator, 'usb', { value: usb, configurable: true });

channel.addEventListener('message', (e) => {
  const m = e.data;
  if (m.type === 'profile') {
    profile = { kind: 'candle', busBps: 1_000_000, fclkHz: 48_000_000, ...m.profile };
    say({ type: 'profile-set', profile });
  }
  if (m.type === 'unplug') device.unplug();
  if (m.type === 'stall') device.stall = m.direction;
  if (m.type === 'overflow') device.rig.overflow();
});
