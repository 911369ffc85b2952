// Injected into the page before its scripts (an init script): a fake
// navigator.serial whose one port stands for a CANable. The page only asks
// for the port; the worker opens it, through fake-serial-worker.js.
(() => {
  const info = { usbVendorId: 0xad50, usbProductId: 0x60c4 };
  const port = { getInfo: () => info, addEventListener() {}, removeEventListener() {} };
  const serial = {
    requestPort: async () => port,
    getPorts: async () => [port],
    addEventListener() {},
    removeEventListener() {},
  };
  Object.defineProperty(navigator, 'serial', { value: serial, configurable: true });
})();
