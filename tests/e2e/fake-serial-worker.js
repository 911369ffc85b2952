// Imported by the rig worker before its own code (the test prepends the
// import): a fake navigator.serial whose port is the VirtualRig compiled to
// wasm, so the worker's real Web Serial path runs against emulated bytes.
// A BroadcastChannel lets the test unplug it, put garbage on the wire, and
// see every byte the worker wrote.
import init, { VirtualRig } from '/pkg/bowden_wasm.js';

const channel = new BroadcastChannel('bowden-fake-serial');
const info = { usbVendorId: 0xad50, usbProductId: 0x60c4 };

class FakePort extends EventTarget {
  getInfo() {
    return info;
  }

  async open(options) {
    channel.postMessage({ type: 'opened', options });
    await init();
    const adapter = options.baudRate === 2000000 ? 'usbcana' : 'slcan';
    // The plant of the page's default link, which the tests' runs use.
    this.rig = new VirtualRig('', adapter, 1);
    this.t0 = performance.now();
    this.plugged = true;
    const now = () => (performance.now() - this.t0) / 1000;
    this.readable = new ReadableStream({
      start: (controller) => {
        this.controller = controller;
        this.pump = setInterval(() => {
          if (!this.plugged) return;
          this.rig.advance(now());
          const out = this.rig.takeOutput();
          if (out) controller.enqueue(out);
        }, 1);
      },
    });
    this.writable = new WritableStream({
      write: (chunk) => {
        channel.postMessage({ type: 'written', bytes: Array.from(chunk), plugged: this.plugged, at: performance.now() });
        if (!this.plugged) throw new DOMException('The device has been lost.', 'NetworkError');
        this.rig.receive(chunk, now());
        // A real adapter answers within a fraction of a millisecond.
        const out = this.rig.takeOutput();
        if (out) this.controller.enqueue(out);
      },
    });
  }

  async close() {
    clearInterval(this.pump);
  }

  unplug() {
    this.plugged = false;
    clearInterval(this.pump);
    this.controller.error(new DOMException('The device has been lost.', 'NetworkError'));
    this.dispatchEvent(new Event('disconnect'));
  }

  garbage(bytes) {
    this.controller.enqueue(new Uint8Array(bytes));
  }
}

const port = new FakePort();
const serial = {
  getPorts: async () => [port],
  addEventListener() {},
  removeEventListener() {},
};
Object.defineProperty(navigator, 'serial', { value: serial, configurable: true });

channel.addEventListener('message', (e) => {
  if (e.data.type === 'unplug') port.unplug();
  if (e.data.type === 'garbage') port.garbage(e.data.bytes);
  if (e.data.type === 'drop') port.rig.dropReplies(e.data.count);
});
